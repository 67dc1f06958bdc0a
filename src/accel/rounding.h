#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

#include "geometry/aabb.h"
#include "geometry/bounds.h"

namespace lancer::accel {

// std::nextafter(f, -infinity) and (f, +infinity), inline (the library call was 5 % of the
// branches of a render), for f neither NaN nor the infinity it moves towards: RoundDown and
// RoundUp only step away from a float beyond v, which is never that infinity. Checked against
// std::nextafter on every other float.
inline float NextDown(float f) {
  if (f == 0) return -std::numeric_limits<float>::denorm_min();
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  bits = f > 0 ? bits - 1 : bits + 1;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

inline float NextUp(float f) {
  if (f == 0) return std::numeric_limits<float>::denorm_min();
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  bits = f > 0 ? bits + 1 : bits - 1;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

// The largest float <= v and the smallest float >= v.
inline float RoundDown(double v) {
  const float f = static_cast<float>(v);
  return f > v ? NextDown(f) : f;
}

inline float RoundUp(double v) {
  const float f = static_cast<float>(v);
  return f < v ? NextUp(f) : f;
}

// Double bounds rounded outward to float.
inline Aabb ToAabb(const Bounds& b) {
  Aabb a;
  for (int k = 0; k < 3; ++k) {
    a.lo[k] = RoundDown(b.lo[k]);
    a.hi[k] = RoundUp(b.hi[k]);
  }
  return a;
}

// The float bound to keep culling with after a hit at t: never below t.
inline float Bound(double t) { return RoundUp(t); }

}  // namespace lancer::accel
