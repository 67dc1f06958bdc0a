#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string_view>

#include "base/parallel.h"
#include "base/timer.h"
#include "render/camera.h"
#include "render/scratch.h"
#include "render/tracer.h"

namespace lancer::render {
namespace {

// LANCER_SHADOW_GRID=off turns RenderOptions::shadow_grid off (asked once per process).
bool ShadowGridEnabled() {
  static const bool enabled = [] {
    const char* value = std::getenv("LANCER_SHADOW_GRID");
    return value == nullptr || std::string_view(value) != "off";
  }();
  return enabled;
}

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

// What every tile of one render reads.
struct FrameContext {
  const Tracer& tracer;
  const CameraFrame& camera;
  const std::vector<double>& offsets;  // the sample positions inside a pixel
  int width, height, samples, depth;
  bool lens, srgb;
  Vec3 background;
};

// The pixels of one tile, [x0, x1) x [y0, y1) (at most kTileSize square), into the image rows
// at out (RGB, `stride` bytes from a row to the next). Its samples are traced in packets of
// consecutive samples (Tracer::TracePacket) taken block by block, kBlock x kBlock pixels at a
// time (a square of pixels makes a narrower frustum than a row, and its shadow rays start
// closer together), a pixel's samples in order and then the next pixel's; each pixel's
// colours are summed in sample order, as one by one.
constexpr int kBlock = 4;

// A pinhole camera's rays are made from the tile's column and row terms (ColumnTerm, RowTerm:
// each computed once per column or row of samples, in `terms`), the same rays as CameraRay's.
void RenderTile(const FrameContext& frame, int x0, int y0, int x1, int y1, std::uint8_t* out,
                std::size_t stride, std::uint64_t* rays, std::vector<Vec3>* terms) {
  constexpr int kPacket = accel::Accelerator::kPacket;
  const int samples = frame.samples;
  const bool pinhole = !frame.lens && !frame.camera.fisheye;
  Vec3* columns = nullptr;
  Vec3* rows = nullptr;
  if (pinhole) {
    terms->resize(static_cast<std::size_t>(2 * kTileSize * samples));
    columns = terms->data();
    rows = columns + kTileSize * samples;
    for (int i = x0; i < x1; ++i)
      for (int s = 0; s < samples; ++s)
        columns[(i - x0) * samples + s] =
            ColumnTerm(frame.camera, frame.width, i + frame.offsets[2 * s]);
    for (int j = y0; j < y1; ++j)
      for (int s = 0; s < samples; ++s)
        rows[(j - y0) * samples + s] =
            RowTerm(frame.camera, frame.height, j + frame.offsets[2 * s + 1]);
  }
  Scratch<Vec3, kTileSize * kTileSize> sums;  // each pixel's, cleared at its first sample
  Scratch<Ray, kPacket> packet;
  int pixel_of[kPacket];  // each pending sample's pixel in the tile
  bool traced[kPacket];   // false: the camera sees no scene there (the background)
  int pending = 0, packet_size = 0;
  const auto flush = [&] {
    Scratch<Vec3, kPacket> colours;  // TracePacket writes each ray's
    if (packet_size > 0)
      frame.tracer.TracePacket(std::span<const Ray>(packet.data(), packet_size), frame.depth, rays,
                               colours.data());
    for (int e = 0, next = 0; e < pending; ++e)
      sums[pixel_of[e]] += traced[e] ? colours[next++] : frame.background;
    pending = packet_size = 0;
  };
  for (int by = y0; by < y1; by += kBlock) {
    for (int bx = x0; bx < x1; bx += kBlock) {
      for (int j = by; j < std::min(by + kBlock, y1); ++j) {
        for (int i = bx; i < std::min(bx + kBlock, x1); ++i) {
          const int pixel = (j - y0) * kTileSize + (i - x0);
          sums[pixel] = Vec3{};
          for (int s = 0; s < samples; ++s) {
            if (pinhole) {
              packet[packet_size] = PinholeRay(frame.camera, columns[(i - x0) * samples + s],
                                               rows[(j - y0) * samples + s]);
              traced[pending] = true;
            } else {
              const double u = frame.offsets[2 * s], v = frame.offsets[2 * s + 1];
              double lens_u = 0.5, lens_v = 0.5;
              if (frame.lens) {
                lens_u = HashToUnit(i, j, s, 0);
                lens_v = HashToUnit(i, j, s, 1);
              }
              traced[pending] = CameraRay(frame.camera, frame.width, frame.height, i + u, j + v,
                                          lens_u, lens_v, &packet[packet_size]);
            }
            packet_size += traced[pending];
            pixel_of[pending++] = pixel;
            if (pending == kPacket) flush();
          }
        }
      }
    }
  }
  flush();
  for (int j = y0; j < y1; ++j) {
    std::uint8_t* row = out + static_cast<std::size_t>(j - y0) * stride;
    for (int i = x0; i < x1; ++i) {
      Vec3 sum = sums[(j - y0) * kTileSize + (i - x0)] * (1.0 / frame.samples);
      if (frame.srgb) sum = {EncodeSrgb(sum.x), EncodeSrgb(sum.y), EncodeSrgb(sum.z)};
      std::uint8_t* pixel = &row[(i - x0) * 3];
      pixel[0] = ColourByte(sum.x);
      pixel[1] = ColourByte(sum.y);
      pixel[2] = ColourByte(sum.z);
    }
  }
}

}  // namespace

TilePosition TileAt(int index, int tiles_x, int tiles_y, int band) {
  const int first = index / (band * tiles_x) * band;  // the band's top row
  const int rows = std::min(band, tiles_y - first);   // the last band may be short
  const int within = index - first * tiles_x;
  return {within / rows, first + within % rows};
}

FrameRenderer::FrameRenderer(const scene::Scene& scene, const RenderOptions& options)
    : scene_(scene), options_(options) {
  options_.threads = options.threads > 0 ? options.threads : HardwareThreads();
  options_.width = std::max(options.width, 1);
  options_.height = std::max(options.height, 1);
  options_.samples_per_pixel = std::max(options.samples_per_pixel, 1);
  options_.depth = std::max(options.depth, 0);
  options_.tile_band = std::max(options.tile_band, 1);
  Stopwatch build_watch;
  tracer_ = std::make_unique<const Tracer>(scene, options_.threads,
                                           options_.shadow_grid && ShadowGridEnabled());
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

  const FrameContext context{tracer,  frame, offsets, width, height,
                             samples, depth, lens,    srgb,  scene_.background};
  RunOnThreads(std::min(options_.threads, tile_count), [&](int) {
    std::uint64_t rays = 0;
    std::vector<Vec3> terms;  // RenderTile's camera terms, kept from tile to tile
    for (;;) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) break;
      const int tile = next_tile.fetch_add(1);
      if (tile >= tile_count) break;
      const TilePosition at = TileAt(tile, tiles_x, tiles_y, options_.tile_band);
      const int x0 = rect.x0 + at.x * kTileSize;
      const int y0 = rect.y0 + at.y * kTileSize;
      const int x1 = std::min(x0 + kTileSize, rect.x1), y1 = std::min(y0 + kTileSize, rect.y1);
      const std::size_t stride = static_cast<std::size_t>(rect.width()) * 3;
      RenderTile(context, x0, y0, x1, y1,
                 &rgb[static_cast<std::size_t>(y0 - rect.y0) * stride + (x0 - rect.x0) * 3], stride,
                 &rays, &terms);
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
  // Not cleared: RenderRect writes every pixel (on the threads that render them).
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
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
