#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <thread>

#include "cli/arguments.h"
#include "cli/cli.h"
#include "serve/watch_server.h"

extern char** environ;

namespace lancer::cli {
namespace {

constexpr const char* kWatchUsage =
    "usage: lancer watch [options] SCENE\n"
    "\n"
    "Serves a live preview of the scene on http://127.0.0.1:PORT/: each time the scene (or a\n"
    "file it includes) is saved, it is checked and re-rendered, first small and fast, then in\n"
    "full; the page shows the image, the progress and every diagnostic. The scene file is only\n"
    "read, never written. Stop with Ctrl-C.\n"
    "\n"
    "options:\n"
    "  --port N          port to listen on (default 8765; 0: any free port)\n"
    "  --host ADDRESS    address to listen on (default 127.0.0.1: this machine only)\n"
    "  --open            open the page in the default browser (xdg-open)\n"
    "  --width W, --height H, --spp N, --threads N, --depth N\n"
    "                    the full image, as for 'lancer render' (default 800 x 600, 4 spp)\n"
    "  and the limits of 'lancer check' (--max-steps N, ...).\n";

void OpenBrowser(const std::string& url) {
  const char* argv[] = {"xdg-open", url.c_str(), nullptr};
  pid_t pid;
  if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
    std::fprintf(stderr, "lancer watch: cannot run xdg-open; open %s yourself\n", url.c_str());
    return;
  }
  std::thread([pid] { waitpid(pid, nullptr, 0); }).detach();
}

// Parses the options into `options`; false (and a message printed) on bad usage.
bool ParseWatch(const std::vector<std::string>& list, serve::WatchOptions& options, bool& open,
                bool& help) {
  Arguments arguments(list);
  FrontEndOptions front_end;
  std::string value;
  while (!arguments.Done() && arguments.error().empty()) {
    if (arguments.Flag("--help") || arguments.Flag("-h")) {
      help = true;
      return true;
    }
    if (arguments.FrontEndOption(front_end)) continue;
    if (arguments.Option("--port", &value)) {
      options.port = static_cast<int>(arguments.Integer("--port", value, 0, 65535));
    } else if (arguments.Option("--host", &value)) {
      options.host = value;
    } else if (arguments.Flag("--open")) {
      open = true;
    } else if (arguments.Option("--width", &value)) {
      options.render.width = static_cast<int>(arguments.Integer("--width", value, 4, 20000));
    } else if (arguments.Option("--height", &value)) {
      options.render.height = static_cast<int>(arguments.Integer("--height", value, 4, 20000));
    } else if (arguments.Option("--spp", &value)) {
      options.render.samples_per_pixel =
          static_cast<int>(arguments.Integer("--spp", value, 1, 4096));
    } else if (arguments.Option("--threads", &value)) {
      options.render.threads = static_cast<int>(arguments.Integer("--threads", value, 1, 1024));
    } else if (arguments.Option("--depth", &value)) {
      options.render.depth = static_cast<int>(arguments.Integer("--depth", value, 0, 100));
    } else if (arguments.Peek().size() > 1 && arguments.Peek()[0] == '-') {
      arguments.Fail("unknown option '" + arguments.Peek() + "' (try 'lancer watch --help')");
    } else if (options.scene_path.empty()) {
      options.scene_path = arguments.Take();
    } else {
      arguments.Fail("one scene at a time: unexpected '" + arguments.Peek() + "'");
    }
  }
  if (arguments.error().empty() && options.scene_path.empty())
    arguments.Fail("no scene file given (try 'lancer watch --help')");
  struct stat status;
  if (arguments.error().empty() &&
      (stat(options.scene_path.c_str(), &status) != 0 || !S_ISREG(status.st_mode)))
    arguments.Fail("cannot read '" + options.scene_path + "': not a file");
  options.limits = front_end.limits;
  if (!arguments.error().empty()) {
    std::fprintf(stderr, "lancer watch: %s\n", arguments.error().c_str());
    return false;
  }
  return true;
}

}  // namespace

int WatchCommand(const std::vector<std::string>& arguments) {
  serve::WatchOptions options;
  bool open = false, help = false;
  if (!ParseWatch(arguments, options, open, help)) return kExitUsage;
  if (help) {
    std::fputs(kWatchUsage, stdout);
    return kExitOk;
  }
  // Ctrl-C and SIGTERM are taken by one thread that stops the server; the others never see them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  serve::WatchServer server(options);
  std::string error;
  if (!server.Bind(error)) {
    std::fprintf(stderr, "lancer watch: %s\n", error.c_str());
    return kExitUsage;
  }
  std::printf("lancer watch: %s on %s\n", options.scene_path.c_str(), server.url().c_str());
  std::fflush(stdout);
  if (open) OpenBrowser(server.url());
  std::thread stopper([&] {
    int signal_number = 0;
    sigwait(&signals, &signal_number);
    server.Stop();
  });
  server.Serve();
  // Serve returned: the server stopped on a signal.
  stopper.join();
  return kExitOk;
}

}  // namespace lancer::cli
