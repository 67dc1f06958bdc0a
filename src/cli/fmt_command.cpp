#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "cli/arguments.h"
#include "cli/cli.h"
#include "lang/formatter.h"
#include "render/image_io.h"

namespace lancer::cli {
namespace {

constexpr const char* kFmtUsage =
    "usage: lancer fmt [--check | -i] [options] FILE...\n"
    "\n"
    "Prints each scene file ('-': standard input) in the canonical layout on stdout: the\n"
    "same tokens and line breaks, indented by two spaces per open block, one space between\n"
    "tokens, comments kept where they are (docs/language.md, 'Formatting'). A file with\n"
    "syntax errors is reported and left as it is. Exit status: 0 done, 1 some file has syntax\n"
    "errors (or, with --check, is not formatted), 2 bad usage or an unreadable or unwritable\n"
    "file.\n"
    "\n"
    "options:\n"
    "  --check                print nothing but the name of each file that is not formatted\n"
    "                         (one per line, on stdout); exit 1 if there is any\n"
    "  -i                     rewrite the files that are not formatted, in place (atomically:\n"
    "                         the old file stays whole until the new one replaces it)\n"
    "  --color=auto|always|never\n"
    "                         colour the diagnostics (auto: on a terminal, unless NO_COLOR is "
    "set)\n"
    "  --max-nesting N, --max-file-bytes N, --max-identifier-length N\n"
    "                         the front end's limits, as for lancer check\n";

enum class Mode { kPrint, kCheck, kInPlace };

// Rewrites `path` with `text`, keeping its permission bits (from the start); following a link, the
// file it names is rewritten. Returns false after printing why it could not.
bool Rewrite(const std::string& path, const std::string& text) {
  std::error_code error;
  const std::filesystem::path target = std::filesystem::canonical(path, error);
  const std::string file = error ? path : target.string();
  struct stat before {};
  const unsigned mode = ::stat(file.c_str(), &before) == 0 ? before.st_mode & 07777 : 0644;
  if (const std::optional<std::string> failure = render::WriteFileAtomically(file, text, mode)) {
    std::fprintf(stderr, "lancer fmt: %s\n", failure->c_str());
    return false;
  }
  return true;
}

// Formats one file as `mode` says; returns its exit status.
int FormatFile(const std::string& path, Mode mode, const FrontEndOptions& options) {
  std::optional<lang::SourceFile> file;
  std::string error;
  if (!lang::SourceFile::Read(path, options.limits.max_file_bytes, file, error)) {
    std::fprintf(stderr, "lancer fmt: %s\n", error.c_str());
    return kExitUsage;
  }
  const lang::SourceFile& source = *file;
  if (source.size() != source.text().size()) {
    std::fprintf(stderr, "lancer fmt: '%s' is larger than --max-file-bytes (%zu bytes)\n",
                 source.name().c_str(), options.limits.max_file_bytes);
    return kExitUsage;
  }
  const lang::FormatResult result = lang::FormatScene(source.text(), options.limits);
  if (!result.ok) {
    lang::LoadResult errors;
    errors.diagnostics = result.diagnostics;
    errors.files.push_back({&source, 0});
    PrintDiagnostics(errors, options);
    std::fprintf(stderr, "lancer fmt: '%s' is left as it is: it has syntax errors\n",
                 source.name().c_str());
    return kExitSceneError;
  }
  const bool formatted = result.text == source.text();
  if (mode == Mode::kPrint) {
    std::fwrite(result.text.data(), 1, result.text.size(), stdout);
  } else if (mode == Mode::kCheck) {
    if (!formatted) std::printf("%s\n", source.name().c_str());
    return formatted ? kExitOk : kExitSceneError;
  } else if (!formatted && !Rewrite(path, result.text)) {
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace

int FmtCommand(const std::vector<std::string>& argument_list) {
  Arguments arguments(argument_list);
  FrontEndOptions options;
  std::vector<std::string> files;
  Mode mode = Mode::kPrint;
  while (!arguments.Done()) {
    if (arguments.Flag("--help") || arguments.Flag("-h")) {
      std::fputs(kFmtUsage, stdout);
      return kExitOk;
    }
    const bool check = arguments.Flag("--check");
    if (check || arguments.Flag("-i")) {
      const Mode wanted = check ? Mode::kCheck : Mode::kInPlace;
      if (mode != Mode::kPrint && mode != wanted)
        arguments.Fail("--check and -i cannot be combined");
      mode = wanted;
      continue;
    }
    if (arguments.FrontEndOption(options)) continue;
    if (arguments.Peek().size() > 1 && arguments.Peek()[0] == '-') {
      arguments.Fail("unknown option '" + arguments.Peek() + "' (try 'lancer fmt --help')");
      break;
    }
    files.push_back(arguments.Take());
  }
  if (arguments.error().empty() && files.empty())
    arguments.Fail("no scene file given (try 'lancer fmt --help')");
  if (arguments.error().empty() && options.json)
    arguments.Fail("fmt prints text: --format=json is for check and render");
  // fmt reads only the syntax of each file: options that would change what the scene means
  // would be silently ignored, so they are refused.
  if (arguments.error().empty() && !options.load.include_folders.empty())
    arguments.Fail("fmt reads no included file: -I is for check and render");
  if (arguments.error().empty() && !options.load.overrides.empty())
    arguments.Fail("fmt does not evaluate the scene: --set is for check and render");
  for (const std::string& file : files)
    if (arguments.error().empty() && file == "-" && mode == Mode::kInPlace)
      arguments.Fail("-i rewrites files: it cannot format standard input ('-')");
  if (!arguments.error().empty()) {
    std::fprintf(stderr, "lancer fmt: %s\n", arguments.error().c_str());
    return kExitUsage;
  }
  int status = kExitOk;
  for (const std::string& path : files) status = std::max(status, FormatFile(path, mode, options));
  return status;
}

}  // namespace lancer::cli
