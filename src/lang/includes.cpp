#include "lang/includes.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "lang/diagnostic.h"
#include "lang/paths.h"

namespace lancer::lang {
namespace {

bool IsFolder(const std::string& path) {
  struct stat status;
  return ::stat(path.c_str(), &status) == 0 && S_ISDIR(status.st_mode);
}

std::string Join(const std::string& folder, std::string_view name) {
  if (folder.empty() || folder == ".") return std::string(name);
  return folder + (folder.back() == '/' ? "" : "/") + std::string(name);
}

}  // namespace

std::string StandardLibraryFolder() {
  char buffer[4096];
  const ssize_t length = ::readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (length > 0) {
    buffer[length] = 0;
    const std::string installed = FolderOf(buffer) + "/" + LANCER_STDLIB_FROM_BINARY;
    if (IsFolder(installed)) return installed;
  }
  if (IsFolder(LANCER_STDLIB_SOURCE_DIR)) return LANCER_STDLIB_SOURCE_DIR;
  return "";
}

std::string IncludeNotFoundMessage(const std::string& name, const std::vector<std::string>& tried,
                                   bool standard) {
  if (!name.empty() && name.front() == '/') return "cannot find '" + name + "' to include";
  std::string message = "cannot find '" + name + "' to include; looked in";
  const std::size_t folders = tried.size() - (standard ? 1 : 0);
  std::vector<std::string> stored;  // the names ClosestName compares (views into these)
  for (std::size_t i = 0; i < tried.size(); ++i) {
    if (i < folders) {
      message += (i == 0 ? " '" : ", '") + tried[i] + "'";
    } else {
      message += folders == 0 ? " the standard library" : " and the standard library";
    }
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(tried[i], error)) {
      if (entry.path().extension() == ".scn") stored.push_back(entry.path().filename().string());
    }
  }
  const std::string_view base = std::string_view(name).substr(name.find_last_of('/') + 1);
  const std::vector<std::string_view> candidates(stored.begin(), stored.end());
  const std::string_view close = ClosestName(base, candidates);
  if (!close.empty()) message += "; did you mean '" + std::string(close) + "'?";
  return message;
}

bool IdentifyFile(const std::string& path, FoundFile& found) {
  struct stat status;
  if (::stat(path.c_str(), &status) != 0 || !S_ISREG(status.st_mode)) return false;
  found.path = path;
  found.device = status.st_dev;
  found.inode = status.st_ino;
  return true;
}

bool FindInclude(std::string_view name, std::string_view including,
                 const std::vector<std::string>& folders, const std::string& standard_library,
                 FoundFile& found, std::vector<std::string>& tried) {
  if (!name.empty() && name.front() == '/') {
    tried.push_back("/");
    return IdentifyFile(std::string(name), found);
  }
  tried.push_back(FolderOf(including));
  if (IdentifyFile(ResolveFromScene(including, name), found)) return true;
  for (const std::string& folder : folders) {
    tried.push_back(folder);
    if (IdentifyFile(Join(folder, name), found)) return true;
  }
  if (!standard_library.empty()) {
    tried.push_back(standard_library);
    if (IdentifyFile(Join(standard_library, name), found)) return true;
  }
  return false;
}

}  // namespace lancer::lang
