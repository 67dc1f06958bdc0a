#pragma once

#include "geometry/rotation.h"
#include "geometry/vec3.h"
#include "shapes/ray.h"

namespace lancer::shapes {

// A box centred on `center`, extending half_lengths[k] along the k-th column of `orientation`
// (a rotation) on either side.
struct Box {
  Vec3 center;
  Vec3 half_lengths{0.5, 0.5, 0.5};
  Mat3 orientation;
};

// Smallest t in (t_min, t_max) where the ray meets the box's surface, else kNoHit; from inside
// the box this is where the ray leaves it.
double IntersectBox(const Box& box, const Ray& ray, double t_min, double t_max);

// Outward unit normal of the face a surface point lies on (the face it is nearest to).
Vec3 BoxNormal(const Box& box, const Vec3& point);

Bounds BoxBounds(const Box& box);

}  // namespace lancer::shapes
