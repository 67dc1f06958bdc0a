#include "render/lights.h"

#include <algorithm>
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

SpotCone::SpotCone(const scene::Light& light) : spot(light.kind == scene::LightKind::kSpot) {
  if (!spot) return;
  cos_full = std::cos(light.angle);
  cos_zero = std::cos(light.falloff);
}

double SpotFactor(const scene::Light& light, const SpotCone& cone, const Vec3& to_light) {
  if (!cone.spot) return 1;
  const double cos_a = -Dot(to_light, light.direction);
  if (cos_a <= 0) return 0;
  if (cos_a >= cone.cos_full) return 1;
  if (cos_a < cone.cos_zero) return 0;
  const double s = (cos_a - cone.cos_zero) / (cone.cos_full - cone.cos_zero);
  return (3 - 2 * s) * s * s;
}

double SpotFactor(const scene::Light& light, const Vec3& to_light) {
  return SpotFactor(light, SpotCone(light), to_light);
}

double FadeFactor(const scene::Light& light, double distance) {
  if (light.fade_distance <= 0) return 1;
  return 2 / (1 + std::pow(distance / light.fade_distance, light.fade_power));
}

double PointSpin(const Vec3& point) {
  return HashToUnit(Fold(point.x), Fold(point.y), Fold(point.z), 0x5EED);
}

LightSampler::LightSampler(const scene::Light& light, const SpotCone& cone, const Vec3& point,
                           double spin)
    : light_(light), cone_(cone), point_(point), count_(SampleCount(light)) {
  if (count_ <= 1) return;
  const Vec3 w = Normalize(point - light.position);
  a_ = Orthogonal(w);
  b_ = Cross(w, a_);
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(count_))));
  if (side * side == count_) {
    side_ = side;
    seed_ = Fold(spin);
  }
  const double turn = 2 * std::numbers::pi * spin;
  cos_turn_ = std::cos(turn);
  sin_turn_ = std::sin(turn);
}

LightSample LightSampler::Sample(int index) const {
  if (light_.kind == scene::LightKind::kDirectional)
    return {-light_.direction, kNoHit, light_.intensity};
  Vec3 target = light_.position;
  if (count_ > 1) {
    double u, v, x, y;
    SampleOffset(index, count_, &u, &v);
    // Jittered within its stratum (a square grid's cell), from the same per-point seed.
    if (side_ > 0) {
      u += (HashToUnit(seed_, index, 0, 0x51) - 0.5) / side_;
      v += (HashToUnit(seed_, index, 1, 0x51) - 0.5) / side_;
    }
    ConcentricDisc(u, v, &x, &y);
    const double c = cos_turn_, s = sin_turn_;
    target += (a_ * (c * x - s * y) + b_ * (s * x + c * y)) * light_.radius;
  }
  const Vec3 offset = target - point_;
  const double distance = Length(offset);
  const Vec3 to_light = offset / distance;
  const double factor = SpotFactor(light_, cone_, to_light) * FadeFactor(light_, distance) / count_;
  return {to_light, distance, light_.intensity * factor};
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
  for (std::size_t l = 0; l < scene_.lights.size(); ++l) {
    const scene::Light& light = scene_.lights[l];
    const double spin = SampleCount(light) > 1 ? PointSpin(origin) : 0;
    const LightSampler sampler(light, spot_cones_[l], origin, spin);
    // The samples a batch at a time, then their shadow rays: a sample's square root and
    // divisions then overlap the next one's instead of waiting between two walks.
    constexpr int kBatch = 16;
    for (int first = 0; first < sampler.count(); first += kBatch) {
      const int n = std::min(kBatch, sampler.count() - first);
      LightSample samples[kBatch];
      for (int k = 0; k < n; ++k) samples[k] = sampler.Sample(first + k);
      for (int k = 0; k < n; ++k) {
        const LightSample& sample = samples[k];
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
  }
  return sum;
}

}  // namespace lancer::render
