#include "shapes/cylinder.h"

#include <algorithm>
#include <cmath>

#include "shapes/quadric.h"

namespace lancer::shapes {
namespace {

// The cylinder's frame: unit axis and length.
struct Axis {
  Vec3 unit;
  double length;
};

Axis AxisOf(const Cylinder& c) {
  const Vec3 axis = c.apex - c.base;
  const double length = Length(axis);
  return {axis / length, length};
}

}  // namespace

double Intersect(const Cylinder& c, const Ray& ray, double t_min, double t_max) {
  const Axis axis = AxisOf(c);
  const Vec3 o = ray.origin - c.base;
  const double oh = Dot(o, axis.unit), dh = Dot(ray.direction, axis.unit);
  // Components across the axis.
  const Vec3 op = o - axis.unit * oh, dp = ray.direction - axis.unit * dh;
  const double r2 = c.radius * c.radius;
  double best = kNoHit;
  const auto consider = [&](double t) {
    if (t > t_min && t < t_max && t < best) best = t;
  };
  const double a = Dot(dp, dp);
  if (a > 0) {
    // As for spheres: the discriminant from the point of closest approach, without cancellation.
    const double b = Dot(op, dp);
    const Vec3 l = op - dp * (b / a);
    const double discriminant = a * (r2 - Dot(l, l));
    if (discriminant >= 0) {
      const double q = -(b + std::copysign(std::sqrt(discriminant), b));
      const double roots[2] = {q / a, q != 0 ? (Dot(op, op) - r2) / q : q / a};
      for (double t : roots) {
        const double h = oh + t * dh;
        if (h >= 0 && h <= axis.length) consider(t);
      }
    }
  }
  if (!c.open && dh != 0) {
    for (double plane : {0.0, axis.length}) {
      const double t = (plane - oh) / dh;
      const Vec3 across = op + dp * t;
      if (Dot(across, across) <= r2) consider(t);
    }
  }
  return best;
}

Vec3 NormalAt(const Cylinder& c, const Vec3& point) {
  const Axis axis = AxisOf(c);
  const Vec3 local = point - c.base;
  const double h = Dot(local, axis.unit);
  const Vec3 across = local - axis.unit * h;
  const double radial = Length(across);
  if (!c.open) {
    const double side_distance = std::abs(radial - c.radius);
    if (std::abs(h) < side_distance && std::abs(h) <= std::abs(h - axis.length)) return -axis.unit;
    if (std::abs(h - axis.length) < side_distance) return axis.unit;
  }
  if (radial == 0) return -axis.unit;
  return across / radial;
}

Bounds BoundsOf(const Cylinder& c) {
  const Axis axis = AxisOf(c);
  // A disc of radius r across unit axis u extends r * sqrt(1 - u_k^2) along axis k.
  const Vec3 u = axis.unit;
  const Vec3 e{c.radius * std::sqrt(std::max(0.0, 1 - u.x * u.x)),
               c.radius * std::sqrt(std::max(0.0, 1 - u.y * u.y)),
               c.radius * std::sqrt(std::max(0.0, 1 - u.z * u.z))};
  Bounds b;
  b.Grow(c.base - e);
  b.Grow(c.base + e);
  b.Grow(c.apex - e);
  b.Grow(c.apex + e);
  return b;
}

bool Inside(const Cylinder& c, const Vec3& point) {
  const Axis axis = AxisOf(c);
  const Vec3 local = point - c.base;
  const double h = Dot(local, axis.unit);
  if (!(h > 0 && h < axis.length)) return false;
  const Vec3 across = local - axis.unit * h;
  return Dot(across, across) < c.radius * c.radius;
}

Cylinder Transformed(const Cylinder& c, const Similarity& by) {
  return {by.Point(c.base), by.Point(c.apex), c.radius * by.Magnitude(), c.open, c.material};
}

}  // namespace lancer::shapes
