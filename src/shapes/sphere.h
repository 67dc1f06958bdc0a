#pragma once

#include <cmath>
#include <cstdint>
#include <utility>

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "geometry/similarity.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

struct Sphere {
  Vec3 center;
  double radius = 1;
  std::uint32_t material = 0;  // the scene's material id; the geometry ignores it
};

// Smallest t in (t_min, t_max) where the ray meets the sphere's surface, else kNoHit. From
// inside the sphere this is the far side. Uses the discriminant form of Ray Tracing Gems
// ch. 7, which stays accurate for small spheres far from the ray origin.
inline double Intersect(const Sphere& sphere, const Ray& ray, double t_min, double t_max) {
  const Vec3 f = ray.origin - sphere.center;
  const double a = Dot(ray.direction, ray.direction);
  const double b = Dot(f, ray.direction);
  // l: from the centre to the point of the line closest to it.
  const Vec3 l = f - ray.direction * (b / a);
  const double r2 = sphere.radius * sphere.radius;
  const double discriminant = a * (r2 - Dot(l, l));
  if (discriminant < 0) return kNoHit;
  const double c = Dot(f, f) - r2;
  const double q = -(b + std::copysign(std::sqrt(discriminant), b));
  double t0 = q / a;
  double t1 = q != 0 ? c / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  if (t0 > t_min && t0 < t_max) return t0;
  if (t1 > t_min && t1 < t_max) return t1;
  return kNoHit;
}

// Outward unit normal at a point on the surface.
inline Vec3 NormalAt(const Sphere& sphere, const Vec3& point) {
  return (point - sphere.center) / sphere.radius;
}

Bounds BoundsOf(const Sphere& sphere);
// Strictly inside (points on the surface are not).
inline bool Inside(const Sphere& s, const Vec3& p) {
  const Vec3 d = p - s.center;
  return Dot(d, d) < s.radius * s.radius;
}
inline bool IsSolid(const Sphere&) { return true; }
Sphere Transformed(const Sphere& sphere, const Similarity& by);

}  // namespace lancer::shapes
