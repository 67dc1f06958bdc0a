#include "shapes/sphere.h"

namespace lancer::shapes {

Bounds SphereBounds(const Sphere& sphere) {
  const Vec3 r{sphere.radius, sphere.radius, sphere.radius};
  return {sphere.center - r, sphere.center + r};
}

}  // namespace lancer::shapes
