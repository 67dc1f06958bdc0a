#include "serve/analysis.h"

#include "lang/load_scene.h"

namespace lancer::serve {

Analysis Analyse(const lang::SourceFile& source, const AnalyseOptions& options) {
  Analysis analysis;
  lang::LoadResult result = lang::LoadScene(source, options.limits);
  analysis.diagnostics = std::move(result.diagnostics);
  if (options.keep_scene) analysis.scene = std::move(result.scene);
  if (options.index) analysis.symbols = SymbolIndex::Build(source.text());
  analysis.dependencies.push_back(source.name());
  return analysis;
}

std::size_t ErrorCount(const std::vector<lang::Diagnostic>& diagnostics) {
  std::size_t errors = 0;
  for (const lang::Diagnostic& d : diagnostics) errors += d.severity == lang::Severity::Error;
  return errors;
}

}  // namespace lancer::serve
