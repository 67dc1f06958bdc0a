#pragma once

#include <cstdint>

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "geometry/similarity.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

// A truncated cone from `base` (radius base_radius) to `apex` (radius apex_radius, which may
// be 0 for a pointed cone), closed by flat caps unless `open` (POV-Ray's cone).
struct Cone {
  Vec3 base;
  double base_radius = 1;
  Vec3 apex{0, 1, 0};
  double apex_radius = 0;
  bool open = false;
  std::uint32_t material = 0;  // the scene's material id; the geometry ignores it
};

// Smallest t in (t_min, t_max) where the ray meets the side or a cap, else kNoHit.
double Intersect(const Cone& cone, const Ray& ray, double t_min, double t_max);
// Outward unit normal of the side or cap nearest the surface point.
Vec3 NormalAt(const Cone& cone, const Vec3& point);
Bounds BoundsOf(const Cone& cone);
// Strictly inside the solid (answers for the capped cone).
bool Inside(const Cone& cone, const Vec3& point);
inline bool IsSolid(const Cone& cone) { return !cone.open; }
Cone Transformed(const Cone& cone, const Similarity& by);

}  // namespace lancer::shapes
