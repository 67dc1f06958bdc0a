#pragma once

#include <cstdint>

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "geometry/similarity.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

// A right circular cylinder from `base` to `apex` (distinct points), closed by two flat caps
// unless `open` (POV-Ray's cylinder and its `open`).
struct Cylinder {
  Vec3 base;
  Vec3 apex{0, 1, 0};
  double radius = 1;
  bool open = false;
  std::uint32_t material = 0;  // the scene's material id; the geometry ignores it
};

// Smallest t in (t_min, t_max) where the ray meets the side or a cap, else kNoHit.
double Intersect(const Cylinder& cylinder, const Ray& ray, double t_min, double t_max);
// Outward unit normal of the side or cap nearest the surface point.
Vec3 NormalAt(const Cylinder& cylinder, const Vec3& point);
Bounds BoundsOf(const Cylinder& cylinder);
// Strictly inside the solid (an open cylinder has no inside; this answers for the capped one).
bool Inside(const Cylinder& cylinder, const Vec3& point);
inline bool IsSolid(const Cylinder& cylinder) { return !cylinder.open; }
Cylinder Transformed(const Cylinder& cylinder, const Similarity& by);

}  // namespace lancer::shapes
