#pragma once

#include <cmath>
#include <utility>

namespace lancer::shapes {

// The real roots of a t^2 + 2 b t + c = 0 in increasing order, computed without cancellation
// (the smaller-magnitude root from c / q); returns how many (0, 1 or 2). a may be 0 (then the
// equation is linear) or negative.
inline int SolveQuadratic(double a, double b, double c, double* roots) {
  if (a == 0) {
    if (b == 0) return 0;
    roots[0] = -c / (2 * b);
    return 1;
  }
  const double discriminant = b * b - a * c;
  if (discriminant < 0) return 0;
  const double q = -(b + std::copysign(std::sqrt(discriminant), b));
  if (q == 0) {
    roots[0] = 0;
    return 1;
  }
  double t0 = q / a, t1 = c / q;
  if (t0 > t1) std::swap(t0, t1);
  roots[0] = t0;
  roots[1] = t1;
  return 2;
}

}  // namespace lancer::shapes
