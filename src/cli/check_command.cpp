#include <cstdio>

#include "cli/arguments.h"
#include "cli/cli.h"
#include "scene/dump.h"

namespace lancer::cli {
namespace {

constexpr const char* kCheckUsage =
    "usage: lancer check [options] FILE...\n"
    "\n"
    "Checks each scene file ('-': standard input) and reports every error in it; prints\n"
    "'FILE: ok (N objects, M lights)' for a correct one. Exit status: 0 all correct, 1 some\n"
    "scene has errors, 2 bad usage or an unreadable file.\n"
    "\n"
    "options:\n"
    "  --format=text|json     diagnostics as text on stderr (default) or a JSON array on stdout\n"
    "  --dump                 after the ok line, print the evaluated scene (the canonical text\n"
    "                         of docs/language.md, 'The scene dump') on stdout\n"
    "  --warnings=warn|error  report warnings as warnings (default) or as errors (exit 1)\n"
    "  --color=auto|always|never\n"
    "                         colour the diagnostics (auto: on a terminal, unless NO_COLOR is "
    "set)\n"
    "  --threads N            threads that load a file (from 2: long 'for' loops and large\n"
    "                         files of literal puts use a second; default: all hardware)\n"
    "  -I DIR                 also look for included files in DIR (repeatable; after the\n"
    "                         including file's folder, before the standard library)\n"
    "  --set NAME=VALUE       replace the value of the top-level 'let NAME' (repeatable)\n"
    "  --max-nesting N        nesting depth of expressions and blocks (default 1000)\n"
    "  --max-recursion N      procedure calls in progress at once (default 200000)\n"
    "  --max-steps N          statements executed in all (default 100000000)\n"
    "  --max-objects N        shapes and lights put into the scene (default 10000000)\n"
    "  --max-file-bytes N     largest scene file accepted (default 2147483648)\n"
    "  --max-identifier-length N\n"
    "                         longest name accepted, in bytes (default 1024)\n";

}  // namespace

int CheckCommand(const std::vector<std::string>& argument_list) {
  Arguments arguments(argument_list);
  FrontEndOptions options;
  std::vector<std::string> files;
  bool dump = false;
  while (!arguments.Done()) {
    if (arguments.Flag("--help") || arguments.Flag("-h")) {
      std::fputs(kCheckUsage, stdout);
      return kExitOk;
    }
    if (arguments.FrontEndOption(options)) continue;
    if (arguments.Flag("--dump")) {
      dump = true;
      continue;
    }
    std::string value;
    if (arguments.Option("--threads", &value)) {
      options.load.threads = static_cast<int>(arguments.Integer("--threads", value, 1, 1024));
      continue;
    }
    if (arguments.Peek().size() > 1 && arguments.Peek()[0] == '-') {
      arguments.Fail("unknown option '" + arguments.Peek() + "' (try 'lancer check --help')");
      break;
    }
    files.push_back(arguments.Take());
  }
  if (arguments.error().empty() && files.empty())
    arguments.Fail("no scene file given (try 'lancer check --help')");
  if (arguments.error().empty() && dump && options.json)
    arguments.Fail("--dump prints text: it cannot be combined with --format=json");
  if (!arguments.error().empty()) {
    std::fprintf(stderr, "lancer check: %s\n", arguments.error().c_str());
    return kExitUsage;
  }
  int status = kExitOk;
  std::string json = "[";
  bool first = true;
  for (const std::string& path : files) {
    std::optional<lang::SourceFile> file;
    std::string error;
    if (!lang::SourceFile::Read(path, options.limits.max_file_bytes, file, error)) {
      std::fprintf(stderr, "lancer check: %s\n", error.c_str());
      status = kExitUsage;
      continue;
    }
    const lang::SourceFile& source = *file;
    const lang::LoadResult result = Load(source, options);
    if (options.json) {
      lang::AppendJson(result.files, result.diagnostics, json, first);
    } else {
      PrintDiagnostics(result, options);
      if (result.scene) {
        std::string included;
        for (std::size_t i = 1; i < result.files.size(); ++i)
          included += (i == 1 ? "; includes " : ", ") + result.files[i].file->name();
        std::printf("%s: ok (%s%s)\n", source.name().c_str(),
                    scene::SceneSummary(*result.scene).c_str(), included.c_str());
        if (dump) std::fputs(scene::DumpScene(*result.scene).c_str(), stdout);
      }
    }
    if (!result.scene && status == kExitOk) status = kExitSceneError;
  }
  if (options.json) std::printf("%s]\n", json.c_str());
  return status;
}

}  // namespace lancer::cli
