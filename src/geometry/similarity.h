#pragma once

#include "geometry/bounds.h"
#include "geometry/ray.h"
#include "geometry/rotation.h"
#include "geometry/vec3.h"

namespace lancer {

// A similarity p -> scale * (rotation * p) + translation: what the language's translate,
// rotate and scale compose to. A negative scale is a point reflection through the origin and
// a homothety of ratio |scale|. Identity parts are skipped when applied, so that a plain
// translation moves a point exactly as adding the vector does.
struct Similarity {
  Mat3 rotation;
  double scale = 1;
  Vec3 translation;
  bool rotates = false;
  bool translates = false;

  static Similarity Translation(const Vec3& by) { return {Mat3::Identity(), 1, by, false, true}; }
  static Similarity Rotation(const Mat3& r) { return {r, 1, {}, true, false}; }
  static Similarity Scaling(double f) { return {Mat3::Identity(), f, {}, false, false}; }

  Vec3 Point(const Vec3& p) const {
    Vec3 q = rotates ? rotation * p : p;
    if (scale != 1) q = q * scale;
    return translates ? q + translation : q;
  }
  // How sizes (radii, lengths) scale: |scale|.
  double Magnitude() const { return scale < 0 ? -scale : scale; }
  // A direction (or normal): rotated, reversed by a point reflection, not scaled.
  Vec3 Direction(const Vec3& d) const {
    const Vec3 r = rotates ? rotation * d : d;
    return scale < 0 ? -r : r;
  }
  // The inverse map of a point.
  Vec3 InversePoint(const Vec3& p) const {
    Vec3 q = translates ? p - translation : p;
    if (scale != 1) q = q / scale;
    return rotates ? rotation.Transposed() * q : q;
  }
  // The inverse map of a ray direction, scaled too, so that ray parameters t agree.
  Vec3 InverseVector(const Vec3& d) const {
    Vec3 q = scale != 1 ? d / scale : d;
    return rotates ? rotation.Transposed() * q : q;
  }
  // A world ray in the local frame: its origin mapped back, its direction scaled too, so that
  // ray parameters t agree.
  Ray InverseRay(const Ray& ray) const {
    return {InversePoint(ray.origin), InverseVector(ray.direction)};
  }
  // This one after `first`: p -> this(first(p)).
  Similarity After(const Similarity& first) const {
    Similarity r;
    r.rotates = rotates || first.rotates;
    r.rotation = rotates && first.rotates ? rotation * first.rotation
                 : rotates                ? rotation
                                          : first.rotation;
    r.scale = scale * first.scale;
    r.translates = translates || first.translates;
    r.translation = first.translates ? Point(first.translation) : translation;
    return r;
  }
};

// The bounds of a box's image (its eight corners transformed).
inline Bounds Transformed(const Bounds& b, const Similarity& s) {
  Bounds r;
  if (b.Empty()) return r;
  for (int i = 0; i < 8; ++i)
    r.Grow(s.Point({i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z}));
  return r;
}

}  // namespace lancer
