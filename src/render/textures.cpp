#include "render/textures.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lancer::render {
namespace {

double Wrap(double t) { return t - std::floor(t); }

}  // namespace

void ImageCoordinates(scene::Mapping mapping, const Vec3& p, double* u, double* v) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  switch (mapping) {
    case scene::Mapping::kPlanar:
      *u = Wrap(p.x);
      *v = Wrap(p.y);
      return;
    case scene::Mapping::kSpherical: {
      const double length = Length(p);
      *u = Wrap(std::atan2(p.x, -p.z) / kTwoPi + 0.5);
      *v = length > 0
               ? std::clamp(1 - std::acos(std::clamp(p.y / length, -1.0, 1.0)) / std::numbers::pi,
                            0.0, 1.0)
               : 0.5;
      return;
    }
    case scene::Mapping::kCylindrical:
      *u = Wrap(std::atan2(p.x, -p.z) / kTwoPi + 0.5);
      *v = Wrap(p.y);
      return;
  }
}

Vec3 ImageColour(const scene::TextureImage& image, double u, double v) {
  const int x = std::clamp(static_cast<int>(u * image.width), 0, image.width - 1);
  const int y = std::clamp(static_cast<int>((1 - v) * image.height), 0, image.height - 1);
  const std::uint8_t* pixel = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
  return Vec3{static_cast<double>(pixel[0]), static_cast<double>(pixel[1]),
              static_cast<double>(pixel[2])} /
         255.0;
}

}  // namespace lancer::render
