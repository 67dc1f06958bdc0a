#pragma once

#include <cstdint>

#include "geometry/ray.h"
#include "geometry/similarity.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

// The points p with Dot(normal, p) == shift; normal is unit length. As a solid (in CSG) it is
// the half-space Dot(normal, p) < shift, the side opposite the normal, as in POV-Ray.
struct Plane {
  Vec3 normal{0, 1, 0};
  double shift = 0;
  std::uint32_t material = 0;  // the scene's material id; the geometry ignores it
};

// Below this |cos| between a unit direction and the normal, a ray counts as parallel to the
// plane: it would meet it only a trillion times farther away than it is from it. Without
// this, a wall turned by a rounded pi/2 (cos = 6e-17) meets every vertical shadow ray 1e17
// units up, and puts the whole floor in shadow.
inline constexpr double kParallelCosine = 1e-12;
inline constexpr double kSurelyCrossing = 2 * kParallelCosine;

// The t in (t_min, t_max) where the ray crosses the plane, else kNoHit (also for a ray parallel
// to the plane, which never crosses it or lies in it and sees it edge-on).
inline double Intersect(const Plane& plane, const Ray& ray, double t_min, double t_max) {
  const double denominator = Dot(plane.normal, ray.direction);
  const double numerator = plane.shift - Dot(plane.normal, ray.origin);
  // A ray going away from the plane, or starting on it, crosses it at t <= 0 (the quotient of
  // opposite signs, or of a zero numerator): none above a t_min >= 0, the answer below
  // without its square root and division (half the rays that pass a floor).
  if (t_min >= 0 && ((numerator <= 0 && denominator > 0) || (numerator >= 0 && denominator < 0)))
    return kNoHit;
  // Parallel: |denominator| below kParallelCosine * length. Above twice that times
  // |dx| + |dy| + |dz| (>= length), whatever the rounding, it is not: no square root then.
  const Vec3& d = ray.direction;
  if (!(std::abs(denominator) >
        kSurelyCrossing * (std::abs(d.x) + std::abs(d.y) + std::abs(d.z)))) {
    const double length = Length(ray.direction);
    if (denominator > -kParallelCosine * length && denominator < kParallelCosine * length)
      return kNoHit;
  }
  const double t = numerator / denominator;
  return t > t_min && t < t_max ? t : kNoHit;
}

inline Vec3 NormalAt(const Plane& plane, const Vec3&) { return plane.normal; }
inline bool Inside(const Plane& plane, const Vec3& p) { return Dot(plane.normal, p) < plane.shift; }
inline bool IsSolid(const Plane&) { return true; }

// n.(p - t) = shift  <=>  n.p = shift + n.t; a homothety of ratio f multiplies the shift by
// |f|, and a point reflection turns the normal round (so that the half-space Dot(n, p) < shift
// is carried onto its image, which matters in CSG).
inline Plane Transformed(const Plane& p, const Similarity& by) {
  const Vec3 normal = by.Direction(p.normal);
  double shift = p.shift * by.Magnitude();
  if (by.translates) shift += Dot(normal, by.translation);
  return {normal, shift, p.material};
}

}  // namespace lancer::shapes
