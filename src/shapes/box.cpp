#include "shapes/box.h"

#include <algorithm>
#include <cmath>

namespace lancer::shapes {

double Intersect(const Box& box, const Ray& ray, double t_min, double t_max) {
  // Slab test in the box's own frame, where it is axis-aligned and centred on the origin.
  const Mat3 to_local = box.orientation.Transposed();
  const Vec3 origin = to_local * (ray.origin - box.center);
  const Vec3 direction = to_local * ray.direction;
  double t_near = -kNoHit, t_far = kNoHit;
  for (int k = 0; k < 3; ++k) {
    const double h = (box.lengths[k] * 0.5);
    const double o = origin[k], d = direction[k];
    if (d == 0) {
      if (o < -h || o > h) return kNoHit;
      continue;
    }
    double t0 = (-h - o) / d, t1 = (h - o) / d;
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far) return kNoHit;
  if (t_near > t_min && t_near < t_max) return t_near;
  if (t_far > t_min && t_far < t_max) return t_far;
  return kNoHit;
}

Vec3 NormalAt(const Box& box, const Vec3& point) {
  const Vec3 local = box.orientation.Transposed() * (point - box.center);
  int axis = 0;
  double best = -1;
  for (int k = 0; k < 3; ++k) {
    const double closeness = std::abs(local[k]) / (box.lengths[k] * 0.5);
    if (closeness > best) {
      best = closeness;
      axis = k;
    }
  }
  const Vec3 column = box.orientation.Column(axis);
  return local[axis] < 0 ? -column : column;
}

Bounds BoundsOf(const Box& box) {
  // Half extent along world axis i: sum over the box axes of |axis_k[i]| * h_k.
  Vec3 extent;
  for (int i = 0; i < 3; ++i) {
    double e = 0;
    for (int k = 0; k < 3; ++k) e += std::abs(box.orientation.m[i][k]) * (box.lengths[k] * 0.5);
    (i == 0 ? extent.x : i == 1 ? extent.y : extent.z) = e;
  }
  return {box.center - extent, box.center + extent};
}

bool Inside(const Box& box, const Vec3& point) {
  const Vec3 local = box.orientation.Transposed() * (point - box.center);
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(local[k]) < (box.lengths[k] * 0.5))) return false;
  return true;
}

Box Transformed(const Box& b, const Similarity& by) {
  return {by.Point(b.center), b.lengths * by.Magnitude(),
          by.rotates ? by.rotation * b.orientation : b.orientation, b.material};
}

}  // namespace lancer::shapes
