#include "shapes/sphere.h"

#include <cmath>

namespace lancer::shapes {

Bounds SphereBounds(const Sphere& sphere) {
  // abs: a negative radius intersects like its absolute value, so it must be bounded like it.
  const double radius = std::abs(sphere.radius);
  const Vec3 r{radius, radius, radius};
  return {sphere.center - r, sphere.center + r};
}

}  // namespace lancer::shapes
