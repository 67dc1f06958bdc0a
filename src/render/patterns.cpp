#include "render/patterns.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "geometry/noise.h"
#include "render/textures.h"

namespace lancer::render {
namespace {

double Fraction(double v) { return v - std::floor(v); }

// 0 -> 1 -> 0 over a period of 2.
double Triangle(double v) { return 1 - std::abs(1 - 2 * Fraction(v / 2)); }

// Cell parity with POV-Ray's 1e-10 nudge, so that a surface lying on a cell boundary (a plane
// y = 0) is one colour instead of noise.
long long Cell(double v) { return static_cast<long long>(std::floor(v + 1e-10)); }

}  // namespace

double Turbulence(const Vec3& p) {
  double sum = 0, scale = 1;
  for (int octave = 0; octave < 6; ++octave) {
    sum += std::abs(PerlinNoise(p * scale)) / scale;
    scale *= 2;
  }
  return sum;
}

double PatternValue(const scene::Pattern& pattern, const Vec3& p) {
  using scene::PatternKind;
  const double turbulence = pattern.turbulence > 0 ? pattern.turbulence * Turbulence(p) : 0;
  switch (pattern.kind) {
    case PatternKind::kChecker:
      return static_cast<double>((Cell(p.x) + Cell(p.y) + Cell(p.z)) & 1);
    case PatternKind::kStripes:
      return static_cast<double>(Cell(p.x) & 1);
    case PatternKind::kRings:
      return static_cast<double>(Cell(std::sqrt(p.x * p.x + p.z * p.z)) & 1);
    case PatternKind::kGradient:
      return Fraction(p.y);
    case PatternKind::kNoise:
      return std::clamp(0.5 + 0.5 * PerlinNoise(p + Vec3{turbulence, turbulence, turbulence}), 0.0,
                        1.0);
    case PatternKind::kMarble:
      return Triangle(p.x + turbulence);
    case PatternKind::kWood:
      return Triangle(std::sqrt(p.x * p.x + p.y * p.y) + turbulence);
    default:
      return 0;
  }
}

Vec3 SurfaceColour(const scene::Material& material, const Vec3& point, const scene::Scene& scene) {
  const scene::Pattern& pattern = material.pattern;
  if (pattern.kind == scene::PatternKind::kNone) return material.color;
  const Vec3 p = pattern.to_object.Apply(point) / pattern.scale;
  if (pattern.kind == scene::PatternKind::kImage) {
    if (pattern.image >= scene.images.size()) return material.color;
    double u, v;
    ImageCoordinates(pattern.mapping, p, &u, &v);
    return ImageColour(scene.images[pattern.image], u, v);
  }
  const double t = PatternValue(pattern, p);
  return material.color * (1 - t) + pattern.color2 * t;
}

}  // namespace lancer::render
