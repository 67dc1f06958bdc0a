#pragma once

#include "geometry/vec3.h"
#include "shapes/ray.h"

namespace lancer::shapes {

// The points p with Dot(normal, p) == shift; normal is unit length.
struct Plane {
  Vec3 normal{0, 1, 0};
  double shift = 0;
};

// The t in (t_min, t_max) where the ray crosses the plane, else kNoHit (also for a ray parallel
// to the plane, which never crosses it or lies in it and sees it edge-on).
inline double IntersectPlane(const Plane& plane, const Ray& ray, double t_min, double t_max) {
  const double denominator = Dot(plane.normal, ray.direction);
  if (denominator == 0) return kNoHit;
  const double t = (plane.shift - Dot(plane.normal, ray.origin)) / denominator;
  return t > t_min && t < t_max ? t : kNoHit;
}

}  // namespace lancer::shapes
