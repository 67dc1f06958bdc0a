#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lang/diagnostic.h"
#include "lang/limits.h"
#include "lang/source.h"
#include "scene/scene.h"

namespace lancer::lang {

// What a load takes besides the file and the limits.
struct LoadOptions {
  // Folders searched for an included file after the including file's own (-I, in order).
  std::vector<std::string> include_folders;
  // The standard library's folder; empty: StandardLibraryFolder() (lang/includes.h).
  std::string standard_library;
  bool find_standard_library = true;
  // --set name=value: replaces the value of the top-level 'let name' (checked against its type).
  std::vector<std::pair<std::string, std::string>> overrides;
  // The value of the predefined 'flottant' `clock` (the animation's time, docs/language.md).
  double clock = 0;
  // Top-level 'put's of literal blocks go straight into the scene (lang/flat_put.h); off,
  // every statement is parsed, checked and run (the tests and benchmarks compare the two).
  bool flat_fast_path = true;
};

struct LoadResult {
  std::optional<scene::Scene> scene;    // present exactly when there is no error
  std::vector<Diagnostic> diagnostics;  // errors and warnings, ordered by position
  // Every file of the load with the offset of its spans: the scene file first, at 0, then each
  // included file once (owned by `included`). Print the diagnostics with these.
  std::vector<SourceRange> files;
  std::vector<std::unique_ptr<SourceFile>> included;
};

// The front end, and the only place that writes the order of its stages: lex and parse one
// top-level item at a time, check it, and run it as soon as nothing it needs is still
// unknown (so a large flat scene never holds its whole syntax tree). Calls to procedures
// defined further down wait for the end of the file. Nothing of a file with errors runs
// after its first error, and no scene comes out of it.
// `include` reads other files at the top level, as if their text stood there, once each.
LoadResult LoadScene(const SourceFile& source, const Limits& limits,
                     const LoadOptions& options = {});

}  // namespace lancer::lang
