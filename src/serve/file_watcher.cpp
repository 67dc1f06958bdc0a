#include "serve/file_watcher.h"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace lancer::serve {
namespace {

constexpr std::uint32_t kEvents =
    IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE | IN_DELETE | IN_MODIFY | IN_ATTRIB | IN_MOVED_FROM;

void SplitPath(const std::string& path, std::string& folder, std::string& name) {
  const std::size_t slash = path.find_last_of('/');
  folder = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  name = slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

FileWatcher::FileWatcher(int debounce_ms, std::function<void()> on_change)
    : debounce_ms_(debounce_ms), on_change_(std::move(on_change)) {
  inotify_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (pipe(wake_) != 0) wake_[0] = wake_[1] = -1;
  thread_ = std::thread([this] { Loop(); });
}

FileWatcher::~FileWatcher() {
  Stop();
  if (inotify_ >= 0) close(inotify_);
  for (int fd : wake_) {
    if (fd >= 0) close(fd);
  }
}

void FileWatcher::Stop() {
  if (stopping_.exchange(true)) return;
  if (wake_[1] >= 0) {
    const char byte = 0;
    [[maybe_unused]] const ssize_t written = write(wake_[1], &byte, 1);
  }
  if (thread_.joinable()) thread_.join();
}

bool FileWatcher::SetFiles(const std::vector<std::string>& files, std::string& error) {
  if (inotify_ < 0) {
    error = std::string("cannot watch files: ") + std::strerror(errno);
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Watched> watched;
  for (const std::string& file : files) {
    Watched entry;
    SplitPath(file, entry.folder, entry.name);
    // inotify gives the same descriptor for a folder watched twice.
    entry.watch = inotify_add_watch(inotify_, entry.folder.c_str(), kEvents);
    if (entry.watch < 0) {
      error = "cannot watch '" + entry.folder + "': " + std::strerror(errno);
      return false;
    }
    watched.push_back(entry);
  }
  for (const Watched& old : files_) {
    bool kept = false;
    for (const Watched& entry : watched) kept |= entry.watch == old.watch;
    if (!kept) inotify_rm_watch(inotify_, old.watch);
  }
  files_ = std::move(watched);
  return true;
}

bool FileWatcher::Matches(int watch, const char* name) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Watched& entry : files_) {
    if (entry.watch == watch && entry.name == name) return true;
  }
  return false;
}

void FileWatcher::Loop() {
  alignas(inotify_event) char buffer[16 * 1024];
  bool pending = false;
  while (!stopping_) {
    pollfd fds[2] = {{inotify_, POLLIN, 0}, {wake_[0], POLLIN, 0}};
    // Waiting with a change pending is the debounce: quiet for debounce_ms, then report.
    const int ready = poll(fds, 2, pending ? debounce_ms_ : -1);
    if (stopping_) break;
    if (ready == 0 && pending) {
      pending = false;
      on_change_();
      continue;
    }
    if (ready < 0 || !(fds[0].revents & POLLIN)) continue;
    const ssize_t length = read(inotify_, buffer, sizeof buffer);
    for (ssize_t offset = 0; offset < length;) {
      const auto* event = reinterpret_cast<const inotify_event*>(buffer + offset);
      if (event->mask & IN_Q_OVERFLOW) pending = true;
      if (event->len > 0 && Matches(event->wd, event->name)) pending = true;
      offset += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
    }
  }
}

}  // namespace lancer::serve
