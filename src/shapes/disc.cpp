#include "shapes/disc.h"

#include <algorithm>
#include <cmath>

#include "shapes/plane.h"

namespace lancer::shapes {

double Intersect(const Disc& disc, const Ray& ray, double t_min, double t_max) {
  const double denominator = Dot(disc.normal, ray.direction);
  const double length = Length(ray.direction);
  // Edge-on, as for planes.
  if (denominator > -kParallelCosine * length && denominator < kParallelCosine * length)
    return kNoHit;
  const double t = Dot(disc.normal, disc.center - ray.origin) / denominator;
  if (!(t > t_min && t < t_max)) return kNoHit;
  const Vec3 offset = ray.At(t) - disc.center;
  const double d2 = Dot(offset, offset);
  return d2 <= disc.radius * disc.radius && d2 >= disc.hole * disc.hole ? t : kNoHit;
}

Bounds BoundsOf(const Disc& disc) {
  const Vec3 n = disc.normal;
  const double r = disc.radius;
  const Vec3 e{r * std::sqrt(std::max(0.0, 1 - n.x * n.x)),
               r * std::sqrt(std::max(0.0, 1 - n.y * n.y)),
               r * std::sqrt(std::max(0.0, 1 - n.z * n.z))};
  return {disc.center - e, disc.center + e};
}

Disc Transformed(const Disc& d, const Similarity& by) {
  return {by.Point(d.center), by.Direction(d.normal), d.radius * by.Magnitude(),
          d.hole * by.Magnitude(), d.material};
}

}  // namespace lancer::shapes
