#pragma once

#include <algorithm>
#include <limits>

#include "geometry/vec3.h"

namespace lancer {

// An axis-aligned box [lo, hi] in double, world space; the default one is empty.
struct Bounds {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity()};

  bool Empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  void Grow(const Vec3& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  void Grow(const Bounds& b) {
    if (b.Empty()) return;
    Grow(b.lo);
    Grow(b.hi);
  }
};

// The intersection of two boxes (empty when they do not overlap).
inline Bounds Intersection(const Bounds& a, const Bounds& b) {
  return {{std::max(a.lo.x, b.lo.x), std::max(a.lo.y, b.lo.y), std::max(a.lo.z, b.lo.z)},
          {std::min(a.hi.x, b.hi.x), std::min(a.hi.y, b.hi.y), std::min(a.hi.z, b.hi.z)}};
}

}  // namespace lancer
