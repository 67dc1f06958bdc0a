#include "shapes/sphere.h"

#include <cmath>

namespace lancer::shapes {

Bounds BoundsOf(const Sphere& sphere) {
  // abs: a negative radius intersects like its absolute value, so it must be bounded like it.
  const double radius = std::abs(sphere.radius);
  const Vec3 r{radius, radius, radius};
  return {sphere.center - r, sphere.center + r};
}

Sphere Transformed(const Sphere& s, const Similarity& by) {
  return {by.Point(s.center), s.radius * by.Magnitude(), s.material};
}

}  // namespace lancer::shapes
