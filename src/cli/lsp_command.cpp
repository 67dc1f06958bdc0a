#include <cstdio>
#include <iostream>

#include "cli/arguments.h"
#include "cli/cli.h"
#include "serve/lsp_server.h"

namespace lancer::cli {
namespace {

constexpr const char* kLspUsage =
    "usage: lancer lsp [options]\n"
    "\n"
    "A Language Server Protocol server on stdin and stdout, for editors: diagnostics, hover,\n"
    "go to definition, completion and document symbols of scene files.\n"
    "\n"
    "options: the limits of 'lancer check' (--max-steps N, ...).\n";

}  // namespace

int LspCommand(const std::vector<std::string>& argument_list) {
  Arguments arguments(argument_list);
  FrontEndOptions options;
  while (!arguments.Done() && arguments.error().empty()) {
    if (arguments.Flag("--help") || arguments.Flag("-h")) {
      std::fputs(kLspUsage, stdout);
      return kExitOk;
    }
    if (arguments.FrontEndOption(options)) continue;
    // Editors start servers with --stdio; stdio is the only transport there is.
    if (arguments.Flag("--stdio")) continue;
    arguments.Fail("unknown argument '" + arguments.Peek() + "' (try 'lancer lsp --help')");
  }
  if (!arguments.error().empty()) {
    std::fprintf(stderr, "lancer lsp: %s\n", arguments.error().c_str());
    return kExitUsage;
  }
  std::ios::sync_with_stdio(false);
  serve::LspServer server(std::cin, std::cout, options.limits, nullptr);
  return server.Run();
}

}  // namespace lancer::cli
