#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "accel/simd.h"
#include "cli/arguments.h"
#include "cli/cli.h"
#include "dist/frames.h"
#include "dist/job.h"
#include "dist/launch.h"
#include "render/image_io.h"
#include "render/renderer.h"

namespace lancer::cli {
namespace {

constexpr const char* kRenderUsage =
    "usage: lancer render SCENE [options]\n"
    "\n"
    "Renders SCENE ('-': standard input) to an image. Exit status: 0 rendered, 1 the scene has "
    "errors, 2 bad usage,\n"
    "an unreadable scene or an unwritable output.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE      image to write, .png or .ppm (default: the scene's name with .png,\n"
    "                         in the current folder; stdin.png for '-'); written atomically\n"
    "  --width W, --height H  image size in pixels (default 800x600)\n"
    "  --spp N                samples per pixel, stratified (default 4)\n"
    "  --threads N            threads that load, build and render (default: all hardware)\n"
    "  --depth N              mirror and refraction bounces after the primary ray (default 5;\n"
    "                         0: none)\n"
    "  --gamma linear|srgb    pixel encoding: linear, round(255 c) (default, as the seed), or\n"
    "                         sRGB for viewing on a screen\n"
    "  --quiet                no progress bar and no summary line\n"
    "  --stats[=json]         time of each phase, shapes, rays and peak memory; json: one\n"
    "                         JSON object on the last line of stdout\n"
    "  --clock X              the value of 'clock' in the scene (default 0)\n"
    "  --frames N             an animation: frames 0..N-1, frame i at clock i / (N - 1); -o is\n"
    "                         then a pattern with the frame number, such as out/frame-%04d.png\n"
    "                         (default: the scene's name with -%04d.png); folders are created\n"
    "  --frame K              with --frames N: only frame K (clock K / (N - 1))\n"
    "  --resume               skip the frames (or the still) already written whole\n"
    "  --video FILE           with --frames: assemble the frames into FILE (.mp4, .gif, ...)\n"
    "                         with the ffmpeg command\n"
    "  --fps N                frames per second of the video (default 24)\n"
    "  under mpirun -np N (or srun), the ranks share the frames and the tiles of each frame;\n"
    "  rank 0 writes every file (see docs/distributed.md)\n"
    "  --max-pixels N         largest image accepted, width x height (default 100000000)\n"
    "  --max-spp N            most samples per pixel accepted (default 4096)\n"
    "  -I, --set, --color, --format, --max-nesting, --max-recursion, --max-steps, --max-objects,\n"
    "  --max-file-bytes, --max-identifier-length\n"
    "                         as for 'lancer check'\n";

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Said when a signal stops the frame loop (under mpirun: what ends the job when a rank dies).
const char* g_signal_note = nullptr;

extern "C" void OnSignal(int signal_number) {
  // Only async-signal-safe work: drop a half-written temporary, then die of the signal.
  render::RemoveTemporaryOnSignal();
  if (g_signal_note != nullptr) {
    ssize_t ignored = ::write(STDERR_FILENO, g_signal_note, std::strlen(g_signal_note));
    (void)ignored;
  }
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

constexpr std::int64_t kAnyInteger = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kAnyIntegerMax = std::numeric_limits<std::int64_t>::max();
// Image sides are ints; no side is longer than this whatever --max-pixels allows.
constexpr std::int64_t kLargestSide = 1'000'000'000;

// `value` within 1..max, the range in force once every option is read; the message names the
// option that raises the limit.
void CheckRange(Arguments& arguments, const std::string& name, std::int64_t value, std::int64_t max,
                const std::string& raise) {
  if (!arguments.error().empty() || (value >= 1 && value <= max)) return;
  arguments.Fail(
      name + " must be between 1 and " + std::to_string(max) + ", found " + std::to_string(value) +
      (value > max && max != kLargestSide ? " (raise the limit with " + raise + ")" : ""));
}

std::string DefaultOutput(const std::string& scene_path) {
  if (scene_path == "-") return "stdin.png";
  std::string name = scene_path.substr(scene_path.find_last_of('/') + 1);
  const std::size_t dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name.resize(dot);
  return name + ".png";
}

bool HasImageExtension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return false;
  std::string extension = path.substr(dot + 1);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == "png" || extension == "ppm";
}

// Fails early, before a long render, when the output folder cannot take the file.
bool OutputFolderWritable(const std::string& path, std::string& error) {
  const std::size_t slash = path.find_last_of('/');
  const std::string folder =
      slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    error = "cannot write '" + path + "': folder '" + folder + "' " +
            (errno == ENOENT ? "does not exist" : "is not writable");
    return false;
  }
  return true;
}

class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), start_(Clock::now()) {}
  void Update(double fraction) {
    if (!enabled_) return;
    const double elapsed = Seconds(start_);
    const int filled = static_cast<int>(fraction * 30);
    char bar[31];
    for (int i = 0; i < 30; ++i) bar[i] = i < filled ? '#' : '.';
    bar[30] = 0;
    if (fraction > 0.01) {
      std::fprintf(stderr, "\r[%s] %3d%%  elapsed %.1fs  left %.1fs ", bar,
                   static_cast<int>(fraction * 100), elapsed, elapsed / fraction - elapsed);
    } else {
      std::fprintf(stderr, "\r[%s] %3d%%  elapsed %.1fs ", bar, static_cast<int>(fraction * 100),
                   elapsed);
    }
  }
  void Finish() {
    if (enabled_) std::fprintf(stderr, "\r%60s\r", "");
  }

 private:
  bool enabled_;
  Clock::time_point start_;
};

// Shows the diagnostics of a load on stderr, or as a JSON array on stdout.
void ShowDiagnostics(const lang::LoadResult& result, const FrontEndOptions& front_end) {
  if (front_end.json) {
    std::string json = "[";
    bool first = true;
    lang::AppendJson(result.files, result.diagnostics, json, first);
    std::printf("%s]\n", json.c_str());
  } else {
    PrintDiagnostics(result, front_end);
  }
}

// Checks the animation options against each other; sets the output pattern's default.
void CheckAnimation(const AnimationOptions& animation, const std::string& scene_path,
                    std::string& output, Arguments& arguments) {
  if (animation.frame && animation.frames == 0)
    arguments.Fail("--frame K needs --frames N (the length of the animation)");
  if (animation.frame && *animation.frame >= animation.frames && animation.frames > 0) {
    arguments.Fail("--frame must be between 0 and " + std::to_string(animation.frames - 1) +
                   " for --frames " + std::to_string(animation.frames) + ", found " +
                   std::to_string(*animation.frame));
  }
  if (animation.clock && animation.frames > 0)
    arguments.Fail("--clock sets the time of a still; each of --frames has its own");
  if (!animation.video.empty() && (animation.frames == 0 || animation.frame))
    arguments.Fail("--video needs the whole animation: --frames N, without --frame");
  if (animation.frames == 0 || !arguments.error().empty()) return;
  if (output.empty()) {
    output = DefaultOutput(scene_path);
    output.insert(output.size() - 4, "-%04d");
  }
  if (animation.frame && !dist::HasFrameNumber(output)) return;  // one file, named as given
  if (auto error = dist::CheckFramePattern(output)) arguments.Fail(*error);
}

// The frames to render: the still, all of the animation, or its frame K.
std::vector<dist::Frame> FramesOf(const AnimationOptions& animation, const std::string& output) {
  if (animation.frames == 0) return {{0, animation.clock.value_or(0), output}};
  const int count = static_cast<int>(animation.frames);
  std::vector<dist::Frame> frames;
  for (int i = 0; i < count; ++i) {
    if (animation.frame && *animation.frame != i) continue;
    const std::string path = dist::HasFrameNumber(output) ? dist::FramePath(output, i) : output;
    frames.push_back({i, dist::FrameClock(i, count), path});
  }
  return frames;
}

// Animations, resumed renders and renders over MPI ranks: the frame loop of dist/.
int RenderFrames(const std::string& scene_path, const FrontEndOptions& front_end,
                 const render::RenderOptions& options, const AnimationOptions& animation,
                 const std::string& output, bool quiet, const dist::Launch& launch) {
  dist::Job job;
  job.scene_path = scene_path;
  job.limits = front_end.limits;
  job.load = front_end.load;
  job.warnings_as_errors = front_end.warnings_as_errors;
  job.render = options;
  job.frames = FramesOf(animation, output);
  job.animation = animation.frames > 0;
  job.frame_count = job.animation ? static_cast<int>(animation.frames) : 1;
  job.pattern = output;
  job.resume = animation.resume;
  job.video = animation.video;
  job.fps = static_cast<int>(animation.fps);
  job.quiet = quiet;
  job.show_diagnostics = [&front_end](const lang::LoadResult& result) {
    ShowDiagnostics(result, front_end);
  };
  ProgressBar progress(!quiet && launch.rank == 0 && ::isatty(STDERR_FILENO));
  job.progress = [&progress](double fraction) { progress.Update(fraction); };
  if (launch.rank == 0) {
    g_signal_note =
        "lancer render: stopped by a signal (under mpirun: a rank died, or the job was "
        "cancelled); the files written are complete, rerun with --resume for the rest\n";
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const dist::Outcome outcome = dist::RunJob(job);
  progress.Finish();
  switch (outcome) {
    case dist::Outcome::kOk:
      return kExitOk;
    case dist::Outcome::kSceneError:
      return kExitSceneError;
    case dist::Outcome::kFailed:
      return kExitUsage;
    case dist::Outcome::kLostRank:
      break;
  }
  return kExitLostRank;
}

}  // namespace

int RenderCommand(const std::vector<std::string>& argument_list) {
  Arguments arguments(argument_list);
  FrontEndOptions front_end;
  render::RenderOptions options;
  std::string scene_path, output, value;
  bool quiet = false, stats = false, stats_json = false;
  std::int64_t max_pixels = 100'000'000, max_spp = 4096;
  std::int64_t width = options.width, height = options.height, spp = options.samples_per_pixel;
  AnimationOptions animation;
  const dist::Launch launch = dist::DetectLaunch();
  while (!arguments.Done() && arguments.error().empty()) {
    if (arguments.Flag("--help") || arguments.Flag("-h")) {
      std::fputs(kRenderUsage, stdout);
      return kExitOk;
    }
    if (arguments.FrontEndOption(front_end)) continue;
    if (arguments.AnimationOption(animation)) continue;
    if (arguments.Option("-o", &output) || arguments.Option("--output", &output)) continue;
    // The ranges of --width, --height and --spp depend on limits that may come later.
    if (arguments.Option("--width", &value)) {
      width = arguments.Integer("--width", value, kAnyInteger, kAnyIntegerMax);
    } else if (arguments.Option("--height", &value)) {
      height = arguments.Integer("--height", value, kAnyInteger, kAnyIntegerMax);
    } else if (arguments.Option("--spp", &value)) {
      spp = arguments.Integer("--spp", value, kAnyInteger, kAnyIntegerMax);
    } else if (arguments.Option("--threads", &value)) {
      options.threads = static_cast<int>(arguments.Integer("--threads", value, 1, 1024));
      front_end.load.threads = options.threads;
    } else if (arguments.Option("--depth", &value)) {
      options.depth = static_cast<int>(arguments.Integer("--depth", value, 0, 100));
    } else if (arguments.Option("--gamma", &value)) {
      if (value == "srgb") {
        options.encoding = render::RenderOptions::Encoding::kSrgb;
      } else if (value == "linear") {
        options.encoding = render::RenderOptions::Encoding::kLinear;
      } else {
        arguments.Fail("--gamma takes 'linear' or 'srgb', found '" + value + "'");
      }
    } else if (arguments.Option("--max-pixels", &value)) {
      max_pixels = arguments.Integer("--max-pixels", value, 1, std::int64_t{1} << 40);
    } else if (arguments.Option("--max-spp", &value)) {
      max_spp = arguments.Integer("--max-spp", value, 1, 1'000'000'000);
    } else if (arguments.Flag("--quiet") || arguments.Flag("-q")) {
      quiet = true;
    } else if (arguments.Flag("--stats")) {
      stats = true;
    } else if (arguments.Option("--stats", &value)) {
      stats = true;
      if (value == "json")
        stats_json = true;
      else if (value != "text")
        arguments.Fail("--stats takes 'text' or 'json', found '" + value + "'");
    } else if (arguments.Peek().size() > 1 && arguments.Peek()[0] == '-') {
      arguments.Fail("unknown option '" + arguments.Peek() + "' (try 'lancer render --help')");
    } else if (scene_path.empty()) {
      scene_path = arguments.Take();
    } else {
      arguments.Fail("one scene at a time: unexpected '" + arguments.Peek() + "'");
    }
  }
  if (arguments.error().empty() && scene_path.empty())
    arguments.Fail("no scene file given (try 'lancer render --help')");
  CheckRange(arguments, "--width", width, std::min(kLargestSide, max_pixels), "--max-pixels");
  CheckRange(arguments, "--height", height, std::min(kLargestSide, max_pixels), "--max-pixels");
  CheckRange(arguments, "--spp", spp, max_spp, "--max-spp");
  if (arguments.error().empty() && width * height > max_pixels) {
    arguments.Fail("an image of " + std::to_string(width) + "x" + std::to_string(height) +
                   " has more than " + std::to_string(max_pixels) +
                   " pixels (raise the limit with --max-pixels)");
  }
  if (arguments.error().empty()) CheckAnimation(animation, scene_path, output, arguments);
  if (output.empty() && !scene_path.empty()) output = DefaultOutput(scene_path);
  if (arguments.error().empty() && !HasImageExtension(output)) {
    arguments.Fail("cannot write '" + output +
                   "': the image format is chosen by the extension, .png or .ppm");
  }
  std::string error;
  // Only rank 0 writes files, and only rank 0 speaks: bad usage is said once.
  std::string first_file = output;
  if (arguments.error().empty()) first_file = FramesOf(animation, output).front().path;
  if (arguments.error().empty() && launch.rank == 0 && animation.frames > 0) {
    if (auto folder_error = dist::CreateFolders(first_file)) arguments.Fail(*folder_error);
  }
  if (arguments.error().empty() && launch.rank == 0 && !OutputFolderWritable(first_file, error))
    arguments.Fail(error);
  if (!arguments.error().empty()) {
    // The other ranks end quietly: the job's status is rank 0's (mpirun would cut it short
    // at the first rank that fails).
    if (launch.rank != 0) return kExitOk;
    std::fprintf(stderr, "lancer render: %s\n", arguments.error().c_str());
    return kExitUsage;
  }
  options.width = static_cast<int>(width);
  options.height = static_cast<int>(height);
  options.samples_per_pixel = static_cast<int>(spp);
  if (animation.NeedsFrameLoop() || launch.size > 1)
    return RenderFrames(scene_path, front_end, options, animation, output, quiet, launch);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  const Clock::time_point load_start = Clock::now();
  std::optional<scene::Scene> scene;
  {
    std::optional<lang::SourceFile> file;
    if (!lang::SourceFile::Read(scene_path, front_end.limits.max_file_bytes, file, error)) {
      std::fprintf(stderr, "lancer render: %s\n", error.c_str());
      return kExitUsage;
    }
    // The source text is dropped at the end of this block, before rendering: only
    // diagnostics need it.
    const lang::SourceFile& source = *file;
    front_end.load.clock = animation.clock.value_or(0);
    lang::LoadResult result = Load(source, front_end);
    // Errors, or the warnings of a correct scene; in JSON always the array (`[]` when clean),
    // as the first line of stdout.
    ShowDiagnostics(result, front_end);
    if (!result.scene) return kExitSceneError;
    scene = std::move(result.scene);
  }
  const double load_seconds = Seconds(load_start);

  ProgressBar progress(!quiet && ::isatty(STDERR_FILENO));
  render::RenderStats render_stats;
  const render::Image image = render::Render(
      *scene, options, &render_stats, [&](double fraction) { progress.Update(fraction); }, nullptr);
  progress.Finish();

  const Clock::time_point write_start = Clock::now();
  if (auto write_error = render::WriteImage(output, image)) {
    std::fprintf(stderr, "lancer render: %s\n", write_error->c_str());
    return kExitUsage;
  }
  const double write_seconds = Seconds(write_start);
  const double total = Seconds(load_start);
  const double mrays =
      render_stats.render_seconds > 0 ? render_stats.rays / render_stats.render_seconds / 1e6 : 0;
  if (!quiet) {
    std::printf("%s: %dx%d, %d spp, %.2f s, %.1f Mrays/s\n", output.c_str(), options.width,
                options.height, options.samples_per_pixel, total, mrays);
  }
  if (stats) {
    struct rusage usage;
    ::getrusage(RUSAGE_SELF, &usage);
    const long long peak = static_cast<long long>(usage.ru_maxrss) * 1024;
    const std::size_t shapes = scene->ObjectCount();
    if (stats_json) {
      std::printf(
          "{\"load_seconds\":%.6f,\"build_seconds\":%.6f,\"render_seconds\":%.6f,\"write_seconds\":"
          "%.6f,"
          "\"total_seconds\":%.6f,\"shapes\":%zu,\"lights\":%zu,\"rays\":%llu,\"peak_rss_bytes\":%"
          "lld,"
          "\"width\":%d,\"height\":%d,\"spp\":%d,\"simd\":\"%s\"}\n",
          load_seconds, render_stats.build_seconds, render_stats.render_seconds, write_seconds,
          total, shapes, scene->lights.size(), static_cast<unsigned long long>(render_stats.rays),
          peak, options.width, options.height, options.samples_per_pixel,
          accel::SimdName(accel::DefaultSimd()));
    } else {
      std::printf("load     %8.3f s  (read, check, evaluate)\n", load_seconds);
      std::printf("build    %8.3f s  (BVH)\n", render_stats.build_seconds);
      std::printf("render   %8.3f s  (%.1f Mrays/s)\n", render_stats.render_seconds, mrays);
      std::printf("write    %8.3f s\n", write_seconds);
      std::printf("simd     %8s  (BVH walks)\n", accel::SimdName(accel::DefaultSimd()));
      std::printf("shapes   %8zu\nlights   %8zu\nrays     %8llu\npeak     %8.1f MiB\n", shapes,
                  scene->lights.size(), static_cast<unsigned long long>(render_stats.rays),
                  peak / 1048576.0);
    }
  }
  return kExitOk;
}

}  // namespace lancer::cli
