#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "base/huge_pages.h"
#include "scene/scene.h"

namespace lancer::render {

// The order a render takes the tiles of a rectangle in (tiles_x x tiles_y tiles): bands of
// `band` rows of tiles, top band first, each band column by column from the left and each
// column top to bottom (band 1: row after row). A band's consecutive tiles are neighbours, so
// the rays of the last few tiles walk much the same part of the scene: on the 10^6-sphere grid
// bands of 4 cut the render's simulated misses of a 512 KiB L2 by 24 % against row after row
// (docs/performance.md).
inline constexpr int kTileBand = 4;
struct TilePosition {
  int x = 0, y = 0;
};
// The index-th tile taken (0 first), for index < tiles_x * tiles_y and band >= 1.
TilePosition TileAt(int index, int tiles_x, int tiles_y, int band = kTileBand);

struct RenderOptions {
  int width = 800;
  int height = 600;
  // 4 = a 2x2 stratified grid per pixel: enough to smooth silhouettes and shadow edges at four
  // times the cost of one ray per pixel (1 reproduces POV-Ray without antialiasing).
  int samples_per_pixel = 4;
  int threads = 0;  // 0 = all hardware threads
  int depth = 5;    // reflection bounces after the primary ray; 0 = no reflection
  // How a pixel's colour in [0,1] becomes a byte: round(255 c) (the seed's, POV-Ray's
  // File_Gamma=1.0), or the sRGB transfer function for viewing (12.92 c up to 0.0031308,
  // then 1.055 c^(1/2.4) - 0.055), applied to the pixel's average.
  enum class Encoding : std::uint8_t { kLinear, kSrgb } encoding = Encoding::kLinear;
  // Whether the shadow rays toward each light at infinity find their spheres in a grid across
  // the light's direction (accel::ParallelShadows) rather than by walking the sphere tree
  // (also off with LANCER_SHADOW_GRID=off); the images are the same either way.
  bool shadow_grid = true;
  // The tile order's bands (TileAt); the pixels do not depend on it.
  int tile_band = kTileBand;
};

// The sRGB encoding of a linear value in [0,1].
double EncodeSrgb(double linear);

// A colour channel as a byte: 255 c rounded to nearest, halves up (std::lround's answer), c
// clamped to [0,1] first; NaN gives 0.
inline std::uint8_t ColourByte(double c) {
  const double v = 255 * std::clamp(c, 0.0, 1.0);
  if (!(v >= 0)) return 0;
  // v - whole is exact (v < 2^52), so this is lround without its library call.
  const int whole = static_cast<int>(v);
  return static_cast<std::uint8_t>(whole + (v - whole >= 0.5));
}

// 8-bit RGB pixels, row-major, top row first. An 800x600 frame (1.4 MB) is one huge page
// (base/huge_pages.h) rather than 352 first touches of 4 KiB pages.
struct Image {
  int width = 0, height = 0;
  UninitialisedVector<std::uint8_t> rgb;
};

struct RenderStats {
  double build_seconds = 0;   // building the BVHs
  double render_seconds = 0;  // tracing the image
  std::uint64_t rays = 0;     // all rays traced: primary, shadow, reflection
};

// Renders the scene. progress (may be empty) is called with the fraction done in [0,1], from one
// thread at a time, at most ~100 times. cancel (may be null): when it becomes true, workers stop
// early and Render returns an empty Image. stats may be null. The image is the same byte for
// byte whatever options.threads is.
Image Render(const scene::Scene& scene, const RenderOptions& options, RenderStats* stats,
             const std::function<void(double)>& progress, const std::atomic<bool>* cancel);

// A rectangle of pixels [x0, x1) x [y0, y1) of an image.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  std::size_t bytes() const { return static_cast<std::size_t>(width()) * height() * 3; }
};

class Tracer;

// One frame made ready to render (its BVHs built), so that parts of it can be rendered one
// after the other, here or on other machines: each pixel is the same byte for byte whatever
// the rectangles it is rendered in and the number of threads. The scene must outlive it.
class FrameRenderer {
 public:
  FrameRenderer(const scene::Scene& scene, const RenderOptions& options);
  ~FrameRenderer();

  // Renders `rect` of the options.width x options.height image into rgb (rect.bytes(), rows
  // of the rectangle, top first) on options.threads threads; returns the rays traced. progress
  // and cancel as for Render; when cancelled, the pixels are incomplete.
  std::uint64_t RenderRect(const PixelRect& rect, std::uint8_t* rgb,
                           const std::function<void(double)>& progress,
                           const std::atomic<bool>* cancel) const;
  double build_seconds() const { return build_seconds_; }

 private:
  const scene::Scene& scene_;
  RenderOptions options_;
  std::unique_ptr<const Tracer> tracer_;
  double build_seconds_ = 0;
};

}  // namespace lancer::render
