#include "scene/transform.h"

#include <cmath>

namespace lancer::scene {

// n.(p - by) = shift  <=>  n.p = shift + n.by
Plane Translated(const Plane& p, const Vec3& by) {
  return {p.normal, p.shift + Dot(p.normal, by), p.material};
}
Plane Rotated(const Plane& p, const Mat3& r) { return {r * p.normal, p.shift, p.material}; }
// n.(p / f) = shift  <=>  n.p = f * shift
Plane Scaled(const Plane& p, double f) { return {p.normal, p.shift * f, p.material}; }

Box Translated(const Box& b, const Vec3& by) {
  return {b.center + by, b.lengths, b.orientation, b.material};
}
Box Rotated(const Box& b, const Mat3& r) {
  return {r * b.center, b.lengths, r * b.orientation, b.material};
}
// A box is symmetric about its centre: a point reflection keeps its axes.
Box Scaled(const Box& b, double f) {
  return {b.center * f, b.lengths * std::fabs(f), b.orientation, b.material};
}

Light Translated(const Light& l, const Vec3& by) {
  Light moved = l;
  if (l.kind != LightKind::kDirectional) moved.position = l.position + by;
  return moved;
}
Light Rotated(const Light& l, const Mat3& r) {
  Light turned = l;
  turned.direction = r * l.direction;
  if (l.kind != LightKind::kDirectional) turned.position = r * l.position;
  return turned;
}
Light Scaled(const Light& l, double f) {
  Light scaled = l;
  // A point reflection (f < 0) reverses every direction, the light's too.
  if (f < 0) scaled.direction = -l.direction;
  if (l.kind != LightKind::kDirectional) {
    scaled.position = l.position * f;
    scaled.radius = l.radius * std::abs(f);
  }
  return scaled;
}

// The new world-to-object map is the old one after the inverse of the transformation.
Material Translated(const Material& m, const Vec3& by) {
  if (m.pattern.kind == PatternKind::kNone) return m;
  Material moved = m;
  Affine& a = moved.pattern.to_object;
  a.offset = a.offset - a.linear * by;
  return moved;
}
Material Rotated(const Material& m, const Mat3& r) {
  if (m.pattern.kind == PatternKind::kNone) return m;
  Material turned = m;
  Affine& a = turned.pattern.to_object;
  a.linear = a.linear * r.Transposed();
  return turned;
}
Material Scaled(const Material& m, double f) {
  if (m.pattern.kind == PatternKind::kNone) return m;
  Material scaled = m;
  Affine& a = scaled.pattern.to_object;
  for (auto& row : a.linear.m)
    for (double& x : row) x /= f;
  return scaled;
}

}  // namespace lancer::scene
