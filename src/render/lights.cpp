#include "render/lights.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

#include "render/camera.h"
#include "render/materials.h"
#include "render/patterns.h"
#include "render/tracer.h"

namespace lancer::render {
namespace {

// Most shadow rays cross a few glass surfaces; past this many, the light counts as blocked.
constexpr int kMaxShadowCrossings = 64;

// Any unit vector orthogonal to the unit vector w.
Vec3 Orthogonal(const Vec3& w) {
  const Vec3 helper = std::abs(w.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return Normalize(Cross(helper, w));
}

std::uint32_t Fold(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  return static_cast<std::uint32_t>(bits ^ (bits >> 32));
}

}  // namespace

int SampleCount(const scene::Light& light) {
  return light.kind != scene::LightKind::kDirectional && light.radius > 0 ? light.samples : 1;
}

double SpotFactor(const scene::Light& light, const Vec3& to_light) {
  if (light.kind != scene::LightKind::kSpot) return 1;
  const double cos_a = -Dot(to_light, light.direction);
  if (cos_a <= 0) return 0;
  const double cos_full = std::cos(light.angle), cos_zero = std::cos(light.falloff);
  if (cos_a >= cos_full) return 1;
  if (cos_a < cos_zero) return 0;
  const double s = (cos_a - cos_zero) / (cos_full - cos_zero);
  return (3 - 2 * s) * s * s;
}

double FadeFactor(const scene::Light& light, double distance) {
  if (light.fade_distance <= 0) return 1;
  return 2 / (1 + std::pow(distance / light.fade_distance, light.fade_power));
}

double PointSpin(const Vec3& point) {
  return HashToUnit(Fold(point.x), Fold(point.y), Fold(point.z), 0x5EED);
}

LightSample SampleLight(const scene::Light& light, const Vec3& point, int index, double spin) {
  if (light.kind == scene::LightKind::kDirectional)
    return {-light.direction, kNoHit, light.intensity};
  Vec3 target = light.position;
  const int count = SampleCount(light);
  if (count > 1) {
    const Vec3 w = Normalize(point - light.position);
    const Vec3 a = Orthogonal(w), b = Cross(w, a);
    double u, v, x, y;
    SampleOffset(index, count, &u, &v);
    // Jittered within its stratum (a square grid's cell), from the same per-point seed.
    const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(count))));
    if (side * side == count) {
      const std::uint32_t seed = Fold(spin);
      u += (HashToUnit(seed, index, 0, 0x51) - 0.5) / side;
      v += (HashToUnit(seed, index, 1, 0x51) - 0.5) / side;
    }
    ConcentricDisc(u, v, &x, &y);
    const double turn = 2 * std::numbers::pi * spin;
    const double c = std::cos(turn), s = std::sin(turn);
    target += (a * (c * x - s * y) + b * (s * x + c * y)) * light.radius;
  }
  const Vec3 offset = target - point;
  const double distance = Length(offset);
  const Vec3 to_light = offset / distance;
  const double factor = SpotFactor(light, to_light) * FadeFactor(light, distance) / count;
  return {to_light, distance, light.intensity * factor};
}

Vec3 Tracer::Transmittance(const Vec3& origin, const Vec3& direction, double distance,
                           std::uint64_t* rays) const {
  if (!has_transparent_) {
    return accelerator_.Occluded({origin, direction}, 0, distance) ? Vec3{0, 0, 0} : Vec3{1, 1, 1};
  }
  // Each transparent surface crossed on the way filters the light by its colour times its
  // transparency (POV-Ray: both surfaces of a glass sphere); an opaque one stops it.
  Vec3 filter{1, 1, 1};
  Vec3 from = origin;
  double left = distance;
  for (int crossing = 0; crossing < kMaxShadowCrossings; ++crossing) {
    accel::Hit hit;
    if (!accelerator_.Intersect({from, direction}, 0, left, &hit)) return filter;
    const scene::Material& material = MaterialOf(hit);
    if (material.transparency <= 0) return {0, 0, 0};
    const Vec3 point = from + direction * hit.t;
    filter = filter * SurfaceColour(material, point, scene_) * material.transparency;
    // Step past the surface along the ray: 1000 times the usual offset, so that a ray grazing
    // it cannot meet it again.
    const double step = 1000 * SurfaceOffset(from, point);
    from = point + direction * step;
    left -= hit.t + step;
    ++*rays;
    if (left <= 0) return filter;
  }
  return {0, 0, 0};
}

Vec3 Tracer::DirectLight(const scene::Material& material, const Vec3& colour, double opacity,
                         const Vec3& origin, const Vec3& normal, const Vec3& to_eye,
                         std::uint64_t* rays) const {
  Vec3 sum = scene_.ambient * colour * opacity;
  for (const scene::Light& light : scene_.lights) {
    const int count = SampleCount(light);
    const double spin = count > 1 ? PointSpin(origin) : 0;
    for (int k = 0; k < count; ++k) {
      const LightSample sample = SampleLight(light, origin, k, spin);
      // A light behind the surface is blocked by the surface itself.
      if (Dot(normal, sample.to_light) <= 0) continue;
      if (sample.intensity == Vec3{0, 0, 0}) continue;
      ++*rays;
      const Vec3 passed = Transmittance(origin, sample.to_light, sample.distance, rays);
      if (passed == Vec3{0, 0, 0}) continue;
      sum += LightContribution(material, colour, opacity, normal, sample.to_light, to_eye,
                               sample.intensity * passed);
    }
  }
  return sum;
}

}  // namespace lancer::render
