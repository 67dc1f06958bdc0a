#include "lang/paths.h"

namespace lancer::lang {

std::string FolderOf(std::string_view file) {
  const std::size_t slash = file.find_last_of('/');
  if (slash == std::string_view::npos) return ".";
  if (slash == 0) return "/";
  return std::string(file.substr(0, slash));
}

std::string ResolveFromScene(std::string_view scene_file, std::string_view path) {
  if (path.empty() || path.front() == '/') return std::string(path);
  const std::size_t slash = scene_file.find_last_of('/');
  if (slash == std::string_view::npos) return std::string(path);
  return std::string(scene_file.substr(0, slash + 1)) + std::string(path);
}

}  // namespace lancer::lang
