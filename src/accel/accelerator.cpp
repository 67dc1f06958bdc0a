#include "accel/accelerator.h"

#include <cmath>

namespace lancer::accel {
namespace {

float RoundDown(double v) {
  const float f = static_cast<float>(v);
  return f > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

float RoundUp(double v) {
  const float f = static_cast<float>(v);
  return f < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

Aabb ToAabb(const shapes::Bounds& b) {
  Aabb a;
  for (int k = 0; k < 3; ++k) {
    a.lo[k] = RoundDown(b.lo[k]);
    a.hi[k] = RoundUp(b.hi[k]);
  }
  return a;
}

// The float bound to keep culling with after a hit at t: never below t.
float Bound(double t) { return RoundUp(t); }

}  // namespace

PackedSphere Pack(const shapes::Sphere& sphere) {
  return {static_cast<float>(sphere.center.x), static_cast<float>(sphere.center.y),
          static_cast<float>(sphere.center.z), static_cast<float>(sphere.radius)};
}

Accelerator::Accelerator(std::span<const shapes::Sphere> spheres,
                         std::span<const shapes::Box> boxes,
                         std::span<const shapes::Plane> planes, const BuildOptions& options)
    : planes_(planes.begin(), planes.end()) {
  {
    std::vector<Aabb> bounds(spheres.size());
    for (std::size_t i = 0; i < spheres.size(); ++i)
      bounds[i] = ToAabb(shapes::SphereBounds(Unpack(Pack(spheres[i]))));
    sphere_bvh_ = Bvh::Build(bounds, options);
  }
  spheres_.resize(spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i)
    spheres_[i] = Pack(spheres[sphere_bvh_.order()[i]]);
  {
    std::vector<Aabb> bounds(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) bounds[i] = ToAabb(shapes::BoxBounds(boxes[i]));
    box_bvh_ = Bvh::Build(bounds, options);
  }
  boxes_.resize(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) boxes_[i] = boxes[box_bvh_.order()[i]];
}

shapes::Sphere Accelerator::StoredSphere(std::uint32_t index) const {
  for (std::size_t i = 0; i < spheres_.size(); ++i)
    if (sphere_bvh_.order()[i] == index) return Unpack(spheres_[i]);
  return {};
}

std::size_t Accelerator::MemoryBytes() const {
  return sphere_bvh_.MemoryBytes() + spheres_.capacity() * sizeof(PackedSphere) +
         box_bvh_.MemoryBytes() + boxes_.capacity() * sizeof(shapes::Box) +
         planes_.capacity() * sizeof(shapes::Plane);
}

bool Accelerator::Intersect(const shapes::Ray& ray, double t_min, double t_max, Hit* hit) const {
  const double origin[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const double direction[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  const TraversalRay traversal(origin, direction);
  double closest = t_max;
  std::uint32_t closest_slot = 0;
  ShapeKind kind = ShapeKind::kSphere;
  bool found = false;
  // Culling runs in float (widened); each candidate is decided in double.
  const float t_min_float = RoundDown(t_min);
  if (!spheres_.empty()) {
    TraverseClosest(sphere_bvh_.nodes().data(), traversal, t_min_float, Bound(closest),
                    [&](std::uint32_t first, std::uint32_t count, float bound) {
                      for (std::uint32_t i = first; i < first + count; ++i) {
                        const double t =
                            shapes::IntersectSphere(Unpack(spheres_[i]), ray, t_min, closest);
                        if (t < closest) {
                          closest = t;
                          closest_slot = i;
                          found = true;
                          bound = Bound(t);
                        }
                      }
                      return bound;
                    });
  }
  if (!boxes_.empty()) {
    TraverseClosest(box_bvh_.nodes().data(), traversal, t_min_float, Bound(closest),
                    [&](std::uint32_t first, std::uint32_t count, float bound) {
                      for (std::uint32_t i = first; i < first + count; ++i) {
                        const double t = shapes::IntersectBox(boxes_[i], ray, t_min, closest);
                        if (t < closest) {
                          closest = t;
                          closest_slot = i;
                          kind = ShapeKind::kBox;
                          found = true;
                          bound = Bound(t);
                        }
                      }
                      return bound;
                    });
  }
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    const double t = shapes::IntersectPlane(planes_[i], ray, t_min, closest);
    if (t < closest) {
      closest = t;
      closest_slot = static_cast<std::uint32_t>(i);
      kind = ShapeKind::kPlane;
      found = true;
    }
  }
  if (!found) return false;
  hit->t = closest;
  hit->kind = kind;
  const Vec3 point = ray.At(closest);
  switch (kind) {
    case ShapeKind::kSphere:
      hit->index = sphere_bvh_.order()[closest_slot];
      hit->normal = shapes::SphereNormal(Unpack(spheres_[closest_slot]), point);
      break;
    case ShapeKind::kBox:
      hit->index = box_bvh_.order()[closest_slot];
      hit->normal = shapes::BoxNormal(boxes_[closest_slot], point);
      break;
    case ShapeKind::kPlane:
      hit->index = closest_slot;
      hit->normal = planes_[closest_slot].normal;
      break;
  }
  return true;
}

bool Accelerator::Occluded(const shapes::Ray& ray, double t_min, double t_max) const {
  for (const shapes::Plane& plane : planes_)
    if (shapes::IntersectPlane(plane, ray, t_min, t_max) != shapes::kNoHit) return true;
  const double origin[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const double direction[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  const TraversalRay traversal(origin, direction);
  const float t_min_float = RoundDown(t_min), t_max_float = Bound(t_max);
  if (!spheres_.empty() &&
      TraverseAny(sphere_bvh_.nodes().data(), traversal, t_min_float, t_max_float,
                  [&](std::uint32_t first, std::uint32_t count) {
                    for (std::uint32_t i = first; i < first + count; ++i)
                      if (shapes::IntersectSphere(Unpack(spheres_[i]), ray, t_min, t_max) !=
                          shapes::kNoHit)
                        return true;
                    return false;
                  }))
    return true;
  return !boxes_.empty() &&
         TraverseAny(box_bvh_.nodes().data(), traversal, t_min_float, t_max_float,
                     [&](std::uint32_t first, std::uint32_t count) {
                       for (std::uint32_t i = first; i < first + count; ++i)
                         if (shapes::IntersectBox(boxes_[i], ray, t_min, t_max) != shapes::kNoHit)
                           return true;
                       return false;
                     });
}

}  // namespace lancer::accel
