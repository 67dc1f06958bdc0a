#include "shapes/cone.h"

#include <algorithm>
#include <cmath>

#include "shapes/axial.h"
#include "shapes/quadric.h"

namespace lancer::shapes {
namespace {

// The cone's axis, and the radius' growth per unit of height.
struct Frame : AxialFrame {
  double slope;
};

Frame FrameOf(const Cone& c) {
  const AxialFrame axis = AxialFrameOf(c.base, c.apex);
  return {axis, (c.apex_radius - c.base_radius) / axis.length};
}

}  // namespace

double Intersect(const Cone& c, const Ray& ray, double t_min, double t_max) {
  const Frame f = FrameOf(c);
  const AxialRay r = InFrame(f, c.base, ray);
  double best = kNoHit;
  const auto consider = [&](double t) {
    if (t > t_min && t < t_max && t < best) best = t;
  };
  // |op + t dp|^2 = (r0 + s t)^2 with the radius r0 + s t along the ray.
  const double r0 = c.base_radius + f.slope * r.oh, s = f.slope * r.dh;
  double roots[2];
  const int n = SolveQuadratic(Dot(r.dp, r.dp) - s * s, Dot(r.op, r.dp) - r0 * s,
                               Dot(r.op, r.op) - r0 * r0, roots);
  for (int i = 0; i < n; ++i) {
    const double h = r.oh + roots[i] * r.dh;
    // Within the height range, where the radius is the cone's (not the mirrored nappe).
    if (h >= 0 && h <= f.length && r0 + s * roots[i] >= 0) consider(roots[i]);
  }
  if (!c.open) ForEachCapHit(f, r, {c.base_radius, c.apex_radius}, consider);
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
  return AxialBounds(c.base, c.apex, FrameOf(c).unit, c.base_radius, c.apex_radius);
}

bool Inside(const Cone& c, const Vec3& point) {
  const Frame f = FrameOf(c);
  return InsideAxial(f, c.base, point, [&](double h) { return c.base_radius + f.slope * h; });
}

Cone Transformed(const Cone& c, const Similarity& by) {
  return {by.Point(c.base), c.base_radius * by.Magnitude(),
          by.Point(c.apex), c.apex_radius * by.Magnitude(),
          c.open,           c.material};
}

}  // namespace lancer::shapes
