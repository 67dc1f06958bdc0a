#include "cli/cli.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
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
    "  fmt FILE...       print scene files in the canonical layout (--check, -i)\n"
    "  watch FILE        live preview in the browser, re-rendered on every save\n"
    "  lsp               language server for editors (stdin/stdout)\n"
    "\n"
    "  lancer check --help, lancer render --help and lancer fmt --help list their options.\n"
    "  --help            show this help\n"
    "  --version         show the version\n";

}  // namespace

lang::LoadResult Load(const lang::SourceFile& source, const FrontEndOptions& options) {
  lang::LoadResult result = lang::LoadScene(source, options.limits, options.load);
  if (!options.warnings_as_errors) return result;
  for (lang::Diagnostic& diagnostic : result.diagnostics) {
    if (diagnostic.severity != lang::Severity::Warning) continue;
    diagnostic.severity = lang::Severity::Error;
    diagnostic.message += " [--warnings=error]";
    result.scene.reset();
  }
  return result;
}

void PrintDiagnostics(const lang::LoadResult& result, const FrontEndOptions& options) {
  const lang::SourceFile& source = *result.files.front().file;
  const std::vector<lang::Diagnostic>& diagnostics = result.diagnostics;
  bool color = false;
  if (options.color == lang::ColorMode::Always) {
    color = true;
  } else if (options.color == lang::ColorMode::Auto) {
    const char* no_color = std::getenv("NO_COLOR");
    color = ::isatty(STDERR_FILENO) && !(no_color && *no_color);
  }
  const std::string text = lang::RenderText(result.files, diagnostics, color);
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::size_t errors = 0;
  for (const lang::Diagnostic& d : diagnostics) errors += d.severity == lang::Severity::Error;
  if (errors > 0)
    std::fprintf(stderr, "%s: %zu %s\n", source.name().c_str(), errors,
                 errors == 1 ? "error" : "errors");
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
  if (command == "fmt") return FmtCommand(arguments);
  if (command == "watch") return WatchCommand(arguments);
  if (command == "lsp") return LspCommand(arguments);
  std::fprintf(stderr, "lancer: unknown command '%s' (try 'lancer --help')\n", command.c_str());
  return kExitUsage;
}

}  // namespace lancer::cli
