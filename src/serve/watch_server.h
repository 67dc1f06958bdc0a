#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "lang/limits.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "serve/http_server.h"

namespace lancer::serve {

class FileWatcher;

struct WatchOptions {
  std::string scene_path;
  std::string host = "127.0.0.1";  // loopback only unless told otherwise
  int port = 8765;                 // 0: any free port
  render::RenderOptions render;    // the full image; the preview is a quarter of each side
  lang::Limits limits;
  int debounce_ms = 40;
  bool log = true;  // one line per check or render on stderr
};

// `lancer watch`: serves a page that shows the scene's image and diagnostics, and checks and
// re-renders the scene each time it (or a file it includes) is saved. It only ever reads the
// scene. Serves its page, its script, the current image and an event stream; nothing else.
class WatchServer {
 public:
  explicit WatchServer(WatchOptions options);
  ~WatchServer();

  // Binds the address; false with a reason when it cannot (or the HTTP module is missing).
  bool Bind(std::string& error);
  std::string url() const;
  // Checks and renders once, then on every save, serving until Stop().
  void Serve();
  // Safe from another thread.
  void Stop();

 private:
  void Routes();
  void RequestBuild();
  void WorkerLoop();
  void Build(std::uint64_t generation);
  bool RenderStage(const scene::Scene& scene, bool preview, std::uint64_t generation);
  bool Stale(std::uint64_t generation);
  // Applies `change` to the published state and wakes the event streams.
  template <typename Change>
  void Publish(Change change);
  std::string EventStreamChunk(std::uint64_t& sent);

  WatchOptions options_;
  std::string http_error_;            // why http_ is null (declared first: its maker sets it)
  std::unique_ptr<HttpServer> http_;  // null when its module could not be loaded
  std::unique_ptr<FileWatcher> watcher_;
  int port_ = 0;

  std::mutex state_mutex_;
  std::condition_variable state_changed_;
  nlohmann::json state_;
  std::uint64_t state_version_ = 1;
  std::string png_;  // the last good image
  bool stopping_ = false;

  std::mutex work_mutex_;
  std::condition_variable work_;
  std::uint64_t requested_ = 0, started_ = 0;
  bool worker_stop_ = false;
  std::atomic<bool> cancel_{false};
  std::thread worker_;
};

}  // namespace lancer::serve
