#include "shapes/cylinder.h"

#include <algorithm>
#include <cmath>

#include "shapes/axial.h"

namespace lancer::shapes {

double Intersect(const Cylinder& c, const Ray& ray, double t_min, double t_max) {
  const AxialFrame axis = AxialFrameOf(c.base, c.apex);
  const AxialRay r = InFrame(axis, c.base, ray);
  const double r2 = c.radius * c.radius;
  double best = kNoHit;
  const auto consider = [&](double t) {
    if (t > t_min && t < t_max && t < best) best = t;
  };
  const double a = Dot(r.dp, r.dp);
  if (a > 0) {
    // As for spheres: the discriminant from the point of closest approach, without cancellation.
    const double b = Dot(r.op, r.dp);
    const Vec3 l = r.op - r.dp * (b / a);
    const double discriminant = a * (r2 - Dot(l, l));
    if (discriminant >= 0) {
      const double q = -(b + std::copysign(std::sqrt(discriminant), b));
      const double roots[2] = {q / a, q != 0 ? (Dot(r.op, r.op) - r2) / q : q / a};
      for (double t : roots) {
        const double h = r.oh + t * r.dh;
        if (h >= 0 && h <= axis.length) consider(t);
      }
    }
  }
  if (!c.open) ForEachCapHit(axis, r, {c.radius, c.radius}, consider);
  return best;
}

Vec3 NormalAt(const Cylinder& c, const Vec3& point) {
  const AxialFrame axis = AxialFrameOf(c.base, c.apex);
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
  return AxialBounds(c.base, c.apex, AxialFrameOf(c.base, c.apex).unit, c.radius, c.radius);
}

bool Inside(const Cylinder& c, const Vec3& point) {
  return InsideAxial(AxialFrameOf(c.base, c.apex), c.base, point,
                     [&c](double) { return c.radius; });
}

Cylinder Transformed(const Cylinder& c, const Similarity& by) {
  return {by.Point(c.base), by.Point(c.apex), c.radius * by.Magnitude(), c.open, c.material};
}

}  // namespace lancer::shapes
