#pragma once

#include "geometry/rotation.h"
#include "geometry/similarity.h"
#include "geometry/vec3.h"
#include "scene/scene.h"

// The language's similarities, baked into world-space shapes: translate by a vector, rotate
// about the world origin, scale (homothety of ratio f != 0) about the world origin; a negative
// f is a point reflection through the origin followed by the homothety of ratio |f|. Each
// shape's own shapes::Transformed does the work; these name the three steps.
namespace lancer::scene {

template <class Shape>
Shape Translated(const Shape& shape, const Vec3& by) {
  using shapes::Transformed;
  return Transformed(shape, Similarity::Translation(by));
}
template <class Shape>
Shape Rotated(const Shape& shape, const Mat3& r) {
  using shapes::Transformed;
  return Transformed(shape, Similarity::Rotation(r));
}
template <class Shape>
Shape Scaled(const Shape& shape, double f) {
  using shapes::Transformed;
  return Transformed(shape, Similarity::Scaling(f));
}

// A directional light is at infinity: rotation turns its direction, a negative scale (a point
// reflection) reverses it, translation and a positive scale leave it as it is. A point or spot
// light's position moves with all three; rotation turns a spot's axis and a negative scale
// reverses it; scale multiplies an area light's radius by |f| (not its fade distance, as in
// POV-Ray).
Light Translated(const Light& l, const Vec3& by);
Light Rotated(const Light& l, const Mat3& r);
Light Scaled(const Light& l, double f);

// A patterned material follows its shape: the transformation composes into the pattern's
// world-to-object map. A material without a pattern is returned unchanged.
Material Translated(const Material& m, const Vec3& by);
Material Rotated(const Material& m, const Mat3& r);
Material Scaled(const Material& m, double f);

}  // namespace lancer::scene
