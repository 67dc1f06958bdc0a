#pragma once

#include <cstdint>

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "geometry/rotation.h"
#include "geometry/similarity.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

// A torus around `center`: the points at distance `minor` from the circle of radius `major`
// in its own x-z plane (around its own y axis, as POV-Ray's torus), turned by `orientation`.
struct Torus {
  Vec3 center;
  Mat3 orientation;
  double major = 1;
  double minor = 0.25;
  std::uint32_t material = 0;  // the scene's material id; the geometry ignores it
};

// Smallest t in (t_min, t_max) where the ray meets the torus, else kNoHit. The quartic is
// solved by isolating its real roots between those of its derivatives and bisecting each
// monotonic piece, in a frame centred where the ray enters the bounding sphere: no closed
// formula, so no cancellation speckles where a ray grazes the surface.
double Intersect(const Torus& torus, const Ray& ray, double t_min, double t_max);
Vec3 NormalAt(const Torus& torus, const Vec3& point);
Bounds BoundsOf(const Torus& torus);
bool Inside(const Torus& torus, const Vec3& point);
inline bool IsSolid(const Torus&) { return true; }
Torus Transformed(const Torus& torus, const Similarity& by);

// The real roots of sum coefficients[i] x^i (degree <= 4, coefficients[degree] != 0) in
// [lo, hi], increasing; returns how many. Exposed for its tests.
int PolynomialRoots(const double* coefficients, int degree, double lo, double hi, double* roots);

}  // namespace lancer::shapes
