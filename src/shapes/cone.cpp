#include "shapes/cone.h"

#include <algorithm>
#include <cmath>

#include "shapes/quadric.h"

namespace lancer::shapes {
namespace {

// The cone's frame: unit axis, length, and the radius' growth per unit of height.
struct Frame {
  Vec3 unit;
  double length;
  double slope;
};

Frame FrameOf(const Cone& c) {
  const Vec3 axis = c.apex - c.base;
  const double length = Length(axis);
  return {axis / length, length, (c.apex_radius - c.base_radius) / length};
}

Vec3 DiscExtent(const Vec3& u, double r) {
  return {r * std::sqrt(std::max(0.0, 1 - u.x * u.x)), r * std::sqrt(std::max(0.0, 1 - u.y * u.y)),
          r * std::sqrt(std::max(0.0, 1 - u.z * u.z))};
}

}  // namespace

double Intersect(const Cone& c, const Ray& ray, double t_min, double t_max) {
  const Frame f = FrameOf(c);
  const Vec3 o = ray.origin - c.base;
  const double oh = Dot(o, f.unit), dh = Dot(ray.direction, f.unit);
  const Vec3 op = o - f.unit * oh, dp = ray.direction - f.unit * dh;
  double best = kNoHit;
  const auto consider = [&](double t) {
    if (t > t_min && t < t_max && t < best) best = t;
  };
  // |op + t dp|^2 = (r0 + s t)^2 with the radius r0 + s t along the ray.
  const double r0 = c.base_radius + f.slope * oh, s = f.slope * dh;
  double roots[2];
  const int n =
      SolveQuadratic(Dot(dp, dp) - s * s, Dot(op, dp) - r0 * s, Dot(op, op) - r0 * r0, roots);
  for (int i = 0; i < n; ++i) {
    const double h = oh + roots[i] * dh;
    // Within the height range, where the radius is the cone's (not the mirrored nappe).
    if (h >= 0 && h <= f.length && r0 + s * roots[i] >= 0) consider(roots[i]);
  }
  if (!c.open && dh != 0) {
    const double planes[2] = {0.0, f.length}, radii[2] = {c.base_radius, c.apex_radius};
    for (int k = 0; k < 2; ++k) {
      if (radii[k] <= 0) continue;
      const double t = (planes[k] - oh) / dh;
      const Vec3 across = op + dp * t;
      if (Dot(across, across) <= radii[k] * radii[k]) consider(t);
    }
  }
  return best;
}

Vec3 NormalAt(const Cone& c, const Vec3& point) {
  const Frame f = FrameOf(c);
  const Vec3 local = point - c.base;
  const double h = Dot(local, f.unit);
  const Vec3 across = local - f.unit * h;
  const double radial = Length(across);
  if (!c.open) {
    // Distance to the side, measured across the slanted surface.
    const double side_distance =
        std::abs(radial - (c.base_radius + f.slope * h)) / std::sqrt(1 + f.slope * f.slope);
    if (c.base_radius > 0 && std::abs(h) < side_distance && std::abs(h) <= std::abs(h - f.length))
      return -f.unit;
    if (c.apex_radius > 0 && std::abs(h - f.length) < side_distance) return f.unit;
  }
  if (radial == 0) return f.slope < 0 ? f.unit : -f.unit;
  // The gradient of |across|^2 - (r(h))^2, normalised.
  return Normalize(across / radial - f.unit * f.slope);
}

Bounds BoundsOf(const Cone& c) {
  const Frame f = FrameOf(c);
  const Vec3 eb = DiscExtent(f.unit, c.base_radius), ea = DiscExtent(f.unit, c.apex_radius);
  Bounds b;
  b.Grow(c.base - eb);
  b.Grow(c.base + eb);
  b.Grow(c.apex - ea);
  b.Grow(c.apex + ea);
  return b;
}

bool Inside(const Cone& c, const Vec3& point) {
  const Frame f = FrameOf(c);
  const Vec3 local = point - c.base;
  const double h = Dot(local, f.unit);
  if (!(h > 0 && h < f.length)) return false;
  const Vec3 across = local - f.unit * h;
  const double r = c.base_radius + f.slope * h;
  return Dot(across, across) < r * r;
}

Cone Transformed(const Cone& c, const Similarity& by) {
  return {by.Point(c.base), c.base_radius * by.Magnitude(),
          by.Point(c.apex), c.apex_radius * by.Magnitude(),
          c.open,           c.material};
}

}  // namespace lancer::shapes
