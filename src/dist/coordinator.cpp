#include "dist/coordinator.h"

#include <cstdio>

#include "dist/frames.h"
#include "dist/video.h"
#include "render/image_io.h"

namespace lancer::dist {
namespace {

// True when `path` already holds a complete image of the size asked (files are written
// atomically, so one that reads back whole is a finished frame).
bool AlreadyRendered(const std::string& path, const render::RenderOptions& options) {
  const std::optional<render::Image> image = render::ReadImage(path, nullptr);
  return image && image->width == options.width && image->height == options.height;
}

std::string ClockText(double clock) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", clock);
  return text;
}

}  // namespace

Coordinator::Coordinator(const Job& job) : job_(job) {}
Coordinator::~Coordinator() = default;

void Coordinator::Fail(Outcome outcome, const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (outcome_ != Outcome::kOk) return;  // the first failure is the one reported
  outcome_ = outcome;
  if (!message.empty()) std::fprintf(stderr, "lancer render: %s\n", message.c_str());
  if (queue_) queue_->Stop();
}

Outcome Coordinator::outcome() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outcome_;
}

std::optional<Outcome> Coordinator::Prepare() {
  for (const Frame& frame : job_.frames) {
    if (job_.resume && AlreadyRendered(frame.path, job_.render)) {
      ++kept_;
    } else {
      pending_.push_back(frame);
    }
  }
  if (!job_.video.empty()) {
    ffmpeg_ = FindProgram("ffmpeg");
    if (ffmpeg_.empty()) {
      Fail(Outcome::kFailed, NoFfmpegMessage(job_.video));
      return outcome_;
    }
  }
  std::string error;
  if (!lang::SourceFile::Read(job_.scene_path, job_.limits.max_file_bytes, source_, error)) {
    Fail(Outcome::kFailed, error);
    return outcome_;
  }
  cache_ = std::make_unique<FrameCache>(*source_, job_.limits, job_.load, job_.render,
                                        job_.warnings_as_errors);
  // Checked once, at the clock of the first frame to render (or of the first frame).
  const Frame& first = pending_.empty() ? job_.frames.front() : pending_.front();
  const bool ok = cache_->Prepare(0, first.clock);
  job_.show_diagnostics(cache_->loaded());  // (JSON: `[]` when clean)
  if (!ok) {
    Fail(Outcome::kSceneError, "");
    return outcome_;
  }
  if (kept_ > 0 && !job_.quiet) {
    std::printf("--resume: %d of %zu frames already rendered, %zu to go\n", kept_,
                job_.frames.size(), pending_.size());
  }
  return std::nullopt;
}

void Coordinator::Start(int workers) {
  std::vector<Unit> units = CutIntoUnits(static_cast<int>(pending_.size()), job_.render.width,
                                         job_.render.height, workers);
  queue_ = std::make_unique<WorkQueue>(std::move(units), static_cast<int>(pending_.size()),
                                       job_.render.width, job_.render.height);
  watch_ = Stopwatch();
}

bool Coordinator::Write(const Frame& frame, const render::Image& image) {
  if (auto error = CreateFolders(frame.path)) {
    Fail(Outcome::kFailed, *error);
    return false;
  }
  if (auto error = render::WriteImage(frame.path, image)) {
    Fail(Outcome::kFailed, *error);
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ++written_;
  if (!job_.quiet && job_.animation) {
    std::printf("%s: frame %d of %d, clock %s\n", frame.path.c_str(), frame.index, job_.frame_count,
                ClockText(frame.clock).c_str());
    std::fflush(stdout);
  }
  return true;
}

bool Coordinator::Deliver(const Unit& unit, const std::uint8_t* pixels, std::uint64_t rays) {
  if (failed()) return false;
  std::optional<render::Image> image = queue_->Finish(unit, pixels);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    rays_ += rays;
  }
  if (job_.progress) job_.progress(static_cast<double>(queue_->finished()) / queue_->units());
  if (image && !Write(pending_[unit.frame], *image)) return false;
  return !failed();
}

void Coordinator::FrameFailed(const Unit& unit, const lang::LoadResult* loaded) {
  if (failed()) return;
  const Frame& frame = pending_[unit.frame];
  // The loads are deterministic: the error another rank met is this one.
  FrameCache cache(*source_, job_.limits, job_.load, job_.render, job_.warnings_as_errors);
  if (loaded == nullptr) {
    cache.Prepare(0, frame.clock);
    loaded = &cache.loaded();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(stderr, "lancer render: frame %d (clock %s) has errors:\n", frame.index,
                 ClockText(frame.clock).c_str());
  }
  job_.show_diagnostics(*loaded);
  Fail(Outcome::kSceneError, "");
}

void Coordinator::RankLost(const std::string& message) { Fail(Outcome::kLostRank, message); }

Outcome Coordinator::Finish(int ranks) {
  const double seconds = watch_.Seconds();
  if (failed()) {
    if (job_.animation && written_ + kept_ > 0) {
      std::fprintf(stderr,
                   "lancer render: %d of %zu frames are written (each complete); rerun with "
                   "--resume to render the others\n",
                   written_ + kept_, job_.frames.size());
    }
    return outcome_;
  }
  if (!job_.quiet) {
    const double mrays = seconds > 0 ? rays_ / seconds / 1e6 : 0;
    const std::string where = ranks > 1 ? " on " + std::to_string(ranks) + " ranks" : "";
    if (job_.animation) {
      std::printf("%d frames, %dx%d, %d spp, %.2f s%s, %.1f Mrays/s\n", written_, job_.render.width,
                  job_.render.height, job_.render.samples_per_pixel, seconds, where.c_str(), mrays);
    } else {
      std::printf("%s: %dx%d, %d spp, %.2f s%s, %.1f Mrays/s\n", job_.frames[0].path.c_str(),
                  job_.render.width, job_.render.height, job_.render.samples_per_pixel, seconds,
                  where.c_str(), mrays);
    }
  }
  if (!job_.video.empty()) {
    if (auto error = AssembleVideo(ffmpeg_, job_.pattern, job_.frame_count, job_.fps, job_.video)) {
      Fail(Outcome::kFailed, *error);
      return outcome_;
    }
    if (!job_.quiet) {
      std::printf("%s: %d frames at %d fps\n", job_.video.c_str(), job_.frame_count, job_.fps);
    }
  }
  return Outcome::kOk;
}

}  // namespace lancer::dist
