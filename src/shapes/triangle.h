#pragma once

#include <cstdint>

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "geometry/similarity.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

// A flat triangle with corners a, b, c (POV-Ray's triangle). Not a solid.
struct Triangle {
  Vec3 a, b{1, 0, 0}, c{0, 1, 0};
  std::uint32_t material = 0;  // the scene's material id; the geometry ignores it
};

// Möller-Trumbore in double: the t in (t_min, t_max) where the ray crosses the triangle, else
// kNoHit; *u and *v (may be null) receive the barycentric weights of b and c.
inline double IntersectTriangle(const Vec3& a, const Vec3& b, const Vec3& c, const Ray& ray,
                                double t_min, double t_max, double* u_out = nullptr,
                                double* v_out = nullptr) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 p = Cross(ray.direction, e2);
  const double det = Dot(e1, p);
  if (det == 0) return kNoHit;
  const double inverse = 1 / det;
  const Vec3 s = ray.origin - a;
  const double u = Dot(s, p) * inverse;
  if (!(u >= 0 && u <= 1)) return kNoHit;
  const Vec3 q = Cross(s, e1);
  const double v = Dot(ray.direction, q) * inverse;
  if (!(v >= 0 && u + v <= 1)) return kNoHit;
  const double t = Dot(e2, q) * inverse;
  if (!(t > t_min && t < t_max)) return kNoHit;
  if (u_out) *u_out = u;
  if (v_out) *v_out = v;
  return t;
}

inline double Intersect(const Triangle& tri, const Ray& ray, double t_min, double t_max) {
  return IntersectTriangle(tri.a, tri.b, tri.c, ray, t_min, t_max);
}
// The unit normal (b - a) x (c - a) / |...|; a degenerate triangle (never hit) gives NaNs.
inline Vec3 NormalAt(const Triangle& tri, const Vec3&) {
  return Normalize(Cross(tri.b - tri.a, tri.c - tri.a));
}
Bounds BoundsOf(const Triangle& triangle);
inline bool Inside(const Triangle&, const Vec3&) { return false; }
inline bool IsSolid(const Triangle&) { return false; }
inline Triangle Transformed(const Triangle& t, const Similarity& by) {
  return {by.Point(t.a), by.Point(t.b), by.Point(t.c), t.material};
}

}  // namespace lancer::shapes
