// The `lancer` binary as a user runs it: exit codes, messages, output files, signals.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "accel/simd.h"

namespace lancer {
namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;  // when the process exited
  int signal = 0;      // when a signal ended it
  std::string out, err;
};

struct Options {
  bool terminal_stderr = false;  // stderr on a pseudo-terminal instead of a pipe
  std::string cwd;
  std::vector<std::string> environment;  // extra NAME=VALUE
  int signal_after_ms = -1;              // send `signal_to_send` after this long
  int signal_to_send = SIGTERM;
  bool pipe_stdin = false;  // stdin is a pipe fed with `stdin_text` by a thread
  std::string stdin_text;
  std::string stdin_path;  // or stdin is this file opened for reading
};

// Runs the lancer binary with `arguments`, collecting stdout and stderr (60 s at most).
Result Lancer(const std::vector<std::string>& arguments, const Options& options = {}) {
  int out_pipe[2], err_pipe[2];
  EXPECT_EQ(pipe(out_pipe), 0);
  if (options.terminal_stderr) {
    EXPECT_EQ(openpty(&err_pipe[0], &err_pipe[1], nullptr, nullptr, nullptr), 0);
  } else {
    EXPECT_EQ(pipe(err_pipe), 0);
  }
  int in_pipe[2] = {-1, -1};
  if (options.pipe_stdin) {
    EXPECT_EQ(pipe(in_pipe), 0);
  }
  // A child that stops reading (a size limit) must not kill the test with SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  const pid_t pid = fork();
  if (pid == 0) {
    if (options.pipe_stdin) {
      dup2(in_pipe[0], 0);
      close(in_pipe[0]);
      close(in_pipe[1]);
    } else if (!options.stdin_path.empty()) {
      const int fd = open(options.stdin_path.c_str(), O_RDONLY);
      if (fd < 0) _exit(127);
      dup2(fd, 0);
    }
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    close(out_pipe[0]);
    close(err_pipe[0]);
    if (!options.cwd.empty() && chdir(options.cwd.c_str()) != 0) _exit(127);
    for (const std::string& variable : options.environment)
      putenv(const_cast<char*>(variable.c_str()));
    std::vector<char*> argv;
    std::string binary = LANCER_BINARY;
    argv.push_back(binary.data());
    for (const std::string& argument : arguments)
      argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  std::thread feeder;
  if (options.pipe_stdin) {
    close(in_pipe[0]);
    feeder = std::thread([fd = in_pipe[1], &text = options.stdin_text] {
      for (std::size_t done = 0; done < text.size();) {
        const ssize_t wrote = write(fd, text.data() + done, text.size() - done);
        if (wrote <= 0) break;  // the reader has gone
        done += static_cast<std::size_t>(wrote);
      }
      close(fd);
    });
  }
  Result run;
  const auto start = std::chrono::steady_clock::now();
  bool signalled = false;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_pipes = 2;
  while (open_pipes > 0) {
    const auto elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::steady_clock::now() - start)
                             .count();
    if (options.signal_after_ms >= 0 && !signalled && elapsed >= options.signal_after_ms) {
      kill(pid, options.signal_to_send);
      signalled = true;
    }
    if (elapsed > 60000) {
      kill(pid, SIGKILL);
      ADD_FAILURE() << "lancer did not finish within 60 s";
    }
    if (poll(fds, 2, 10) <= 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP))) continue;
      char buffer[4096];
      const ssize_t got = read(fds[i].fd, buffer, sizeof buffer);
      // A pseudo-terminal reports EIO, not end of file, once the child has closed it.
      if (got <= 0) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_pipes;
      } else {
        (i == 0 ? run.out : run.err).append(buffer, static_cast<std::size_t>(got));
      }
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (feeder.joinable()) feeder.join();
  if (WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) run.signal = WTERMSIG(status);
  return run;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lancer_cli_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
  }
  std::string Read(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
  }
  // The image `scene` renders to with `arguments` (size, samples), once with each environment
  // variable given; an empty image where a render fails (the test fails too).
  std::vector<std::string> RenderEach(const std::string& scene,
                                      const std::vector<std::string>& environments,
                                      const std::vector<std::string>& arguments) {
    std::vector<std::string> images;
    for (const std::string& environment : environments) {
      const std::string out = (dir_ / ("image" + std::to_string(images.size()) + ".png")).string();
      std::vector<std::string> command = {"render", scene, "-o", out, "--quiet"};
      command.insert(command.end(), arguments.begin(), arguments.end());
      Options options;
      options.environment = {environment};
      const Result run = Lancer(command, options);
      EXPECT_EQ(run.exit_code, 0) << environment << ": " << run.err;
      images.push_back(run.exit_code == 0 ? Read(out) : std::string());
    }
    return images;
  }
  std::vector<std::string> Files() {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

const std::string kAnnexA = std::string(LANCER_SOURCE_DIR) + "/examples/annex-a.scn";
const std::string kBall =
    "put light intensity 1 end\nput sphere center 0, 0, 5 radius 1 color 255, 0, 0 end\n";

TEST_F(Cli, CheckReportsOkWithCounts) {
  const Result run = Lancer({"check", kAnnexA});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out, kAnnexA + ": ok (7 objects, 1 light)\n");
  EXPECT_EQ(run.err, "");
}

TEST_F(Cli, CheckSaysObjectAndLightInTheSingular) {
  const std::string scene = Write("one.scn", kBall);
  EXPECT_EQ(Lancer({"check", scene}).out, scene + ": ok (1 object, 1 light)\n");
  const std::string two = Write("two.scn", std::string(kBall) + kBall);
  EXPECT_EQ(Lancer({"check", two}).out, two + ": ok (2 objects, 2 lights)\n");
}

// The dump's values are worked out by hand: the colour 255, 0, 0 is 1, 0, 0; a light with no
// rotation travels straight down; the defaults of section 5 of docs/language.md.
TEST_F(Cli, CheckDumpPrintsTheEvaluatedSceneAfterTheOkLine) {
  const std::string scene = Write(
      "s.scn", std::string(kBall) + "camera angle 0.5 end\nambient 0.25\n" +
                   "put plane shift -2 ks 0.5 end put box center 1, 2, 3 length 4, 5, 6 end\n");
  const Result run = Lancer({"check", "--dump", scene});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.err, "");
  const std::string texture = " kd 1 ks 0 phong 1 reflect 0 color ";
  EXPECT_EQ(run.out, scene + ": ok (3 objects, 1 light)\n" +
                         "ambient 0.25 0.25 0.25\n"
                         "camera distance 1 angle 0.5 aperture 0\n"
                         "light direction 0 -1 0 intensity 1 1 1\n"
                         "sphere center 0 0 5 radius 1" +
                         texture + "1 0 0\n" +
                         "plane normal 0 1 0 shift -2 kd 1 ks 0.5 phong 1 reflect 0.5 color 1 1 1\n"
                         "box center 1 2 3 lengths 4 5 6 axis_x 1 0 0 axis_y 0 1 0 axis_z 0 0 1" +
                         texture + "1 1 1\n");
}

// --threads sets the threads of the load: a loop of 10^4 puts (long enough for a second
// thread) gives the same count, dump and warning on one thread as on two; 0 is refused.
TEST_F(Cli, CheckThreadsLoadTheSameScene) {
  const std::string scene =
      Write("loop.scn", "for i = 0 to 9999\n  put sphere center i, 0, 5 radius 0.25 end\nend\n");
  const Result one = Lancer({"check", "--dump", "--threads", "1", scene});
  const Result two = Lancer({"check", "--dump", "--threads", "2", scene});
  EXPECT_EQ(one.exit_code, 0);
  EXPECT_EQ(two.exit_code, 0);
  const std::string ok = scene + ": ok (10000 objects, 0 lights)\n";
  ASSERT_EQ(one.out.compare(0, ok.size(), ok), 0) << one.out.substr(0, 200);
  // The 10^4th sphere, the last line of the dump: center 9999 0 5.
  const std::string last =
      "sphere center 9999 0 5 radius 0.25 kd 1 ks 0 phong 1 reflect 0 color 1 1 1\n";
  ASSERT_GE(one.out.size(), last.size());
  EXPECT_EQ(one.out.substr(one.out.size() - last.size()), last);
  EXPECT_EQ(two.out, one.out);
  EXPECT_NE(one.err.find("warning: the scene has objects but no light"), std::string::npos);
  EXPECT_EQ(two.err, one.err);
  const Result zero = Lancer({"check", "--threads", "0", scene});
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_EQ(zero.err, "lancer check: --threads must be between 1 and 1024, found 0\n");
}

TEST_F(Cli, CheckDumpIsTextOnly) {
  const Result run = Lancer({"check", "--dump", "--format=json", Write("s.scn", kBall)});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "lancer check: --dump prints text: it cannot be combined with --format=json\n");
}

TEST_F(Cli, WarningsKeepExitZeroUnlessWarningsAreErrors) {
  const std::string scene = Write("dim.scn",
                                  "put light rotation 0,0,0 intensity 1 end\n"
                                  "put sphere center 0,0,5 radius 1 color 1, 0.5, 0 end\n");
  const Result warned = Lancer({"check", "--color=never", scene});
  EXPECT_EQ(warned.exit_code, 0);
  EXPECT_NE(warned.err.find(scene + ":2:34: warning: colour 1, 0.5, 0 looks like a 0..1 colour"),
            std::string::npos)
      << warned.err;
  EXPECT_EQ(warned.out, scene + ": ok (1 object, 1 light)\n");
  const Result json = Lancer({"check", "--format=json", scene});
  EXPECT_EQ(json.exit_code, 0);
  EXPECT_NE(json.out.find("\"severity\":\"warning\""), std::string::npos) << json.out;
  EXPECT_NE(json.out.find("colour-scale"), std::string::npos) << json.out;
  const Result strict = Lancer({"check", "--color=never", "--warnings=error", scene});
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_NE(strict.err.find(":2:34: error: colour 1, 0.5, 0"), std::string::npos) << strict.err;
  EXPECT_EQ(strict.out, "");
  const Result render = Lancer({"render", "--warnings=error", scene, "-o",
                                (dir_ / "dim.png").string(), "--width", "8", "--height", "6"});
  EXPECT_EQ(render.exit_code, 1);
  EXPECT_FALSE(fs::exists(dir_ / "dim.png"));
  EXPECT_EQ(Lancer({"check", "--warnings=maybe", scene}).exit_code, 2);
}

Options Piped(std::string text) {
  Options options;
  options.pipe_stdin = true;
  options.stdin_text = std::move(text);
  return options;
}

TEST_F(Cli, CheckReadsStandardInputForADash) {
  const Result run = Lancer({"check", "-"}, Piped(kBall));
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.out, "<stdin>: ok (1 object, 1 light)\n");
  const Result bad = Lancer({"check", "--color=never", "-"}, Piped("put boul\n"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err,
            "<stdin>:1:5: error: unknown variable 'boul'\n"
            "    1 | put boul\n"
            "      |     ^~~~\n"
            "<stdin>: 1 error\n");
}

// A pipe is read up to the limit and no further: the feeder of a megabyte is left unread.
TEST_F(Cli, APipeLargerThanTheLimitIsRefusedWithoutReadingIt) {
  std::string big;
  while (big.size() < (1 << 20)) big += "# a comment line to make the scene large\n";
  const Result run = Lancer({"check", "--max-file-bytes", "1000", "-"}, Piped(big));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err.rfind("<stdin>:1:1: error: the input has more than the limit of 1000 bytes "
                          "(it was read no further)\n",
                          0),
            0u)
      << run.err;
  // Exactly at the limit is accepted.
  const std::string scene = kBall;
  const Result at_limit =
      Lancer({"check", "--max-file-bytes", std::to_string(scene.size()), "-"}, Piped(scene));
  EXPECT_EQ(at_limit.out, "<stdin>: ok (1 object, 1 light)\n") << at_limit.err;
  const Result over =
      Lancer({"check", "--max-file-bytes", std::to_string(scene.size() - 1), "-"}, Piped(scene));
  EXPECT_EQ(over.exit_code, 1);
}

TEST_F(Cli, AnEndlessStreamStopsAtTheLimit) {
  Options zero;
  zero.stdin_path = "/dev/zero";
  const Result run = Lancer({"check", "--max-file-bytes", "100000", "-"}, zero);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("the input has more than the limit of 100000 bytes"), std::string::npos)
      << run.err;
}

// The scene on stdin is the red ball 5 ahead, lit from straight above: the centre pixel sees
// the side the light grazes, red from the ambient light alone (0.1 * 255 = 25.5); the corner
// sees nothing (black). One sample per pixel: the ray through its centre.
TEST_F(Cli, RenderReadsStandardInputForADash) {
  const std::string image = (dir_ / "ball.ppm").string();
  const Result run =
      Lancer({"render", "-", "-o", image, "--width", "9", "--height", "9", "--spp", "1", "--quiet"},
             Piped(kBall));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const std::string ppm = Read(image);
  const std::string header = "P6\n9 9\n255\n";
  ASSERT_EQ(ppm.size(), header.size() + 9 * 9 * 3);
  EXPECT_EQ(ppm.substr(0, header.size()), header);
  const std::size_t centre = header.size() + (4 * 9 + 4) * 3;
  EXPECT_NEAR(static_cast<unsigned char>(ppm[centre]), 25.5, 0.5);
  EXPECT_EQ(ppm[centre + 1], 0);
  EXPECT_EQ(ppm[centre + 2], 0);
  EXPECT_EQ(ppm.substr(header.size(), 3), std::string(3, '\0'));
  // Without -o the image is stdin.png in the current folder.
  Options in_dir = Piped(kBall);
  in_dir.cwd = dir_.string();
  fs::remove(image);
  EXPECT_EQ(Lancer({"render", "-", "--width", "4", "--height", "4", "--quiet"}, in_dir).exit_code,
            0);
  EXPECT_EQ(Files(), std::vector<std::string>{"stdin.png"});
}

TEST_F(Cli, CheckReportsEveryErrorClangStyleWithExitOne) {
  const std::string scene =
      Write("bad.scn", "put sphere center 0,0,0 radius 1\n  color 256, 0, 0 end\nput boul\n");
  const Result run = Lancer({"check", "--color=never", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(run.err, scene +
                         ":2:9: error: colour component 256 is outside 0..255\n"
                         "    2 |   color 256, 0, 0 end\n"
                         "      |         ^~~\n" +
                         scene +
                         ":3:5: error: unknown variable 'boul'\n"
                         "    3 | put boul\n"
                         "      |     ^~~~\n" +
                         scene + ": 2 errors\n");
}

TEST_F(Cli, ColourOnlyWhenAskedAndNeverWithNoColor) {
  const std::string scene = Write("bad.scn", "put 1\n");
  EXPECT_NE(Lancer({"check", "--color=always", scene}).err.find("\033["), std::string::npos);
  // stderr is a pipe here, so auto means no colour.
  EXPECT_EQ(Lancer({"check", scene}).err.find("\033["), std::string::npos);
  EXPECT_EQ(Lancer({"check", "--color=never", scene}).err.find("\033["), std::string::npos);
}

TEST_F(Cli, OnATerminalColourIsOnUnlessNoColorIsSet) {
  const std::string scene = Write("bad.scn", "put 1\n");
  Options terminal;
  terminal.terminal_stderr = true;
  EXPECT_NE(Lancer({"check", scene}, terminal).err.find("\033[1;31merror:"), std::string::npos);
  terminal.environment = {"NO_COLOR=1"};
  const Result plain = Lancer({"check", scene}, terminal);
  EXPECT_EQ(plain.err.find("\033["), std::string::npos);
  EXPECT_NE(plain.err.find("error: 'put' needs an object"), std::string::npos);
}

TEST_F(Cli, OnATerminalRenderShowsProgress) {
  Options terminal;
  terminal.terminal_stderr = true;
  const Result run = Lancer(
      {"render", kAnnexA, "-o", (dir_ / "a.png").string(), "--width", "400", "--height", "300"},
      terminal);
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.err.find("100%"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("elapsed"), std::string::npos) << run.err;
  const Result quiet = Lancer({"render", kAnnexA, "-o", (dir_ / "b.png").string(), "--width", "40",
                               "--height", "30", "--quiet"},
                              terminal);
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, "");
}

TEST_F(Cli, JsonDiagnosticsOnStdout) {
  const std::string scene =
      Write("bad.scn", "put sphere center 0,0,0 radius 1 color 256,0,0 end\n");
  const Result run = Lancer({"check", "--format=json", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.out,
            "[{\"file\":\"" + scene +
                "\",\"severity\":\"error\",\"kind\":\"colour-out-of-range\",\"message\":\"colour "
                "component 256 "
                "is outside "
                "0..255\",\"line\":1,\"column\":40,\"end_line\":1,\"end_column\":43,\"begin\":39,"
                "\"end\":42,\"notes\":[]}]\n");
  EXPECT_EQ(Lancer({"check", "--format=json", kAnnexA}).out, "[]\n");
}

// Well-formed UTF-8, decoded by hand: the lead byte gives the length, each continuation byte
// is 10xxxxxx, no overlong form, no surrogate, nothing past U+10FFFF.
bool IsUtf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char lead = static_cast<unsigned char>(text[i]);
    int length = lead < 0x80         ? 1
                 : (lead >> 5) == 6  ? 2
                 : (lead >> 4) == 14 ? 3
                 : (lead >> 3) == 30 ? 4
                                     : 0;
    if (length == 0 || i + length > text.size()) return false;
    std::uint32_t code = length == 1 ? lead : lead & (0x7F >> length);
    for (int k = 1; k < length; ++k) {
      const unsigned char next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return false;
      code = code << 6 | (next & 0x3F);
    }
    const std::uint32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < smallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF))
      return false;
    i += length;
  }
  return true;
}

// JSON allows no raw control character inside a string; the array's lines end with \n.
bool HasRawControlCharacters(const std::string& json) {
  for (char c : json) {
    if (static_cast<unsigned char>(c) < 0x20 && c != '\n') return true;
  }
  return false;
}

TEST_F(Cli, JsonIsUtf8WhateverTheBytesOfTheFileNameAndSource) {
  // A Latin-1 file name, and a source with a stray byte, a NUL, a control character and an
  // invalid sequence in an identifier.
  const char source[] = "put 1\nlet caf\xE9 = 2\n\x7F\x02put \0 z\n";
  const std::string scene = Write(
      "d\xE9"
      "cor\x01.scn",
      std::string(source, sizeof source - 1));
  const Result run = Lancer({"check", "--format=json", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(IsUtf8(run.out)) << run.out;
  EXPECT_FALSE(HasRawControlCharacters(run.out)) << run.out;
  // The file name's bad byte is U+FFFD, its control character escaped.
  const std::string name = (dir_ /
                            "d\xEF\xBF\xBD"
                            "cor\\u0001.scn")
                               .string();
  EXPECT_NE(run.out.find("\"file\":\"" + name + "\""), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\"kind\":\"invalid-utf8\""), std::string::npos) << run.out;
  // Render reports the same way.
  const Result render = Lancer({"render", "--format=json", scene, "-o", (dir_ / "x.png").string()});
  EXPECT_EQ(render.exit_code, 1);
  EXPECT_EQ(render.out, run.out);
}

TEST_F(Cli, RenderJsonPrintsTheDiagnosticsArrayFirst) {
  const std::string bad = Write("bad.scn", "put sphere center 0,0,0 radius 0 end\n");
  const Result failed = Lancer({"render", "--format=json", bad, "-o", (dir_ / "bad.png").string()});
  EXPECT_EQ(failed.exit_code, 1);
  EXPECT_EQ(failed.err, "");
  EXPECT_EQ(failed.out,
            "[{\"file\":\"" + bad +
                "\",\"severity\":\"error\",\"kind\":\"value-out-of-range\",\"message\":\"'radius' "
                "must be greater than 0, found 0\",\"line\":1,\"column\":32,\"end_line\":1,"
                "\"end_column\":33,\"begin\":31,\"end\":32,\"notes\":[]}]\n");
  EXPECT_FALSE(fs::exists(dir_ / "bad.png"));
  // A clean scene: the empty array, then the summary line.
  const std::string good = Write("good.scn", kBall);
  const std::string image = (dir_ / "good.ppm").string();
  const Result rendered =
      Lancer({"render", "--format=json", good, "-o", image, "--width", "8", "--height", "6"});
  EXPECT_EQ(rendered.exit_code, 0) << rendered.err;
  EXPECT_EQ(rendered.out.substr(0, rendered.out.find('\n') + 1), "[]\n");
  EXPECT_EQ(rendered.out.rfind(image + ": 8x6, 4 spp, ", std::string::npos),
            rendered.out.find('\n') + 1);
  EXPECT_TRUE(fs::exists(image));
}

TEST_F(Cli, UnreadableInputsAreOneLineAndExitTwo) {
  Result run = Lancer({"check", (dir_ / "missing.scn").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "lancer check: cannot read '" + (dir_ / "missing.scn").string() +
                         "': No such file or directory\n");
  run = Lancer({"check", dir_.string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "lancer check: cannot read '" + dir_.string() + "': it is a directory\n");
  const std::string file = Write("plain.scn", kBall);
  run = Lancer({"check", file + "/inside.scn"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("Not a directory"), std::string::npos);
  run = Lancer({"render", dir_.string(), "-o", (dir_ / "x.png").string()});
  EXPECT_EQ(run.exit_code, 2);
}

TEST_F(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(Lancer({}).exit_code, 2);
  EXPECT_EQ(Lancer({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(Lancer({"check"}).exit_code, 2);
  EXPECT_EQ(Lancer({"check", "--bogus", kAnnexA}).exit_code, 2);
  EXPECT_EQ(Lancer({"render", kAnnexA, "--width", "abc"}).exit_code, 2);
  EXPECT_EQ(Lancer({"render", kAnnexA, "--spp", "0"}).exit_code, 2);
  EXPECT_EQ(Lancer({"check", "--max-steps"}).exit_code, 2);
}

TEST_F(Cli, HelpAndVersion) {
  for (const auto& arguments : std::vector<std::vector<std::string>>{
           {"--help"}, {"check", "--help"}, {"render", "--help"}}) {
    const Result run = Lancer(arguments);
    EXPECT_EQ(run.exit_code, 0);
    EXPECT_NE(run.out.find("usage: lancer"), std::string::npos);
  }
  const Result version = Lancer({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("lancer ", 0), 0u);
}

TEST_F(Cli, RenderWritesPngByDefaultNamedAfterTheScene) {
  const std::string scene = Write("ball.scn", kBall);
  Options in_dir;
  in_dir.cwd = dir_.string();
  const Result run =
      Lancer({"render", scene, "--width", "32", "--height", "24", "--quiet"}, in_dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(Files(), (std::vector<std::string>{"ball.png", "ball.scn"}));
  EXPECT_EQ(Read((dir_ / "ball.png").string()).substr(0, 8), "\x89PNG\r\n\x1a\n");
}

TEST_F(Cli, RenderWritesPpmAndPrintsASummary) {
  const std::string scene = Write("ball.scn", kBall);
  const std::string out = (dir_ / "ball.ppm").string();
  const Result run = Lancer({"render", scene, "-o", out, "--width", "32", "--height", "24"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(Read(out).substr(0, 13), "P6\n32 24\n255\n");
  EXPECT_NE(run.out.find(out + ": 32x24, 4 spp, "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("Mrays/s"), std::string::npos);
}

TEST_F(Cli, StatsJsonIsTheLastLineOfStdout) {
  const std::string scene = Write("ball.scn", kBall);
  const Result run = Lancer({"render", scene, "-o", (dir_ / "b.png").string(), "--width", "16",
                             "--height", "12", "--stats=json"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  std::string last = run.out.substr(0, run.out.size() - 1);
  last = last.substr(last.rfind('\n') + 1);
  EXPECT_EQ(last.front(), '{');
  EXPECT_EQ(last.back(), '}');
  for (const char* key : {"\"load_seconds\":", "\"build_seconds\":", "\"render_seconds\":",
                          "\"shapes\":1,", "\"rays\":", "\"peak_rss_bytes\":", "\"simd\":\""}) {
    EXPECT_NE(last.find(key), std::string::npos) << key << " in " << last;
  }
}

// LANCER_SIMD forces the BVH walks' instruction set (the SSE2 4-wide trees, the AVX2 8-wide
// ones, or those with the AVX-512 16-ray packets; this machine has all three, elsewhere avx512
// falls back, as --stats reports): the images are the same bytes on every path, for the seed's
// Annex A and gallery scenes of spheres, CSG, boxes, glass and a mesh.
TEST_F(Cli, ImagesAreTheSameOnEverySimdPath) {
  const std::string examples = std::string(LANCER_SOURCE_DIR) + "/examples/";
  // vases at 320x240: a pixel there (252, 150) once differed, a mirror ray grazing the flat
  // base of a mesh that rests on the table (bvh.h, StillOpen).
  const std::pair<const char*, const char*> scenes[] = {{"annex-a", "160"},
                                                        {"sphereflake", "160"},
                                                        {"chess", "160"},
                                                        {"glass-and-lamp", "160"},
                                                        {"vases", "320"}};
  for (const auto& [name, width] : scenes) {
    SCOPED_TRACE(name);
    const std::string height = std::to_string(std::stoi(width) * 3 / 4);
    std::string images[3];
    int path = 0;
    for (const char* simd : {"sse2", "avx2", "avx512"}) {
      const std::string out = (dir_ / (std::string(name) + "." + simd + ".png")).string();
      Options options;
      options.environment = {std::string("LANCER_SIMD=") + simd};
      const Result run = Lancer({"render", examples + name + ".scn", "-o", out, "--width", width,
                                 "--height", height, "--spp", "4", "--stats=json", "--quiet"},
                                options);
      ASSERT_EQ(run.exit_code, 0) << run.err;
      const char* runs =
          accel::SimdName(accel::ChooseSimd(accel::ParseSimd(simd), accel::DetectedSimd()));
      EXPECT_NE(run.out.find(std::string("\"simd\":\"") + runs + "\""), std::string::npos)
          << run.out;
      images[path++] = Read(out);
    }
    ASSERT_GT(images[0].size(), 1000u);
    EXPECT_TRUE(images[0] == images[1]) << "the sse2 and avx2 images differ";
    EXPECT_TRUE(images[0] == images[2]) << "the sse2 and avx512 images differ";
  }
}

// Primary rays are traced in packets of 16 where the AVX-512 path runs (its sphere walk 16
// rays at once), of 8 where the AVX2 one does (LANCER_PACKETS=off: one by one): the images are
// the same bytes with packets of either width, without them and on the SSE2 path (no packets),
// for the seed's Annex A (a 4-wide tree), gallery scenes, and grids of spheres seen
// ambient-only, lit over a floor, of mirrors, through a lens, through a fisheye and from inside a
// glass sphere; and meshes: one instance turned and scaled (its tree walked by packets)
// ambient-only and lit, flat, with loose triangles in front (walked by packets too), and the
// gallery's vases (many instances: the top-level BVH ray by ray).
TEST_F(Cli, ImagesAreTheSameWithAndWithoutPackets) {
  const std::string examples = std::string(LANCER_SOURCE_DIR) + "/examples/";
  const std::string grid =
      "for i = 0 to 7\n for j = 0 to 7\n  for k = 0 to 7\n"
      "   put sphere center i - 3.5, j - 3.5, 10 + k radius 0.3 color 200, 100, 50 end\n"
      "  end\n end\nend\n";
  const std::string lit =
      "put light rotation -0.6, 0, 0.4 intensity 0.8 end\n"
      "put plane shift -4 reflect 0.3 end\n";
  const std::string mirror_grid =
      "for i = 0 to 7\n for j = 0 to 7\n  for k = 0 to 7\n"
      "   put sphere center i - 3.5, j - 3.5, 10 + k radius 0.42 reflect 0.4 color 200, 100, 50 "
      "end\n"
      "  end\n end\nend\n";
  const std::string vase = "put rotate scale mesh file \"" + examples + "models/vase.obj\"";
  const std::string triangles =
      "for i = 0 to 5\n for j = 0 to 3\n"
      "  put triangle a 0.25 * i - 0.7, 0.3 * j, -0.8 b 0.25 * i - 0.45, 0.3 * j, -0.7\n"
      "   c 0.25 * i - 0.6, 0.3 * j + 0.25, -0.75 color 50, 200, 90 end\n"
      " end\nend\n";
  const std::string scenes[] = {
      examples + "annex-a.scn", examples + "sphereflake.scn", examples + "chess.scn",
      Write("ambient.scn", "ambient 0.5\ncamera angle 0.8 end\n" + grid),
      Write("lit.scn", "camera angle 0.8 end\n" + lit + grid),
      // Mirror spheres: the first bounce's rays walked as groups (Accelerator::IntersectGroup).
      Write("mirror_grid.scn", "camera angle 0.8 end\n" + lit + mirror_grid),
      Write("lens.scn", "camera angle 0.8 aperture 0.4 distance 12 end\n" + lit + grid),
      Write("fisheye.scn", "camera angle 4 end\n" + lit + grid),
      Write("inside.scn",
            "camera position 0, 0, 8 look_at 0.5, 0.3, 20 angle 1.2 end\n"
            "put sphere center 0, 0, 8.5 radius 1 transparency 0.7 end\n" +
                lit + grid),
      examples + "vases.scn",
      Write("vase.scn", "ambient 0.5\ncamera position 0, 0.9, -2.2 look_at 0, 0.6, 0 end\n" + vase +
                            " smooth color 200, 100, 50 end by 1.2 end by 0.3, 0.5, 0.1 end\n"),
      Write("lit_vase.scn", "camera position 0, 1.5, -3 look_at 0, 0.6, 0 end\n" + lit + vase +
                                " color 200, 100, 50 kd 0.8 end by 1.2 end by 0.3, 0.5, 0.1 end\n"),
      Write("triangles.scn",
            "ambient 0.5\ncamera position 0, 0.9, -2.2 look_at 0, 0.6, 0 end\n" + vase +
                " color 200, 100, 50 end by 1.2 end by 0.3, 0.5, 0.1 end\n" + triangles)};
  for (const std::string& scene : scenes) {
    SCOPED_TRACE(scene);
    const std::vector<std::string> images =
        RenderEach(scene,
                   {"LANCER_PACKETS=on", "LANCER_PACKETS=off", "LANCER_SIMD=sse2",
                    "LANCER_SIMD=avx2", "LANCER_SIMD=avx512"},
                   {"--width", "160", "--height", "120", "--spp", "4"});
    ASSERT_GT(images[0].size(), 1000u);
    EXPECT_TRUE(images[0] == images[1]) << "the images with and without packets differ";
    EXPECT_TRUE(images[0] == images[2]) << "the images with packets and on sse2 differ";
    EXPECT_TRUE(images[0] == images[3]) << "the images with packets and on avx2 differ";
    EXPECT_TRUE(images[0] == images[4]) << "the images with packets and on avx512 differ";
  }
}

// The shadow rays toward the lights at infinity find their spheres in a grid across each
// light (LANCER_SHADOW_GRID=off: the sphere tree's walk): the same images, to the byte, for
// the gallery's scenes with such lights, and a lattice of mirror spheres over a floor, lit
// from two directions (one of them along an axis) and from a point.
TEST_F(Cli, ImagesAreTheSameWithAndWithoutShadowGrids) {
  const std::string examples = std::string(LANCER_SOURCE_DIR) + "/examples/";
  const std::string lattice =
      "camera angle 0.8 end\n"
      "put light rotation -0.6, 0, 0.4 intensity 0.6 end\n"
      "put light rotation 0, 0, 0 intensity 0.3 end\n"
      "put light position 3, 8, 2 intensity 0.3 end\n"
      "put plane shift -4 reflect 0.3 end\n"
      "for i = 0 to 9\n for j = 0 to 9\n  for k = 0 to 9\n"
      "   put sphere center i - 4.5, j - 4.5, 12 + k radius 0.42 reflect 0.4\n"
      "    color 200, 100 + 10 * k, 50 end\n"
      "  end\n end\nend\n";
  const std::string scenes[] = {examples + "annex-a.scn", examples + "sphereflake.scn",
                                examples + "mirrors.scn", examples + "orrery.scn",
                                examples + "chess.scn",   Write("lattice.scn", lattice)};
  for (const std::string& scene : scenes) {
    SCOPED_TRACE(scene);
    const std::vector<std::string> images =
        RenderEach(scene, {"LANCER_SHADOW_GRID=on", "LANCER_SHADOW_GRID=off"},
                   {"--width", "200", "--height", "150", "--spp", "1"});
    ASSERT_GT(images[0].size(), 1000u);
    EXPECT_TRUE(images[0] == images[1]) << "the images with and without shadow grids differ";
  }
}

TEST_F(Cli, ImagesAreTheSameWhateverTheThreads) {
  const std::string one = (dir_ / "one.ppm").string(), three = (dir_ / "three.ppm").string();
  EXPECT_EQ(
      Lancer({"render", kAnnexA, "-o", one, "--width", "80", "--height", "60", "--threads", "1"})
          .exit_code,
      0);
  EXPECT_EQ(
      Lancer({"render", kAnnexA, "-o", three, "--width", "80", "--height", "60", "--threads", "3"})
          .exit_code,
      0);
  EXPECT_EQ(Read(one), Read(three));
}

TEST_F(Cli, SceneErrorsExitOneAndWriteNothing) {
  const std::string scene = Write("bad.scn", "put sphere radius 1 end\n");
  const std::string out = Write("kept.png", "precious");
  const Result run = Lancer({"render", scene, "-o", out});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("'sphere' needs a 'center'"), std::string::npos) << run.err;
  EXPECT_EQ(Read(out), "precious");
  EXPECT_EQ(Files(), (std::vector<std::string>{"bad.scn", "kept.png"}));
}

TEST_F(Cli, UnwritableOrUnknownOutputsExitTwoBeforeRendering) {
  const std::string scene = Write("ball.scn", kBall);
  Result run = Lancer({"render", scene, "-o", (dir_ / "no" / "such" / "dir.png").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("does not exist"), std::string::npos) << run.err;
  run = Lancer({"render", scene, "-o", (dir_ / "ball.jpg").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(".png or .ppm"), std::string::npos) << run.err;
  EXPECT_EQ(Files(), (std::vector<std::string>{"ball.scn"}));
}

TEST_F(Cli, HugeImagesAndSampleCountsAreRefused) {
  Result run = Lancer({"render", kAnnexA, "-o", (dir_ / "x.png").string(), "--width", "1000000",
                       "--height", "1000000"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--max-pixels"), std::string::npos) << run.err;
  run = Lancer({"render", kAnnexA, "-o", (dir_ / "x.png").string(), "--spp", "100000"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--max-spp"), std::string::npos) << run.err;
  EXPECT_TRUE(Files().empty());
}

// A message states the range in force: the limits given, in whatever order, or the defaults
// (--max-spp 4096, --max-pixels 100000000).
TEST_F(Cli, RangesInMessagesAreTheLimitsInForce) {
  const std::string out = (dir_ / "x.png").string();
  const auto error = [&](std::vector<std::string> options) {
    std::vector<std::string> arguments = {"render", kAnnexA, "-o", out};
    arguments.insert(arguments.end(), options.begin(), options.end());
    const Result run = Lancer(arguments);
    EXPECT_EQ(run.exit_code, 2);
    return run.err;
  };
  EXPECT_EQ(error({"--spp", "0"}), "lancer render: --spp must be between 1 and 4096, found 0\n");
  EXPECT_EQ(error({"--spp", "5000000000"}),
            "lancer render: --spp must be between 1 and 4096, found 5000000000 (raise the limit "
            "with --max-spp)\n");
  const std::string seventeen =
      "lancer render: --spp must be between 1 and 16, found 17 (raise the limit with "
      "--max-spp)\n";
  EXPECT_EQ(error({"--max-spp", "16", "--spp", "17"}), seventeen);
  EXPECT_EQ(error({"--spp", "17", "--max-spp", "16"}), seventeen);
  EXPECT_EQ(error({"--width", "0"}),
            "lancer render: --width must be between 1 and 100000000, found 0\n");
  EXPECT_EQ(error({"--width", "1", "--height", "101", "--max-pixels", "100"}),
            "lancer render: --height must be between 1 and 100, found 101 (raise the limit with "
            "--max-pixels)\n");
  EXPECT_EQ(error({"--max-pixels", "100000000000", "--width", "2000000000"}),
            "lancer render: --width must be between 1 and 1000000000, found 2000000000\n");
  EXPECT_EQ(error({"--threads", "0"}),
            "lancer render: --threads must be between 1 and 1024, found 0\n");
  EXPECT_TRUE(Files().empty());
}

// A render interrupted by a signal (a large image, so that it is still running) leaves no file,
// and an existing output as it was.
TEST_F(Cli, InterruptedRenderLeavesNoFileAndKeepsTheOldOne) {
  for (int signal_number : {SIGINT, SIGTERM, SIGKILL}) {
    SCOPED_TRACE(signal_number);
    const std::string out = Write("picture.png", "precious");
    Options options;
    options.signal_after_ms = 300;
    options.signal_to_send = signal_number;
    const Result run = Lancer({"render", kAnnexA, "-o", out, "--width", "3000", "--height", "3000",
                               "--spp", "16", "--quiet"},
                              options);
    EXPECT_EQ(run.signal, signal_number) << "exit " << run.exit_code << ": " << run.err;
    EXPECT_EQ(Read(out), "precious");
    EXPECT_EQ(Files(), (std::vector<std::string>{"picture.png"}));
  }
}

}  // namespace
}  // namespace lancer

namespace lancer {
namespace {

// The background 51, 51, 51 (0.2) seen by every pixel: linear keeps 51; sRGB encodes 0.2 as
// 1.055 * 0.2^(1/2.4) - 0.055 = 0.48453, 124 of 255.
TEST_F(Cli, RenderGammaSrgbEncodesThePixels) {
  const std::string scene = Write("grey.scn", "background 51, 51, 51\n");
  const std::string linear = (dir_ / "linear.ppm").string(), srgb = (dir_ / "srgb.ppm").string();
  const std::vector<std::string> size = {"--width", "2", "--height", "2", "--quiet"};
  std::vector<std::string> args = {"render", scene, "-o", linear};
  args.insert(args.end(), size.begin(), size.end());
  ASSERT_EQ(Lancer(args).exit_code, 0);
  args = {"render", scene, "-o", srgb, "--gamma", "srgb"};
  args.insert(args.end(), size.begin(), size.end());
  ASSERT_EQ(Lancer(args).exit_code, 0);
  const std::string header = "P6\n2 2\n255\n";
  EXPECT_EQ(static_cast<unsigned char>(Read(linear)[header.size()]), 51);
  EXPECT_EQ(static_cast<unsigned char>(Read(srgb)[header.size()]), 124);
  const Result bad = Lancer({"render", scene, "-o", srgb, "--gamma", "2.2"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--gamma takes 'linear' or 'srgb', found '2.2'"), std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace lancer
