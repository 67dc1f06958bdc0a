#pragma once

#include <cstdint>

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "geometry/rotation.h"
#include "geometry/similarity.h"
#include "geometry/vec3.h"

namespace lancer::shapes {

// A box centred on `center`, of side lengths[k] along the k-th column of `orientation` (a
// rotation).
struct Box {
  Vec3 center;
  Vec3 lengths{1, 1, 1};
  Mat3 orientation;
  std::uint32_t material = 0;  // the scene's material id; the geometry ignores it
};

// Smallest t in (t_min, t_max) where the ray meets the box's surface, else kNoHit; from inside
// the box this is where the ray leaves it.
double Intersect(const Box& box, const Ray& ray, double t_min, double t_max);

// Outward unit normal of the face a surface point lies on (the face it is nearest to).
Vec3 NormalAt(const Box& box, const Vec3& point);

Bounds BoundsOf(const Box& box);
bool Inside(const Box& box, const Vec3& point);
inline bool IsSolid(const Box&) { return true; }
Box Transformed(const Box& box, const Similarity& by);

}  // namespace lancer::shapes
