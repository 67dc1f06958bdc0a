#include "dist/video.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace lancer::dist {
namespace {

std::string Extension(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string extension = path.substr(dot);
  for (char& c : extension)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return extension;
}

// Runs argv (argv[0] a full path) with stdin closed; returns its exit status, or -1.
int Run(const std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    std::freopen("/dev/null", "r", stdin);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string FindProgram(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string folders = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= folders.size()) {
    std::size_t end = folders.find(':', start);
    if (end == std::string::npos) end = folders.size();
    const std::string folder = end > start ? folders.substr(start, end - start) : ".";
    const std::string candidate = folder + "/" + program;
    struct stat info;
    if (::stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    start = end + 1;
  }
  return "";
}

std::string NoFfmpegMessage(const std::string& video) {
  return "--video " + video +
         " needs the 'ffmpeg' command, which is not in PATH (on Debian: apt-get install ffmpeg); "
         "nothing was rendered";
}

std::optional<std::string> AssembleVideo(const std::string& ffmpeg, const std::string& pattern,
                                         int count, int fps, const std::string& video) {
  const std::string extension = Extension(video);
  const std::size_t slash = video.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "" : video.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? video : video.substr(slash + 1);
  // Same folder (so rename is atomic), same extension (ffmpeg picks the container by it).
  const std::string temporary =
      folder + "." + name + ".tmp" + std::to_string(::getpid()) + extension;
  std::vector<std::string> arguments = {
      ffmpeg, "-nostdin",   "-hide_banner",      "-loglevel",          "error",
      "-y",   "-framerate", std::to_string(fps), "-start_number",      "0",
      "-i",   pattern,      "-frames:v",         std::to_string(count)};
  if (extension == ".mp4" || extension == ".mov" || extension == ".mkv") {
    // H.264 in yuv420p plays everywhere, but needs even sides.
    for (const char* argument :
         {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"})
      arguments.push_back(argument);
  }
  arguments.push_back(temporary);
  const int status = Run(arguments);
  if (status != 0) {
    std::remove(temporary.c_str());
    return "cannot write '" + video + "': ffmpeg failed" +
           (status > 0 ? " with exit status " + std::to_string(status) : std::string());
  }
  if (std::rename(temporary.c_str(), video.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    return "cannot write '" + video + "': " + reason;
  }
  return std::nullopt;
}

}  // namespace lancer::dist
