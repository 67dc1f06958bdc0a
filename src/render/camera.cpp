#include "render/camera.h"

#include <cmath>
#include <numbers>

namespace lancer::render {

shapes::Ray CameraRay(const scene::Camera& camera, int width, int height, double x, double y,
                      double lens_u, double lens_v) {
  const double half_width = std::tan(camera.angle / 2);
  const double half_height = half_width * height / width;
  const Vec3 through{(2 * x / width - 1) * half_width, (1 - 2 * y / height) * half_height, 1};
  if (camera.aperture <= 0) return {{0, 0, 0}, Normalize(through)};
  // Concentric mapping of the unit square onto the disk (Shirley and Chiu).
  const double a = 2 * lens_u - 1, b = 2 * lens_v - 1;
  double radius = 0, phi = 0;
  if (a != 0 || b != 0) {
    if (std::abs(a) > std::abs(b)) {
      radius = a;
      phi = std::numbers::pi / 4 * (b / a);
    } else {
      radius = b;
      phi = std::numbers::pi / 2 - std::numbers::pi / 4 * (a / b);
    }
  }
  radius *= camera.aperture / 2;
  const Vec3 lens{radius * std::cos(phi), radius * std::sin(phi), 0};
  const Vec3 focus = through * camera.distance;
  return {lens, Normalize(focus - lens)};
}

void SampleOffset(int index, int count, double* u, double* v) {
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(count))));
  if (side * side == count) {
    *u = (index % side + 0.5) / side;
    *v = (index / side + 0.5) / side;
    return;
  }
  // R2 sequence (Roberts 2018), from the 2-D generalised golden ratio.
  constexpr double kA1 = 0.7548776662466927, kA2 = 0.5698402909980532;
  *u = std::fmod(0.5 + kA1 * index, 1.0);
  *v = std::fmod(0.5 + kA2 * index, 1.0);
}

double HashToUnit(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t stream) {
  // SplitMix64 finaliser over the packed inputs.
  std::uint64_t h = (static_cast<std::uint64_t>(a) << 32 | b) ^
                    (static_cast<std::uint64_t>(c) * 0x9E3779B97F4A7C15ull) ^
                    (static_cast<std::uint64_t>(stream) << 17);
  h += 0x9E3779B97F4A7C15ull;
  h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
  h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
  h ^= h >> 31;
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

}  // namespace lancer::render
