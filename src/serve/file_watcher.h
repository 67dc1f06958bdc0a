#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace lancer::serve {

// Watches a list of files with inotify and calls `on_change` once a burst of changes to any
// of them has been quiet for `debounce_ms` (an editor's save is often several events: write,
// rename over, attribute change). It watches the files' folders, not the files, so that a
// save that replaces the file by renaming a new one over it is seen too.
class FileWatcher {
 public:
  FileWatcher(int debounce_ms, std::function<void()> on_change);
  ~FileWatcher();
  FileWatcher(const FileWatcher&) = delete;
  FileWatcher& operator=(const FileWatcher&) = delete;

  // Replaces the list of watched files (paths as given; relative to the current folder).
  // Returns false, with a reason, when a folder cannot be watched.
  bool SetFiles(const std::vector<std::string>& files, std::string& error);
  void Stop();

 private:
  void Loop();
  bool Matches(int watch, const char* name);

  int debounce_ms_;
  std::function<void()> on_change_;
  int inotify_ = -1;
  int wake_[2] = {-1, -1};  // a pipe that ends the loop
  std::mutex mutex_;
  struct Watched {
    int watch;
    std::string folder, name;
  };
  std::vector<Watched> files_;
  std::thread thread_;
  std::atomic<bool> stopping_{false};
};

}  // namespace lancer::serve
