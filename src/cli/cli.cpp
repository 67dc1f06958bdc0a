#include "cli/cli.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

namespace lancer::cli {
namespace {

constexpr const char* kUsage =
    "usage: lancer <command> [options]\n"
    "\n"
    "commands:\n"
    "  check FILE...     check scene files and report every error\n"
    "  render FILE       render a scene to an image (PNG or PPM)\n"
    "\n"
    "  lancer check --help and lancer render --help list their options.\n"
    "  --help            show this help\n"
    "  --version         show the version\n";

}  // namespace

bool ReadFile(const std::string& path, std::string& text, std::string& error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error = "cannot read '" + path + "': " + std::strerror(errno);
    return false;
  }
  struct stat info;
  if (::fstat(fd, &info) != 0 || S_ISDIR(info.st_mode)) {
    error = "cannot read '" + path + "': " + (S_ISDIR(info.st_mode) ? "it is a directory" : std::strerror(errno));
    ::close(fd);
    return false;
  }
  text.clear();
  if (S_ISREG(info.st_mode)) text.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      error = "cannot read '" + path + "': " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    text.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fd);
  return true;
}

void PrintDiagnostics(const lang::SourceFile& source, const std::vector<lang::Diagnostic>& diagnostics,
                      const FrontEndOptions& options) {
  bool color = false;
  if (options.color == lang::ColorMode::Always) {
    color = true;
  } else if (options.color == lang::ColorMode::Auto) {
    const char* no_color = std::getenv("NO_COLOR");
    color = ::isatty(STDERR_FILENO) && !(no_color && *no_color);
  }
  const std::string text = lang::RenderText(source, diagnostics, color);
  std::fwrite(text.data(), 1, text.size(), stderr);
  if (!diagnostics.empty()) {
    const std::size_t count = diagnostics.size();
    std::fprintf(stderr, "%s: %zu %s\n", source.name().c_str(), count, count == 1 ? "error" : "errors");
  }
}

int Main(int argc, char** argv) {
  std::vector<std::string> arguments(argv + 1, argv + argc);
  if (arguments.empty()) {
    std::fputs(kUsage, stderr);
    return kExitUsage;
  }
  const std::string command = arguments.front();
  arguments.erase(arguments.begin());
  if (command == "--help" || command == "-h" || command == "help") {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  if (command == "--version") {
    std::printf("lancer 0.1.0\n");
    return kExitOk;
  }
  if (command == "check") return CheckCommand(arguments);
  if (command == "render") return RenderCommand(arguments);
  std::fprintf(stderr, "lancer: unknown command '%s' (try 'lancer --help')\n", command.c_str());
  return kExitUsage;
}

}  // namespace lancer::cli
