#include "dist/work.h"

#include <algorithm>

namespace lancer::dist {

std::vector<Unit> CutIntoUnits(int frames, int width, int height, int workers) {
  std::vector<Unit> units;
  // Nothing to cut (--resume found every frame done): no tile size to work out.
  if (frames <= 0) return units;
  const bool whole_frames = workers <= 1 || frames >= 2 * workers;
  int side = std::max(width, height);
  if (!whole_frames) {
    // About eight tiles per worker over all the frames, but no tile under 16 pixels wide.
    const long wanted = (8L * workers + frames - 1) / frames;
    side = 256;
    while (side > 16 &&
           static_cast<long>((width + side - 1) / side) * ((height + side - 1) / side) < wanted)
      side /= 2;
  }
  for (int frame = 0; frame < frames; ++frame) {
    for (int y0 = 0; y0 < height; y0 += side) {
      for (int x0 = 0; x0 < width; x0 += side) {
        const render::PixelRect rect{x0, y0, std::min(x0 + side, width),
                                     std::min(y0 + side, height)};
        units.push_back({static_cast<int>(units.size()), frame, rect});
      }
    }
  }
  return units;
}

WorkQueue::WorkQueue(std::vector<Unit> units, int frames, int width, int height)
    : units_(std::move(units)), width_(width), height_(height), frames_(frames) {
  for (const Unit& unit : units_) ++frames_[unit.frame].missing;
}

std::optional<Unit> WorkQueue::Take() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (next_ >= units_.size()) return std::nullopt;
  return units_[next_++];
}

int WorkQueue::remaining() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(units_.size() - next_);
}

void WorkQueue::Stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  next_ = units_.size();
}

int WorkQueue::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return finished_;
}

std::optional<render::Image> WorkQueue::Finish(const Unit& unit, const std::uint8_t* pixels) {
  std::lock_guard<std::mutex> lock(mutex_);
  FrameState& frame = frames_[unit.frame];
  render::Image& image = frame.image;
  if (image.rgb.empty()) {
    image.width = width_;
    image.height = height_;
    image.rgb.assign(static_cast<std::size_t>(width_) * height_ * 3, 0);
  }
  const render::PixelRect& rect = unit.rect;
  const std::size_t row = static_cast<std::size_t>(rect.width()) * 3;
  for (int j = 0; j < rect.height(); ++j) {
    std::copy_n(pixels + j * row, row,
                &image.rgb[(static_cast<std::size_t>(rect.y0 + j) * width_ + rect.x0) * 3]);
  }
  ++finished_;
  if (--frame.missing > 0) return std::nullopt;
  return std::move(image);
}

FrameCache::FrameCache(const lang::SourceFile& source, const lang::Limits& limits,
                       const lang::LoadOptions& load, const render::RenderOptions& options,
                       bool warnings_as_errors)
    : source_(source),
      limits_(limits),
      load_(load),
      options_(options),
      warnings_as_errors_(warnings_as_errors) {}

FrameCache::~FrameCache() = default;

bool FrameCache::Prepare(int frame, double clock) {
  if (frame == frame_ && renderer_) return true;
  renderer_.reset();
  scene_.reset();
  frame_ = frame;
  load_.clock = clock;
  loaded_ = lang::LoadScene(source_, limits_, load_);
  // As 'lancer render --warnings=error' does for a still (cli::Load).
  for (lang::Diagnostic& diagnostic : loaded_.diagnostics) {
    if (!warnings_as_errors_ || diagnostic.severity != lang::Severity::Warning) continue;
    diagnostic.severity = lang::Severity::Error;
    diagnostic.message += " [--warnings=error]";
    loaded_.scene.reset();
  }
  if (!loaded_.scene) return false;
  scene_ = std::move(loaded_.scene);
  loaded_.scene.reset();
  renderer_ = std::make_unique<render::FrameRenderer>(*scene_, options_);
  return true;
}

std::uint64_t FrameCache::Render(const render::PixelRect& rect, std::uint8_t* pixels,
                                 const std::function<void(double)>& progress) const {
  return renderer_->RenderRect(rect, pixels, progress, nullptr);
}

}  // namespace lancer::dist
