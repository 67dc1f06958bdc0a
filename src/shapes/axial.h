#pragma once

#include <algorithm>
#include <cmath>

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

// What cylinders and cones share: a solid of revolution around the axis from `base` to `apex`
// (distinct points), closed by flat caps across the axis at both ends.

// The axis: its unit vector and its length.
struct AxialFrame {
  Vec3 unit;
  double length;
};

inline AxialFrame AxialFrameOf(const Vec3& base, const Vec3& apex) {
  const Vec3 axis = apex - base;
  const double length = Length(axis);
  return {axis / length, length};
}

// A ray relative to the base: its origin's and direction's components along the axis (oh, dh)
// and across it (op, dp).
struct AxialRay {
  double oh, dh;
  Vec3 op, dp;
};

inline AxialRay InFrame(const AxialFrame& frame, const Vec3& base, const Ray& ray) {
  const Vec3 o = ray.origin - base;
  const double oh = Dot(o, frame.unit), dh = Dot(ray.direction, frame.unit);
  return {oh, dh, o - frame.unit * oh, ray.direction - frame.unit * dh};
}

// Calls consider(t) for the ray's crossing of each cap (of radius radii[0] at the base and
// radii[1] at the apex; a cap of radius 0 is a point, never hit) inside its disc.
template <typename Consider>
void ForEachCapHit(const AxialFrame& frame, const AxialRay& r, const double (&radii)[2],
                   Consider consider) {
  if (r.dh == 0) return;
  const double planes[2] = {0.0, frame.length};
  for (int k = 0; k < 2; ++k) {
    if (radii[k] <= 0) continue;
    const double t = (planes[k] - r.oh) / r.dh;
    const Vec3 across = r.op + r.dp * t;
    if (Dot(across, across) <= radii[k] * radii[k]) consider(t);
  }
}

// How far a disc of radius r across the unit axis u extends along each world axis:
// r * sqrt(1 - u_k^2).
inline Vec3 DiscExtent(const Vec3& u, double r) {
  return {r * std::sqrt(std::max(0.0, 1 - u.x * u.x)), r * std::sqrt(std::max(0.0, 1 - u.y * u.y)),
          r * std::sqrt(std::max(0.0, 1 - u.z * u.z))};
}

// The box around the discs of radius base_radius at `base` and apex_radius at `apex`, which
// bounds the solid between them.
inline Bounds AxialBounds(const Vec3& base, const Vec3& apex, const Vec3& unit, double base_radius,
                          double apex_radius) {
  const Vec3 eb = DiscExtent(unit, base_radius), ea = DiscExtent(unit, apex_radius);
  Bounds b;
  b.Grow(base - eb);
  b.Grow(base + eb);
  b.Grow(apex - ea);
  b.Grow(apex + ea);
  return b;
}

// Strictly inside the capped solid whose radius at height h (from the base) is radius(h).
template <typename Radius>
bool InsideAxial(const AxialFrame& frame, const Vec3& base, const Vec3& point, Radius radius) {
  const Vec3 local = point - base;
  const double h = Dot(local, frame.unit);
  if (!(h > 0 && h < frame.length)) return false;
  const Vec3 across = local - frame.unit * h;
  const double r = radius(h);
  return Dot(across, across) < r * r;
}

}  // namespace lancer::shapes
