#pragma once

#include <cstdint>

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "geometry/similarity.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

// A flat disc around `center` in the plane of unit `normal`, of outer radius `radius`, with a
// hole of radius `hole` (0: none) in its middle (POV-Ray's disc). Not a solid.
struct Disc {
  Vec3 center;
  Vec3 normal{0, 1, 0};
  double radius = 1;
  double hole = 0;
  std::uint32_t material = 0;  // the scene's material id; the geometry ignores it
};

// The t in (t_min, t_max) where the ray crosses the disc, else kNoHit (also edge-on).
double Intersect(const Disc& disc, const Ray& ray, double t_min, double t_max);
inline Vec3 NormalAt(const Disc& disc, const Vec3&) { return disc.normal; }
Bounds BoundsOf(const Disc& disc);
inline bool Inside(const Disc&, const Vec3&) { return false; }
inline bool IsSolid(const Disc&) { return false; }
Disc Transformed(const Disc& disc, const Similarity& by);

}  // namespace lancer::shapes
