// Animations (clock, --frames, --resume, --video) and renders over MPI ranks, through the
// `lancer` binary as a user runs it (and mpirun, and ffmpeg's ffprobe to look at videos).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "render/image_io.h"

namespace lancer {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;  // -1 when a signal ended it
  std::string out, err;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Runs argv (argv[0] a path) in `dir`, stdout and stderr to files there, with extra
// environment variables; `while_running` is called every 10 ms with the child's pid until it
// returns false. Gives up (and fails) after 120 s.
Outcome Execute(const std::vector<std::string>& argv, const fs::path& dir,
                const std::vector<std::string>& environment = {},
                const std::function<bool(pid_t)>& while_running = {}) {
  const fs::path out = dir / ".stdout", err = dir / ".stderr";
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr) ||
        chdir(dir.c_str()) != 0)
      _exit(126);
    for (const std::string& variable : environment) putenv(const_cast<char*>(variable.c_str()));
    std::vector<char*> arguments;
    for (const std::string& argument : argv)
      arguments.push_back(const_cast<char*>(argument.c_str()));
    arguments.push_back(nullptr);
    execv(arguments[0], arguments.data());
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  bool watching = static_cast<bool>(while_running);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (watching) watching = while_running(pid);
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(120)) {
      kill(pid, SIGKILL);
      ADD_FAILURE() << "did not finish within 120 s: " << argv[0];
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Outcome run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadFile(out);
  run.err = ReadFile(err);
  fs::remove(out);
  fs::remove(err);
  return run;
}

// A red ball crossing the view from left (clock 0) to right (clock 1), on black.
const char* const kCrossing =
    "put light intensity 1 end\n"
    "put sphere center 2.4 * clock - 1.2, 0, 5 radius 0.5 color 255, 0, 0 end\n";

const std::string kAnimatedOrrery =
    std::string(LANCER_SOURCE_DIR) + "/examples/orrery-animation.scn";

class Animation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lancer_animation_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    scene_ = Write("crossing.scn", kCrossing);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return (dir_ / name).string();
  }
  Outcome Lancer(std::vector<std::string> arguments,
                 const std::vector<std::string>& environment = {}) {
    arguments.insert(arguments.begin(), LANCER_BINARY);
    return Execute(arguments, dir_, environment);
  }
  // Every file under the test's folder, relative to it, sorted.
  std::vector<std::string> Files() {
    std::vector<std::string> names;
    for (const auto& entry : fs::recursive_directory_iterator(dir_))
      if (entry.is_regular_file()) names.push_back(fs::relative(entry.path(), dir_).string());
    std::sort(names.begin(), names.end());
    return names;
  }
  render::Image Image(const std::string& name) {
    std::string error;
    std::optional<render::Image> image = render::ReadImage((dir_ / name).string(), &error);
    EXPECT_TRUE(image) << error;
    return image.value_or(render::Image{});
  }
  std::string Bytes(const std::string& name) { return ReadFile(dir_ / name); }

  fs::path dir_;
  std::string scene_;
};

// The red channel at (x, y).
int Red(const render::Image& image, int x, int y) {
  return image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
}

TEST_F(Animation, FramesFollowTheClockIntoNumberedFilesInACreatedFolder) {
  const Outcome run = Lancer({"render", scene_, "--frames", "3", "-o", "out/sub/f-%03d.png",
                              "--width", "64", "--height", "48"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(Files(), (std::vector<std::string>{"crossing.scn", "out/sub/f-000.png",
                                               "out/sub/f-001.png", "out/sub/f-002.png"}));
  EXPECT_NE(run.out.find("out/sub/f-001.png: frame 1 of 3, clock 0.5\n"), std::string::npos)
      << run.out;
  // The view is 2 * 5 * tan(0.4) = 4.23 wide at the ball's depth: the ball's centre at
  // x = -1.2, 0, +1.2 falls on columns 32 + 32 * x / 2.11 = 14, 32, 50. The light falls
  // straight down, so the middle row of the ball shows its ambient red (0.1 * 255 = 26), and
  // the background is black.
  const int columns[3] = {14, 32, 50};
  for (int frame = 0; frame < 3; ++frame) {
    SCOPED_TRACE(frame);
    const render::Image image = Image("out/sub/f-00" + std::to_string(frame) + ".png");
    ASSERT_EQ(image.width, 64);
    for (int i = 0; i < 3; ++i) {
      if (i == frame)
        EXPECT_EQ(Red(image, columns[i], 24), 26);
      else
        EXPECT_EQ(Red(image, columns[i], 24), 0);
    }
  }
}

TEST_F(Animation, OneFrameOrItsClockGivesThatFramesBytes) {
  ASSERT_EQ(Lancer({"render", scene_, "--frames", "5", "-o", "f-%d.png", "--width", "40",
                    "--height", "30"})
                .exit_code,
            0);
  const Outcome one = Lancer({"render", scene_, "--frames", "5", "--frame", "3", "-o", "one-%d.png",
                              "--width", "40", "--height", "30"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(Bytes("one-3.png"), Bytes("f-3.png"));
  EXPECT_FALSE(fs::exists(dir_ / "one-0.png"));
  // A plain name takes the one frame; --clock sets the clock of a still (3 / 4 = 0.75).
  ASSERT_EQ(Lancer({"render", scene_, "--frames", "5", "--frame", "3", "-o", "plain.png", "--width",
                    "40", "--height", "30"})
                .exit_code,
            0);
  EXPECT_EQ(Bytes("plain.png"), Bytes("f-3.png"));
  ASSERT_EQ(Lancer({"render", scene_, "--clock", "0.75", "-o", "still.png", "--width", "40",
                    "--height", "30"})
                .exit_code,
            0);
  EXPECT_EQ(Bytes("still.png"), Bytes("f-3.png"));
  EXPECT_NE(Bytes("still.png"), Bytes("f-2.png"));
}

TEST_F(Animation, ResumeRendersOnlyTheFramesNotAlreadyWhole) {
  const std::vector<std::string> render = {"render",   scene_,    "--frames", "3",        "-o",
                                           "f-%d.png", "--width", "40",       "--height", "30"};
  ASSERT_EQ(Lancer(render).exit_code, 0);
  const std::string frame1 = Bytes("f-1.png"), frame2 = Bytes("f-2.png");
  fs::remove(dir_ / "f-1.png");
  Write("f-2.png", frame2.substr(0, frame2.size() / 2));  // as a crash of another tool leaves it
  struct stat before;
  ASSERT_EQ(stat((dir_ / "f-0.png").c_str(), &before), 0);
  std::vector<std::string> resume = render;
  resume.push_back("--resume");
  const Outcome run = Lancer(resume);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("--resume: 1 of 3 frames already rendered, 2 to go"), std::string::npos)
      << run.out;
  EXPECT_EQ(run.out.find("f-0.png: frame"), std::string::npos) << run.out;
  struct stat after;
  ASSERT_EQ(stat((dir_ / "f-0.png").c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, before.st_ino);
  EXPECT_EQ(Bytes("f-1.png"), frame1);
  EXPECT_EQ(Bytes("f-2.png"), frame2);
}

TEST_F(Animation, BadPatternsAndCombinationsAreUsageErrorsBeforeAnything) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--frames", "3", "-o", "out.png"}, "needs the frame number in the file name"},
      {{"--frames", "3", "-o", "f-%4d.png"}, "written %d or %0Nd"},
      {{"--frames", "3", "-o", "f-%d-%d.png"}, "appears more than once"},
      {{"--frame", "1", "-o", "f-%d.png"}, "--frame K needs --frames N"},
      {{"--frames", "3", "--frame", "3", "-o", "f-%d.png"}, "between 0 and 2"},
      {{"--frames", "3", "--clock", "0.5", "-o", "f-%d.png"}, "--clock sets the time of a still"},
      {{"--video", "v.mp4"}, "--video needs the whole animation"},
      {{"--clock", "soon"}, "--clock needs a number, found 'soon'"},
      {{"--frames", "0"}, "--frames must be between 1"},
  };
  for (const auto& [options, message] : cases) {
    std::vector<std::string> arguments = {"render", scene_};
    arguments.insert(arguments.end(), options.begin(), options.end());
    const Outcome run = Lancer(arguments);
    EXPECT_EQ(run.exit_code, 2) << message;
    EXPECT_NE(run.err.find(message), std::string::npos) << run.err;
  }
  EXPECT_EQ(Files(), std::vector<std::string>{"crossing.scn"});
}

TEST_F(Animation, AFrameWithErrorsAtItsClockStopsTheRunAndSaysWhichFrame) {
  // Correct at every clock but 0.5, that is frame 2 of 5.
  const std::string scene =
      Write("late.scn",
            "put light intensity 1 end\n"
            "put sphere center 0, 0, 5 radius 1 + 0 * (1 / (clock - 0.5)) end\n");
  const Outcome run = Lancer({"render", scene, "--frames", "5", "-o", "f-%d.png", "--width", "16",
                              "--height", "12", "--color=never"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("frame 2 (clock 0.5) has errors:\n" + scene +
                         ":2:43: error: division by zero\n"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("2 of 5 frames are written (each complete); rerun with --resume"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(Files(), (std::vector<std::string>{"crossing.scn", "f-0.png", "f-1.png", "late.scn"}));
}

TEST_F(Animation, ErrorsOfTheFirstFrameAreReportedOnceAndNothingIsWritten) {
  const std::string scene = Write("bad.scn", "put sphere radius clock end\n");
  const Outcome run =
      Lancer({"render", scene, "--frames", "4", "-o", "out/f-%d.png", "--color=never"});
  EXPECT_EQ(run.exit_code, 1);
  const std::string message = "error: 'sphere' needs a 'center'";
  ASSERT_NE(run.err.find(message), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find(message, run.err.find(message) + 1), std::string::npos) << run.err;
  EXPECT_EQ(Files(), (std::vector<std::string>{"bad.scn", "crossing.scn"}));
}

// What ffprobe (Debian ffmpeg) reads in a video: "width,height,frames".
std::string Probe(const fs::path& video) {
  const fs::path out = video.parent_path() / "probe.txt";
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=width,height,nb_read_frames -of csv=p=0 '" +
      video.string() + "' > '" + out.string() + "'";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::string text = ReadFile(out);
  fs::remove(out);
  while (!text.empty() && (text.back() == '\n' || text.back() == ',')) text.pop_back();
  return text;
}

TEST_F(Animation, VideoIsAssembledByFfmpegFromEveryFrame) {
  const Outcome run =
      Lancer({"render", scene_, "--frames", "6", "-o", "frames/f-%02d.png", "--video", "clip.mp4",
              "--fps", "12", "--width", "33", "--height", "25"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("clip.mp4: 6 frames at 12 fps"), std::string::npos) << run.out;
  // Odd sides are padded to even ones for H.264 in yuv420p.
  EXPECT_EQ(Probe(dir_ / "clip.mp4"), "34,26,6");
  const Outcome gif =
      Lancer({"render", scene_, "--frames", "6", "-o", "frames/f-%02d.png", "--video", "clip.gif",
              "--resume", "--width", "33", "--height", "25"});
  ASSERT_EQ(gif.exit_code, 0) << gif.err;
  EXPECT_EQ(Probe(dir_ / "clip.gif"), "33,25,6");
  for (const std::string& file : Files()) EXPECT_EQ(file.find(".tmp"), std::string::npos) << file;
}

TEST_F(Animation, VideoWithoutFfmpegIsAClearErrorBeforeRendering) {
  const Outcome run =
      Lancer({"render", scene_, "--frames", "6", "-o", "f-%d.png", "--video", "v.mp4"},
             {"PATH=/nonexistent"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--video v.mp4 needs the 'ffmpeg' command, which is not in PATH"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(Files(), std::vector<std::string>{"crossing.scn"});
}

TEST_F(Animation, SetCannotChangeThePredefinedClock) {
  const Outcome run = Lancer({"render", scene_, "--set", "clock=0.5", "-o", "x.png"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("'--set clock=0.5': 'clock' is predefined, not a top-level 'let'; set it "
                         "with --clock 0.5 (or --frames N)"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(Files(), std::vector<std::string>{"crossing.scn"});
  // A scene's own 'let clock' shadows the predefined one, and --set replaces it.
  Write("own.scn", std::string("let clock = 0.0\n") + kCrossing);
  ASSERT_EQ(Lancer({"render", "own.scn", "--set", "clock=1", "-o", "own.png"}).exit_code, 0);
  ASSERT_EQ(Lancer({"render", scene_, "--clock", "1", "-o", "at1.png"}).exit_code, 0);
  EXPECT_EQ(Bytes("own.png"), Bytes("at1.png"));
}

#ifdef LANCER_MPIRUN

// Under AddressSanitizer, what Open MPI allocates for good at start is not ours to report.
// Open MPI has no frame pointers: the stacks of its allocations reach its libraries (which the
// suppressions name) only when unwound slowly.
const std::vector<std::string> kMpiEnvironment = {
    "LSAN_OPTIONS=suppressions=" LANCER_SOURCE_DIR
    "/tests/open-mpi.supp:print_suppressions=0:fast_unwind_on_malloc=0"};

class Distributed : public Animation {
 protected:
  Outcome MpiRun(int ranks, std::vector<std::string> arguments,
                 const std::function<bool(pid_t)>& while_running = {},
                 const std::string& binary = LANCER_BINARY) {
    arguments.insert(arguments.begin(), {LANCER_MPIRUN, "--allow-run-as-root", "--oversubscribe",
                                         "-np", std::to_string(ranks), binary});
    // A session folder of its own: mpiruns started at once race to create the shared one.
    const fs::path session = dir_.string() + ".ompi";
    fs::create_directories(session);
    std::vector<std::string> environment = kMpiEnvironment;
    environment.push_back("OMPI_MCA_orte_tmpdir_base=" + session.string());
    return Execute(arguments, dir_, environment, while_running);
  }
  void TearDown() override {
    Animation::TearDown();
    fs::remove_all(dir_.string() + ".ompi");
  }
};

TEST_F(Distributed, AStillInTilesIsByteIdenticalOnOneTwoAndThreeRanks) {
  const std::vector<std::string> still = {
      "render", kAnimatedOrrery, "--clock", "0.3",       "--width",
      "120",    "--height",      "90",      "--threads", "1"};
  std::vector<std::string> alone = still;
  alone.insert(alone.end(), {"-o", "alone.png"});
  ASSERT_EQ(Lancer(alone).exit_code, 0);
  for (int ranks : {1, 2, 3}) {
    SCOPED_TRACE(ranks);
    const std::string name = "ranks" + std::to_string(ranks) + ".png";
    std::vector<std::string> arguments = still;
    arguments.insert(arguments.end(), {"-o", name});
    const Outcome run = MpiRun(ranks, arguments);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_EQ(Bytes(name), Bytes("alone.png"));
    if (ranks > 1) {
      EXPECT_NE(run.out.find(" on " + std::to_string(ranks) + " ranks"), std::string::npos);
    }
  }
}

TEST_F(Distributed, AnAnimationIsByteIdenticalOnOneTwoAndThreeRanks) {
  const std::vector<std::string> animation = {
      "render", kAnimatedOrrery, "--frames", "6", "--width", "64", "--height", "48", "--quiet"};
  std::vector<std::string> alone = animation;
  alone.insert(alone.end(), {"-o", "alone/f-%d.png"});
  ASSERT_EQ(Lancer(alone).exit_code, 0);
  for (int ranks : {1, 2, 3}) {
    SCOPED_TRACE(ranks);
    const std::string folder = "ranks" + std::to_string(ranks);
    std::vector<std::string> arguments = animation;
    arguments.insert(arguments.end(), {"-o", folder + "/f-%d.png"});
    const Outcome run = MpiRun(ranks, arguments);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    for (int frame = 0; frame < 6; ++frame) {
      const std::string name = "/f-" + std::to_string(frame) + ".png";
      EXPECT_EQ(Bytes(folder + name), Bytes("alone" + name)) << frame;
    }
  }
  EXPECT_NE(Bytes("alone/f-0.png"), Bytes("alone/f-5.png"));
}

TEST_F(Distributed, FewFramesOnManyRanksAreSplitIntoTilesAndStillIdentical) {
  ASSERT_EQ(Lancer({"render", scene_, "--frames", "2", "-o", "alone-%d.png", "--width", "70",
                    "--height", "50"})
                .exit_code,
            0);
  const Outcome run = MpiRun(3, {"render", scene_, "--frames", "2", "-o", "ranks-%d.png", "--width",
                                 "70", "--height", "50"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(Bytes("ranks-0.png"), Bytes("alone-0.png"));
  EXPECT_EQ(Bytes("ranks-1.png"), Bytes("alone-1.png"));
}

TEST_F(Distributed, BadInputIsReportedOnceByRankZero) {
  const std::string scene = Write("bad.scn", "put sphere radius 1 end\n");
  Outcome run = MpiRun(3, {"render", scene, "-o", "bad.png", "--color=never"});
  EXPECT_EQ(run.exit_code, 1);
  const std::string message = "error: 'sphere' needs a 'center'";
  ASSERT_NE(run.err.find(message), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find(message, run.err.find(message) + 1), std::string::npos) << run.err;
  run = MpiRun(3, {"render", scene_, "--frames", "2", "-o", "plain.png"});
  EXPECT_EQ(run.exit_code, 2);
  const std::string usage = "needs the frame number in the file name";
  ASSERT_NE(run.err.find(usage), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find(usage, run.err.find(usage) + 1), std::string::npos) << run.err;
  EXPECT_EQ(Files(), (std::vector<std::string>{"bad.scn", "crossing.scn"}));
}

// A ball from an included file (found with -I) whose speed is a 'let' that --set replaces.
TEST_F(Distributed, SetAndIncludeHoldOnEveryRankAndEveryFrame) {
  fs::create_directories(dir_ / "lib");
  Write("lib/ball.scn",
        "put sphere center 2.4 * speed * clock - 1.2, 0, 5 radius 0.5 color 255, 0, 0 end\n");
  Write("moving.scn", "let speed = 1.0\nput light intensity 1 end\ninclude \"ball.scn\"\n");
  const std::vector<std::string> animation = {
      "render", "moving.scn", "-I", "lib",      "--set", "speed=0.5", "--frames",
      "3",      "--width",    "40", "--height", "30",    "--quiet"};
  std::vector<std::string> alone = animation, ranks = animation;
  alone.insert(alone.end(), {"-o", "alone/f-%d.png"});
  ranks.insert(ranks.end(), {"-o", "ranks/f-%d.png"});
  ASSERT_EQ(Lancer(alone).exit_code, 0);
  const Outcome run = MpiRun(2, ranks);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (int frame = 0; frame < 3; ++frame) {
    const std::string name = "/f-" + std::to_string(frame) + ".png";
    EXPECT_EQ(Bytes("ranks" + name), Bytes("alone" + name)) << frame;
  }
  // At half speed the last frame (clock 1) is the crossing at clock 0.5.
  ASSERT_EQ(Lancer({"render", scene_, "--clock", "0.5", "--width", "40", "--height", "30", "-o",
                    "half.png"})
                .exit_code,
            0);
  EXPECT_EQ(Bytes("ranks/f-2.png"), Bytes("half.png"));
  EXPECT_NE(Bytes("ranks/f-2.png"), Bytes("ranks/f-0.png"));
}

// The pid of the process of `rank` among the children of mpirun (`parent`), or 0.
pid_t RankProcess(pid_t parent, int rank) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::istringstream stat(ReadFile(entry.path() / "stat"));
    std::string pid, command, state;
    pid_t parent_of = 0;
    stat >> pid >> command >> state >> parent_of;
    if (parent_of != parent) continue;
    const std::string environment = ReadFile(entry.path() / "environ");
    if (environment.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') !=
        std::string::npos)
      return static_cast<pid_t>(std::stoi(name));
  }
  return 0;
}

TEST_F(Distributed, AKilledRankFailsTheJobWithoutPartialFilesAndResumeFinishesIt) {
  // 128 samples: each frame lasts about 0.3-0.5 s (more under a sanitizer), so that the kill
  // lands while frames are left even when the machine is busy (at 16, all six were sometimes
  // done before this process saw the first one; at 64 too once primary rays went in packets).
  const std::vector<std::string> animation = {
      "render", kAnimatedOrrery, "--frames", "6",         "--width", "240", "--height",
      "180",    "--spp",         "128",      "--threads", "1",       "-o",  "out/f-%d.png"};
  // Once the first frame is written, rank 1 is killed as the out-of-memory killer would.
  bool killed = false;
  const Outcome run = MpiRun(2, animation, [&](pid_t mpirun) {
    if (!fs::exists(dir_ / "out") || fs::is_empty(dir_ / "out")) return true;
    const pid_t rank1 = RankProcess(mpirun, 1);
    if (rank1 == 0) return true;
    kill(rank1, SIGKILL);
    killed = true;
    return false;
  });
  ASSERT_TRUE(killed);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("rerun with --resume"), std::string::npos) << run.err;
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir_ / "out"))
    left.push_back("out/" + entry.path().filename().string());
  EXPECT_LT(left.size(), 6u);  // the job stopped short
  for (const std::string& file : left) {
    EXPECT_EQ(file.rfind("out/f-", 0), 0u) << file;  // frames, no temporary
    EXPECT_EQ(Image(file).width, 240) << file;       // each complete
  }
  // The same render alone, for reference, then the rerun on 2 ranks.
  std::vector<std::string> alone = animation;
  alone.back() = "alone/f-%d.png";
  ASSERT_EQ(Lancer(alone).exit_code, 0);
  std::vector<std::string> resume = animation;
  resume.push_back("--resume");
  const Outcome rerun = MpiRun(2, resume);
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.out.find("--resume: " + std::to_string(left.size()) + " of 6"), std::string::npos)
      << rerun.out;
  for (int frame = 0; frame < 6; ++frame) {
    const std::string name = "/f-" + std::to_string(frame) + ".png";
    EXPECT_EQ(Bytes("out" + name), Bytes("alone" + name)) << frame;
  }
}

TEST_F(Distributed, WithoutMpiRankZeroRendersAloneAndSaysSo) {
  ASSERT_EQ(
      Lancer({"render", scene_, "-o", "alone.png", "--width", "40", "--height", "30"}).exit_code,
      0);
  const Outcome run =
      MpiRun(2, {"render", scene_, "-o", "ranks.png", "--width", "40", "--height", "30"}, {},
             LANCER_WITHOUT_MPI);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string message = "started as 2 ranks, but this lancer was built without MPI";
  ASSERT_NE(run.err.find(message), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find(message, run.err.find(message) + 1), std::string::npos) << run.err;
  EXPECT_EQ(Bytes("ranks.png"), Bytes("alone.png"));
}

#endif  // LANCER_MPIRUN

}  // namespace
}  // namespace lancer
