#pragma once

#include <limits>

#include "geometry/vec3.h"

namespace lancer {

// The t returned by the intersection functions when the ray misses.
inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

// A half-line origin + t * direction; direction need not be unit length.
struct Ray {
  Vec3 origin;
  Vec3 direction{0, 0, 1};

  constexpr Vec3 At(double t) const { return origin + direction * t; }
};

}  // namespace lancer
