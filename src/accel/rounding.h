#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

#include "geometry/aabb.h"
#include "geometry/bounds.h"

namespace lancer::accel {

// std::nextafter(f, -infinity) and (f, +infinity), inline (the library call was 5 % of the
// branches of a render), for f neither NaN nor the infinity it moves towards (SlabOrigins
// steps finite floats only).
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

// The smallest float >= v: one step up from the nearest float where it lies below v, computed
// without a branch (whether the conversion rounded up or down is data, taken each way about
// as often: as a branch, a third of its turns were mispredicted). A step up is +1 on the bits
// of a float >= +0 and -1 on those of a negative one; -0 is never stepped (a v that converts
// to -0 is -0 or below it), so the sign bit alone picks the direction, and +0 + 1 is the
// denormal above zero. NaN and the infinities are never below v. Checked against
// std::nextafter in rounding_test.cpp.
inline float RoundUp(double v) {
  const float f = static_cast<float>(v);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  const std::uint32_t step = f < v ? 1u : 0u;
  bits += (bits >> 31) != 0 ? 0u - step : step;
  float up;
  std::memcpy(&up, &bits, sizeof up);
  return up;
}

// The largest float <= v: RoundUp's mirror image (negation is exact, and the conversion
// rounds -v to minus what it rounds v to).
inline float RoundDown(double v) { return -RoundUp(-v); }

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
