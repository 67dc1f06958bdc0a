#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lang/diagnostic.h"
#include "lang/limits.h"
#include "lang/source.h"
#include "scene/scene.h"
#include "serve/symbols.h"

namespace lancer::serve {

// What the editors and the preview want to know about one text: the diagnostics of the same
// front end as `lancer check`, the scene when it is correct, and the names it defines.
struct Analysis {
  std::vector<lang::Diagnostic> diagnostics;
  std::optional<scene::Scene> scene;  // present exactly when there is no error
  SymbolIndex symbols;
  // The files whose change changes the result: the scene's own file, then those it includes.
  std::vector<std::string> dependencies;
};

struct AnalyseOptions {
  lang::Limits limits;
  bool keep_scene = true;  // false: the scene is dropped (an editor only shows diagnostics)
  bool index = true;       // false: no symbol index (the preview only needs the included files)
};

// The one entry point shared by `lancer watch` and `lancer lsp`.
Analysis Analyse(const lang::SourceFile& source, const AnalyseOptions& options);

// The file an `include "path"` of the scene file `scene` names: a relative path is relative to
// the scene's folder.
std::string IncludedPath(const std::string& scene, const std::string& path);

// Counts the errors (not the warnings) of a list of diagnostics.
std::size_t ErrorCount(const std::vector<lang::Diagnostic>& diagnostics);

}  // namespace lancer::serve
