#pragma once

#include "geometry/vec3.h"
#include "shapes/ray.h"

namespace lancer::shapes {

// The points p with Dot(normal, p) == shift; normal is unit length.
struct Plane {
  Vec3 normal{0, 1, 0};
  double shift = 0;
};

// Below this |cos| between a unit direction and the normal, a ray counts as parallel to the
// plane: it would meet it only a trillion times farther away than it is from it. Without
// this, a wall turned by a rounded pi/2 (cos = 6e-17) meets every vertical shadow ray 1e17
// units up, and puts the whole floor in shadow.
inline constexpr double kParallelCosine = 1e-12;

// The t in (t_min, t_max) where the ray crosses the plane, else kNoHit (also for a ray parallel
// to the plane, which never crosses it or lies in it and sees it edge-on).
inline double IntersectPlane(const Plane& plane, const Ray& ray, double t_min, double t_max) {
  const double denominator = Dot(plane.normal, ray.direction);
  if (denominator > -kParallelCosine * Length(ray.direction) &&
      denominator < kParallelCosine * Length(ray.direction)) {
    return kNoHit;
  }
  const double t = (plane.shift - Dot(plane.normal, ray.origin)) / denominator;
  return t > t_min && t < t_max ? t : kNoHit;
}

}  // namespace lancer::shapes
