#include "serve/analysis.h"

#include "lang/load_scene.h"

namespace lancer::serve {

Analysis Analyse(const lang::SourceFile& source, const AnalyseOptions& options) {
  Analysis analysis;
  lang::LoadResult result = lang::LoadScene(source, options.limits);
  analysis.diagnostics = std::move(result.diagnostics);
  if (options.keep_scene) analysis.scene = std::move(result.scene);
  SymbolIndex symbols = SymbolIndex::Build(source.text());
  analysis.dependencies.push_back(source.name());
  for (const Include& include : symbols.includes())
    analysis.dependencies.push_back(IncludedPath(source.name(), include.path));
  if (options.index) analysis.symbols = std::move(symbols);
  return analysis;
}

std::string IncludedPath(const std::string& scene, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const std::size_t slash = scene.find_last_of('/');
  return slash == std::string::npos ? path : scene.substr(0, slash + 1) + path;
}

std::size_t ErrorCount(const std::vector<lang::Diagnostic>& diagnostics) {
  std::size_t errors = 0;
  for (const lang::Diagnostic& d : diagnostics) errors += d.severity == lang::Severity::Error;
  return errors;
}

}  // namespace lancer::serve
