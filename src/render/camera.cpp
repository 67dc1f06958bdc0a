#include "render/camera.h"

#include <cmath>
#include <numbers>

namespace lancer::render {

CameraFrame MakeCameraFrame(const scene::Camera& camera, int width, int height) {
  CameraFrame frame;
  frame.origin = camera.position;
  frame.forward = Normalize(camera.look_at - camera.position);
  frame.right = Normalize(Cross(camera.up, frame.forward));
  frame.up = Cross(frame.forward, frame.right);
  frame.fisheye = camera.angle >= std::numbers::pi;
  frame.half_angle = camera.angle / 2;
  frame.half_width = frame.fisheye ? 0 : std::tan(camera.angle / 2);
  frame.half_height = frame.half_width * height / width;
  frame.aspect = static_cast<double>(height) / width;
  frame.distance = camera.distance;
  frame.aperture = camera.aperture;
  return frame;
}

bool CameraRay(const CameraFrame& frame, int width, int height, double x, double y, double lens_u,
               double lens_v, Ray* ray) {
  Vec3 through;
  if (!frame.fisheye) {
    through = PinholeThrough(frame, ColumnTerm(frame, width, x), RowTerm(frame, height, y));
  } else {
    const double u = 2 * x / width - 1, v = (1 - 2 * y / height) * frame.aspect;
    const double r = std::sqrt(u * u + v * v);
    const double theta = r * frame.half_angle;
    if (theta > std::numbers::pi) return false;
    through = frame.forward * std::cos(theta);
    if (r > 0) through += (frame.right * u + frame.up * v) * (std::sin(theta) / r);
  }
  if (frame.aperture <= 0) {
    *ray = {frame.origin, Normalize(through)};
    return true;
  }
  double radius, phi;
  ConcentricDiscPolar(lens_u, lens_v, &radius, &phi);
  radius *= frame.aperture / 2;
  const Vec3 lens = frame.right * (radius * std::cos(phi)) + frame.up * (radius * std::sin(phi));
  // Rectilinear: focused on the plane at depth `distance`; fisheye: on the sphere of that radius.
  const Vec3 focus = (frame.fisheye ? Normalize(through) : through) * frame.distance;
  *ray = {frame.origin + lens, Normalize(focus - lens)};
  return true;
}

Ray CameraRay(const scene::Camera& camera, int width, int height, double x, double y, double lens_u,
              double lens_v) {
  Ray ray{camera.position, Normalize(camera.look_at - camera.position)};
  CameraRay(MakeCameraFrame(camera, width, height), width, height, x, y, lens_u, lens_v, &ray);
  return ray;
}

void ConcentricDiscPolar(double u, double v, double* radius_out, double* phi_out) {
  const double a = 2 * u - 1, b = 2 * v - 1;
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
  *radius_out = radius;
  *phi_out = phi;
}

void ConcentricDisc(double u, double v, double* x, double* y) {
  double radius, phi;
  ConcentricDiscPolar(u, v, &radius, &phi);
  *x = radius * std::cos(phi);
  *y = radius * std::sin(phi);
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
