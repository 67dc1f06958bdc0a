#include "serve/watch_server.h"

#include <chrono>
#include <cstdio>
#include <optional>

#include "lang/source.h"
#include "render/png_writer.h"
#include "serve/analysis.h"
#include "serve/file_watcher.h"
#include "serve/watch_page.h"

namespace lancer::serve {

using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

json DiagnosticsJson(const lang::SourceFile& source,
                     const std::vector<lang::Diagnostic>& diagnostics) {
  json list = json::array();
  for (const lang::Diagnostic& d : diagnostics) {
    const lang::LineColumn at = source.Locate(d.span.begin);
    json notes = json::array();
    for (const lang::Note& note : d.notes) {
      const lang::LineColumn note_at = source.Locate(note.span.begin);
      notes.push_back(
          {{"line", note_at.line}, {"column", note_at.column}, {"message", note.message}});
    }
    list.push_back({{"severity", d.severity == lang::Severity::Error ? "error" : "warning"},
                    {"kind", std::string(lang::KindName(d.kind))},
                    {"file", source.name()},
                    {"line", at.line},
                    {"column", at.column},
                    {"message", d.message},
                    {"notes", notes},
                    // file:line:col, the excerpt with its caret, and the notes, as `check` prints.
                    {"text", lang::RenderText(source, {d}, false)}});
  }
  return list;
}

}  // namespace

WatchServer::WatchServer(WatchOptions options)
    : options_(std::move(options)), http_(MakeHttpServer(http_error_)) {
  state_ = {{"scene", options_.scene_path},
            {"phase", "checking"},
            {"progress", 0.0},
            {"diagnostics", json::array()},
            {"errors", 0},
            {"image", nullptr},
            {"stats", nullptr},
            {"target", {{"width", options_.render.width}, {"height", options_.render.height}}}};
  if (http_) Routes();
}

WatchServer::~WatchServer() { Stop(); }

void WatchServer::Routes() {
  const auto reply = [](HttpReply& reply, const char* type) {
    reply.content_type = type;
    reply.headers = {{"Cache-Control", "no-store"}, {"X-Content-Type-Options", "nosniff"}};
  };
  http_->Get("/", [reply](HttpReply& out) {
    reply(out, "text/html; charset=utf-8");
    out.body = kWatchPage;
  });
  http_->Get("/app.js", [reply](HttpReply& out) {
    reply(out, "text/javascript; charset=utf-8");
    out.body = kWatchScript;
  });
  http_->Get("/image.png", [this, reply](HttpReply& out) {
    reply(out, "image/png");
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (png_.empty()) {
      out.status = 404;
      return;
    }
    out.body = png_;
  });
  http_->Get("/events", [this, reply](HttpReply& out) {
    reply(out, "text/event-stream");
    // Shared: the stream's function may be copied, the count of what was sent must not be.
    auto sent = std::make_shared<std::uint64_t>(0);
    out.stream = [this, sent] { return EventStreamChunk(*sent); };
  });
}

// Waits for a state newer than `sent` (or sends a keep-alive comment after a while); empty
// when the server stops.
std::string WatchServer::EventStreamChunk(std::uint64_t& sent) {
  std::unique_lock<std::mutex> lock(state_mutex_);
  state_changed_.wait_for(lock, std::chrono::seconds(10),
                          [&] { return stopping_ || state_version_ != sent; });
  if (stopping_) return {};
  if (state_version_ == sent) return ": keep-alive\n\n";
  sent = state_version_;
  return "data: " + state_.dump(-1, ' ', false, json::error_handler_t::replace) + "\n\n";
}

template <typename Change>
void WatchServer::Publish(Change change) {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    change(state_);
    ++state_version_;
  }
  state_changed_.notify_all();
}

bool WatchServer::Bind(std::string& error) {
  if (!http_) {
    error = http_error_;
    return false;
  }
  port_ = http_->Bind(options_.host, options_.port);
  if (port_ <= 0) {
    error = "cannot listen on " + options_.host + ":" + std::to_string(options_.port) +
            " (in use, or not an address of this machine)";
    return false;
  }
  return true;
}

std::string WatchServer::url() const {
  const bool ipv6 = options_.host.find(':') != std::string::npos;
  const std::string host = ipv6 ? "[" + options_.host + "]" : options_.host;
  return "http://" + host + ":" + std::to_string(port_) + "/";
}

void WatchServer::Serve() {
  watcher_ = std::make_unique<FileWatcher>(options_.debounce_ms, [this] { RequestBuild(); });
  std::string error;
  if (!watcher_->SetFiles({options_.scene_path}, error))
    std::fprintf(stderr, "lancer watch: %s\n", error.c_str());
  worker_ = std::thread([this] { WorkerLoop(); });
  RequestBuild();
  http_->Listen();
}

void WatchServer::Stop() {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  state_changed_.notify_all();
  if (watcher_) watcher_->Stop();
  {
    std::lock_guard<std::mutex> lock(work_mutex_);
    worker_stop_ = true;
    cancel_ = true;
  }
  work_.notify_all();
  if (http_) http_->Stop();
  if (worker_.joinable()) worker_.join();
}

void WatchServer::RequestBuild() {
  {
    std::lock_guard<std::mutex> lock(work_mutex_);
    ++requested_;
    cancel_ = true;  // the render in progress, if any, is of a stale text
  }
  work_.notify_all();
}

bool WatchServer::Stale(std::uint64_t generation) {
  std::lock_guard<std::mutex> lock(work_mutex_);
  return requested_ != generation;
}

void WatchServer::WorkerLoop() {
  for (;;) {
    std::uint64_t generation;
    {
      std::unique_lock<std::mutex> lock(work_mutex_);
      work_.wait(lock, [&] { return requested_ != started_ || worker_stop_; });
      if (worker_stop_) return;
      generation = started_ = requested_;
      cancel_ = false;
    }
    Build(generation);
  }
}

// One check and render of the scene as it is on disk now: diagnostics first, then the preview,
// then the full image, each published as soon as it exists. Returns early when a newer save
// makes this one stale.
void WatchServer::Build(std::uint64_t generation) {
  const Clock::time_point start = Clock::now();
  Publish([](json& state) {
    state["phase"] = "checking";
    state["progress"] = 0.0;
  });
  std::optional<lang::SourceFile> file;
  std::string error;
  if (!lang::SourceFile::Read(options_.scene_path, options_.limits.max_file_bytes, file, error)) {
    // Often a save in progress (the file is being replaced): the next event retries.
    Publish([&](json& state) {
      state["phase"] = "unreadable";
      state["diagnostics"] = json::array({{{"severity", "error"},
                                           {"file", options_.scene_path},
                                           {"line", 0},
                                           {"column", 0},
                                           {"message", error},
                                           {"notes", json::array()},
                                           {"text", error}}});
      state["errors"] = 1;
    });
    if (options_.log) std::fprintf(stderr, "lancer watch: %s\n", error.c_str());
    return;
  }
  AnalyseOptions analyse;
  analyse.limits = options_.limits;
  analyse.index = false;
  Analysis analysis = Analyse(*file, analyse);
  std::string watch_error;
  if (!watcher_->SetFiles(analysis.dependencies, watch_error) && options_.log)
    std::fprintf(stderr, "lancer watch: %s\n", watch_error.c_str());
  const std::size_t errors = ErrorCount(analysis.diagnostics);
  const double check_seconds = Seconds(start);
  Publish([&](json& state) {
    state["diagnostics"] = DiagnosticsJson(*file, analysis.diagnostics);
    state["errors"] = errors;
    state["phase"] = errors ? "errors" : "preview";
    state["check_seconds"] = check_seconds;
  });
  if (options_.log && errors)
    std::fprintf(stderr, "lancer watch: %s: %zu %s\n", options_.scene_path.c_str(), errors,
                 errors == 1 ? "error" : "errors");
  if (!analysis.scene || Stale(generation)) return;
  if (!RenderStage(*analysis.scene, true, generation)) return;
  if (Stale(generation)) return;
  RenderStage(*analysis.scene, false, generation);
}

bool WatchServer::RenderStage(const scene::Scene& scene, bool preview, std::uint64_t generation) {
  render::RenderOptions options = options_.render;
  if (preview) {
    options.width = std::max(1, options.width / 4);
    options.height = std::max(1, options.height / 4);
    options.samples_per_pixel = 1;
  }
  Publish([&](json& state) {
    state["phase"] = preview ? "preview" : "rendering";
    state["progress"] = 0.0;
  });
  Clock::time_point last_progress = Clock::now();
  const auto progress = [&](double fraction) {
    // A few updates a second are enough for a progress bar.
    if (preview || Seconds(last_progress) < 0.1) return;
    last_progress = Clock::now();
    Publish([&](json& state) { state["progress"] = fraction; });
  };
  render::RenderStats stats;
  const render::Image image = render::Render(scene, options, &stats, progress, &cancel_);
  if (image.rgb.empty() || Stale(generation)) return false;
  std::string png = render::EncodePng(image);
  Publish([&](json& state) {
    png_ = std::move(png);
    const std::uint64_t version =
        state["image"].is_null() ? 1 : state["image"]["version"].get<std::uint64_t>() + 1;
    state["image"] = {{"version", version},
                      {"width", image.width},
                      {"height", image.height},
                      {"preview", preview}};
    state["stats"] = {{"width", image.width},
                      {"height", image.height},
                      {"samples_per_pixel", options.samples_per_pixel},
                      {"build_seconds", stats.build_seconds},
                      {"render_seconds", stats.render_seconds},
                      {"rays", stats.rays},
                      {"objects", scene.ObjectCount()},
                      {"lights", scene.lights.size()}};
    state["phase"] = preview ? "rendering" : "done";
    state["progress"] = preview ? 0.0 : 1.0;
  });
  if (options_.log && !preview)
    std::fprintf(stderr, "lancer watch: rendered %dx%d in %.2f s\n", image.width, image.height,
                 stats.build_seconds + stats.render_seconds);
  return true;
}

}  // namespace lancer::serve
