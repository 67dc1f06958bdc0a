#pragma once

#include <optional>
#include <vector>

#include "lang/diagnostic.h"
#include "lang/limits.h"
#include "lang/source.h"
#include "scene/scene.h"

namespace lancer::lang {

struct LoadResult {
  std::optional<scene::Scene> scene;    // present exactly when there is no error
  std::vector<Diagnostic> diagnostics;  // errors and warnings, ordered by position
};

// The front end, and the only place that writes the order of its stages: lex and parse one
// top-level item at a time, check it, and run it as soon as nothing it needs is still
// unknown (so a large flat scene never holds its whole syntax tree). Calls to procedures
// defined further down wait for the end of the file. Nothing of a file with errors runs
// after its first error, and no scene comes out of it.
LoadResult LoadScene(const SourceFile& source, const Limits& limits);

}  // namespace lancer::lang
