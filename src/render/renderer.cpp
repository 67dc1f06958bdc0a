#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "base/parallel.h"
#include "base/timer.h"
#include "render/camera.h"
#include "render/tracer.h"

namespace lancer::render {
namespace {

constexpr int kTileSize = 16;

// Hands progress to the caller from one thread at a time, once per percent.
class ProgressReporter {
 public:
  ProgressReporter(const std::function<void(double)>& progress, int total)
      : progress_(progress), total_(total) {}

  void TileDone() {
    if (!progress_) return;
    const int done = done_.fetch_add(1) + 1;
    const int percent = static_cast<int>(100LL * done / total_);
    std::lock_guard<std::mutex> lock(mutex_);
    if (percent <= reported_) return;
    reported_ = percent;
    progress_(static_cast<double>(percent) / 100);
  }

 private:
  const std::function<void(double)>& progress_;
  const int total_;
  std::atomic<int> done_{0};
  std::mutex mutex_;
  int reported_ = 0;
};

}  // namespace

double EncodeSrgb(double linear) {
  const double c = std::clamp(linear, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}

namespace {

std::uint8_t ToByte(double c) {
  return static_cast<std::uint8_t>(std::lround(255 * std::clamp(c, 0.0, 1.0)));
}

}  // namespace

FrameRenderer::FrameRenderer(const scene::Scene& scene, const RenderOptions& options)
    : scene_(scene), options_(options) {
  options_.threads = options.threads > 0 ? options.threads : HardwareThreads();
  options_.width = std::max(options.width, 1);
  options_.height = std::max(options.height, 1);
  options_.samples_per_pixel = std::max(options.samples_per_pixel, 1);
  options_.depth = std::max(options.depth, 0);
  Stopwatch build_watch;
  tracer_ = std::make_unique<const Tracer>(scene, options_.threads);
  build_seconds_ = build_watch.Seconds();
}

FrameRenderer::~FrameRenderer() = default;

std::uint64_t FrameRenderer::RenderRect(const PixelRect& rect, std::uint8_t* rgb,
                                        const std::function<void(double)>& progress,
                                        const std::atomic<bool>* cancel) const {
  const int width = options_.width, height = options_.height;
  const int samples = options_.samples_per_pixel, depth = options_.depth;
  const int tiles_x = (rect.width() + kTileSize - 1) / kTileSize;
  const int tiles_y = (rect.height() + kTileSize - 1) / kTileSize;
  const int tile_count = tiles_x * tiles_y;
  if (tile_count <= 0) return 0;
  std::atomic<int> next_tile{0};
  std::atomic<std::uint64_t> total_rays{0};
  ProgressReporter reporter(progress, tile_count);
  const bool lens = scene_.camera.aperture > 0;
  const bool srgb = options_.encoding == RenderOptions::Encoding::kSrgb;
  const CameraFrame frame = MakeCameraFrame(scene_.camera, width, height);
  const Tracer& tracer = *tracer_;
  // The sample positions inside a pixel, the same for every pixel.
  std::vector<double> offsets(2 * static_cast<std::size_t>(samples));
  for (int s = 0; s < samples; ++s) SampleOffset(s, samples, &offsets[2 * s], &offsets[2 * s + 1]);

  RunOnThreads(std::min(options_.threads, tile_count), [&](int) {
    std::uint64_t rays = 0;
    for (;;) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) break;
      const int tile = next_tile.fetch_add(1);
      if (tile >= tile_count) break;
      const int x0 = rect.x0 + tile % tiles_x * kTileSize;
      const int y0 = rect.y0 + tile / tiles_x * kTileSize;
      const int x1 = std::min(x0 + kTileSize, rect.x1), y1 = std::min(y0 + kTileSize, rect.y1);
      for (int j = y0; j < y1; ++j) {
        for (int i = x0; i < x1; ++i) {
          Vec3 sum;
          for (int s = 0; s < samples; ++s) {
            const double u = offsets[2 * s], v = offsets[2 * s + 1];
            double lens_u = 0.5, lens_v = 0.5;
            if (lens) {
              lens_u = HashToUnit(i, j, s, 0);
              lens_v = HashToUnit(i, j, s, 1);
            }
            Ray ray;
            if (CameraRay(frame, width, height, i + u, j + v, lens_u, lens_v, &ray)) {
              sum += tracer.Trace(ray, depth, &rays);
            } else {
              sum += scene_.background;
            }
          }
          sum *= 1.0 / samples;
          if (srgb) sum = {EncodeSrgb(sum.x), EncodeSrgb(sum.y), EncodeSrgb(sum.z)};
          std::uint8_t* pixel =
              &rgb[(static_cast<std::size_t>(j - rect.y0) * rect.width() + (i - rect.x0)) * 3];
          pixel[0] = ToByte(sum.x);
          pixel[1] = ToByte(sum.y);
          pixel[2] = ToByte(sum.z);
        }
      }
      reporter.TileDone();
    }
    total_rays.fetch_add(rays);
  });
  return total_rays.load();
}

Image Render(const scene::Scene& scene, const RenderOptions& options, RenderStats* stats,
             const std::function<void(double)>& progress, const std::atomic<bool>* cancel) {
  const FrameRenderer renderer(scene, options);
  Stopwatch render_watch;
  Image image;
  image.width = std::max(options.width, 1);
  image.height = std::max(options.height, 1);
  image.rgb.assign(static_cast<std::size_t>(image.width) * image.height * 3, 0);
  const std::uint64_t rays =
      renderer.RenderRect({0, 0, image.width, image.height}, image.rgb.data(), progress, cancel);
  if (stats != nullptr) {
    stats->build_seconds = renderer.build_seconds();
    stats->render_seconds = render_watch.Seconds();
    stats->rays = rays;
  }
  if (cancel != nullptr && cancel->load()) return Image{};
  return image;
}

}  // namespace lancer::render
