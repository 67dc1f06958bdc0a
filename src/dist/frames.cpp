#include "dist/frames.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace lancer::dist {
namespace {

// Reads the conversion that starts at pattern[at] == '%' (not "%%"): its width (0 for %d)
// and its length; false when it is not %d or %0Nd.
bool ReadConversion(const std::string& pattern, std::size_t at, int* width, std::size_t* length) {
  std::size_t i = at + 1;
  *width = 0;
  if (i < pattern.size() && pattern[i] == '0') {
    ++i;
    if (i >= pattern.size() || pattern[i] < '1' || pattern[i] > '9') return false;
    *width = pattern[i++] - '0';
  }
  if (i >= pattern.size() || pattern[i] != 'd') return false;
  *length = i + 1 - at;
  return true;
}

}  // namespace

double FrameClock(int index, int count) {
  return count > 1 ? static_cast<double>(index) / (count - 1) : 0.0;
}

bool HasFrameNumber(const std::string& pattern) {
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    return true;
  }
  return false;
}

std::optional<std::string> CheckFramePattern(const std::string& pattern) {
  const std::string where = "-o '" + pattern + "': ";
  int numbers = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    int width;
    std::size_t length;
    if (!ReadConversion(pattern, i, &width, &length)) {
      return where + "the frame number is written %d or %0Nd (such as %04d), found '" +
             pattern.substr(i, 4) + "'";
    }
    ++numbers;
    i += length - 1;
  }
  if (numbers == 0) {
    return where + "an animation needs the frame number in the file name, such as " +
           "'out/frame-%04d.png'";
  }
  if (numbers > 1) return where + "the frame number appears more than once";
  return std::nullopt;
}

std::string FramePath(const std::string& pattern, int index) {
  std::string path;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      path += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      path += '%';
      ++i;
      continue;
    }
    int width;
    std::size_t length;
    if (!ReadConversion(pattern, i, &width, &length)) {
      path += pattern[i];
      continue;
    }
    std::string number = std::to_string(index);
    if (static_cast<int>(number.size()) < width) number.insert(0, width - number.size(), '0');
    path += number;
    i += length - 1;
  }
  return path;
}

std::optional<std::string> CreateFolders(const std::string& path) {
  std::size_t slash = path.find('/', 1);
  while (slash != std::string::npos) {
    const std::string folder = path.substr(0, slash);
    if (::mkdir(folder.c_str(), 0777) != 0 && errno != EEXIST) {
      return "cannot create folder '" + folder + "': " + std::strerror(errno);
    }
    struct stat info;
    if (::stat(folder.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
      return "cannot create folder '" + folder + "': a file of that name is in the way";
    }
    slash = path.find('/', slash + 1);
  }
  return std::nullopt;
}

}  // namespace lancer::dist
