#include "accel/accelerator.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lancer::accel {
namespace {

// std::nextafter(f, -infinity) and (f, +infinity), inline (the library call was 5 % of the
// branches of a render), for f neither NaN nor the infinity it moves towards: RoundDown and
// RoundUp only step away from a float beyond v, which is never that infinity. Checked against
// std::nextafter on every other float.
float NextDown(float f) {
  if (f == 0) return -std::numeric_limits<float>::denorm_min();
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  bits = f > 0 ? bits - 1 : bits + 1;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

float NextUp(float f) {
  if (f == 0) return std::numeric_limits<float>::denorm_min();
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  bits = f > 0 ? bits + 1 : bits - 1;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

float RoundDown(double v) {
  const float f = static_cast<float>(v);
  return f > v ? NextDown(f) : f;
}

float RoundUp(double v) {
  const float f = static_cast<float>(v);
  return f < v ? NextUp(f) : f;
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

constexpr int kBlock = 4;

shapes::Sphere BlockSphere(const SphereBlock& block, int lane) {
  return {{block.x[lane], block.y[lane], block.z[lane]}, block.radius[lane]};
}

// A ray broadcast for the SSE sphere prefilter.
struct BlockRay {
  __m128 ox, oy, oz, dx, dy, dz;
  __m128 inverse_a;         // 1 / |d|^2
  __m128 inverse_length;    // 1 / |d|
  __m128 origin_magnitude;  // max |o_k|

  explicit BlockRay(const shapes::Ray& ray) {
    ox = _mm_set1_ps(static_cast<float>(ray.origin.x));
    oy = _mm_set1_ps(static_cast<float>(ray.origin.y));
    oz = _mm_set1_ps(static_cast<float>(ray.origin.z));
    dx = _mm_set1_ps(static_cast<float>(ray.direction.x));
    dy = _mm_set1_ps(static_cast<float>(ray.direction.y));
    dz = _mm_set1_ps(static_cast<float>(ray.direction.z));
    const double a = Dot(ray.direction, ray.direction);
    inverse_a = _mm_set1_ps(static_cast<float>(1 / a));
    inverse_length = _mm_set1_ps(static_cast<float>(1 / std::sqrt(a)));
    origin_magnitude = _mm_set1_ps(static_cast<float>(
        std::max({std::abs(ray.origin.x), std::abs(ray.origin.y), std::abs(ray.origin.z)})));
  }
};

__m128 Abs(__m128 v) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), v); }

// Lanes whose sphere the ray may meet with t in [t_min, t_max]: a float test on a sphere
// widened by more than float rounding can move it, so it never rejects a true hit; the
// double test decides. Inlined into the leaf tests of both walks (one call per leaf otherwise).
[[gnu::always_inline]] inline int CandidateLanes(const SphereBlock& block, const BlockRay& ray,
                                                 float t_min, float t_max) {
  const __m128 x = _mm_load_ps(block.x), y = _mm_load_ps(block.y), z = _mm_load_ps(block.z);
  const __m128 r = _mm_load_ps(block.radius);
  const __m128 fx = _mm_sub_ps(ray.ox, x), fy = _mm_sub_ps(ray.oy, y), fz = _mm_sub_ps(ray.oz, z);
  const __m128 b = _mm_add_ps(_mm_add_ps(_mm_mul_ps(fx, ray.dx), _mm_mul_ps(fy, ray.dy)),
                              _mm_mul_ps(fz, ray.dz));
  const __m128 s = _mm_mul_ps(b, ray.inverse_a);  // -t of the point closest to the centre
  const __m128 lx = _mm_sub_ps(fx, _mm_mul_ps(ray.dx, s));
  const __m128 ly = _mm_sub_ps(fy, _mm_mul_ps(ray.dy, s));
  const __m128 lz = _mm_sub_ps(fz, _mm_mul_ps(ray.dz, s));
  const __m128 ll =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(lx, lx), _mm_mul_ps(ly, ly)), _mm_mul_ps(lz, lz));
  const __m128 centre_magnitude = _mm_max_ps(_mm_max_ps(Abs(x), Abs(y)), Abs(z));
  const __m128 widen = _mm_add_ps(
      _mm_mul_ps(r, _mm_set1_ps(1e-4f)),
      _mm_mul_ps(_mm_add_ps(ray.origin_magnitude, centre_magnitude), _mm_set1_ps(1e-5f)));
  const __m128 wide_r = _mm_add_ps(r, widen);
  const __m128 discriminant = _mm_sub_ps(_mm_mul_ps(wide_r, wide_r), ll);
  // Most blocks a ray reaches it passes between: no line meets a sphere, no distances needed.
  const int meets = _mm_movemask_ps(_mm_cmpge_ps(discriminant, _mm_setzero_ps()));
  if (meets == 0) return 0;
  const __m128 half_chord =
      _mm_sqrt_ps(_mm_mul_ps(_mm_max_ps(discriminant, _mm_setzero_ps()), ray.inverse_a));
  const __m128 slack =
      _mm_add_ps(_mm_mul_ps(widen, ray.inverse_length), _mm_mul_ps(Abs(s), _mm_set1_ps(1e-5f)));
  const __m128 t_centre = _mm_sub_ps(_mm_setzero_ps(), s);
  const __m128 t_near = _mm_sub_ps(_mm_sub_ps(t_centre, half_chord), slack);
  const __m128 t_far = _mm_add_ps(_mm_add_ps(t_centre, half_chord), slack);
  const __m128 mask =
      _mm_and_ps(_mm_cmpge_ps(t_far, _mm_set1_ps(t_min)), _mm_cmple_ps(t_near, _mm_set1_ps(t_max)));
  return meets & _mm_movemask_ps(mask);
}

}  // namespace

PackedSphere Pack(const shapes::Sphere& sphere) {
  return {static_cast<float>(sphere.center.x), static_cast<float>(sphere.center.y),
          static_cast<float>(sphere.center.z), static_cast<float>(std::abs(sphere.radius))};
}

Accelerator::Accelerator(SphereArray spheres, std::span<const shapes::Box> boxes,
                         std::span<const shapes::Plane> planes, const BuildOptions& options)
    : planes_(planes.begin(), planes.end()) {
  if (!spheres.empty()) {
    Bvh bvh;
    {
      BuildOptions sphere_options = options;
      sphere_options.max_leaf_size = std::clamp(options.max_leaf_size, 1, kBlock);
      sphere_options.leaf_block = kBlock;
      bvh = Bvh::Build(
          spheres.size(),
          [spheres](std::size_t i) {
            return ToAabb(shapes::SphereBounds(Unpack(Pack(spheres[i]))));
          },
          sphere_options);
    }
    // One SIMD block per leaf; leaves are renumbered to point at their block.
    std::size_t leaves = 0;
    for (const BvhNode& node : bvh.nodes) leaves += node.count > 0;
    blocks_.resize(leaves);
    block_ids_.assign(leaves * kBlock, 0);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::uint32_t next = 0;
    for (BvhNode& node : bvh.nodes) {
      if (node.count == 0) continue;
      SphereBlock& block = blocks_[next];
      for (int lane = 0; lane < kBlock; ++lane) {
        if (lane < node.count) {
          const std::uint32_t id = bvh.order[node.index + lane];
          const PackedSphere s = Pack(spheres[id]);
          block.x[lane] = s.x;
          block.y[lane] = s.y;
          block.z[lane] = s.z;
          block.radius[lane] = s.radius;
          block_ids_[next * kBlock + lane] = id;
        } else {
          block.x[lane] = block.y[lane] = block.z[lane] = block.radius[lane] = nan;
        }
      }
      node.index = next++;
    }
    sphere_nodes_ = CollapseToBvh4(bvh.nodes);
  }
  {
    LargeVector<Aabb> bounds(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) bounds[i] = ToAabb(shapes::BoxBounds(boxes[i]));
    box_bvh_ = Bvh::Build(bounds, options);
  }
  boxes_.resize(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) boxes_[i] = boxes[box_bvh_.order[i]];
}

std::size_t Accelerator::MemoryBytes() const {
  return sphere_nodes_.size() * sizeof(Bvh4Node) + blocks_.size() * sizeof(SphereBlock) +
         block_ids_.size() * sizeof(std::uint32_t) + box_bvh_.MemoryBytes() +
         boxes_.size() * sizeof(shapes::Box) + planes_.size() * sizeof(shapes::Plane);
}

bool Accelerator::Intersect(const shapes::Ray& ray, double t_min, double t_max, Hit* hit) const {
  const double origin[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const double direction[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  const TraversalRay traversal(origin, direction);
  double closest = t_max;
  std::uint32_t closest_slot = 0;
  ShapeKind kind = ShapeKind::kSphere;
  bool found = false;
  // Planes first: a floor hit bounds the walks below, which then skip what lies beyond it.
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    const double t = shapes::IntersectPlane(planes_[i], ray, t_min, closest);
    if (t < closest) {
      closest = t;
      closest_slot = static_cast<std::uint32_t>(i);
      kind = ShapeKind::kPlane;
      found = true;
    }
  }
  // Culling runs in float (widened); each candidate is decided in double.
  const float t_min_float = RoundDown(t_min);
  if (!sphere_nodes_.empty()) {
    const BlockRay block_ray(ray);
    TraverseClosest4(sphere_nodes_.data(), TraversalRay4(traversal), t_min_float, Bound(closest),
                     [&](std::uint32_t block_index, float bound) {
                       const SphereBlock& block = blocks_[block_index];
                       int lanes = CandidateLanes(block, block_ray, t_min_float, bound);
                       while (lanes != 0) {
                         const int lane = __builtin_ctz(lanes);
                         lanes &= lanes - 1;
                         const double t =
                             shapes::IntersectSphere(BlockSphere(block, lane), ray, t_min, closest);
                         if (t < closest) {
                           closest = t;
                           closest_slot = block_index * kBlock + lane;
                           kind = ShapeKind::kSphere;
                           found = true;
                           bound = Bound(t);
                         }
                       }
                       return bound;
                     });
  }
  if (!boxes_.empty()) {
    TraverseClosest(box_bvh_.nodes.data(), traversal, t_min_float, Bound(closest),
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
  if (!found) return false;
  hit->t = closest;
  hit->kind = kind;
  const Vec3 point = ray.At(closest);
  switch (kind) {
    case ShapeKind::kSphere:
      hit->index = block_ids_[closest_slot];
      hit->normal = shapes::SphereNormal(
          BlockSphere(blocks_[closest_slot / kBlock], closest_slot % kBlock), point);
      break;
    case ShapeKind::kBox:
      hit->index = box_bvh_.order[closest_slot];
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
  if (!sphere_nodes_.empty()) {
    const BlockRay block_ray(ray);
    if (TraverseAny4(sphere_nodes_.data(), TraversalRay4(traversal), t_min_float, t_max_float,
                     [&](std::uint32_t block_index) {
                       const SphereBlock& block = blocks_[block_index];
                       int lanes = CandidateLanes(block, block_ray, t_min_float, t_max_float);
                       while (lanes != 0) {
                         const int lane = __builtin_ctz(lanes);
                         lanes &= lanes - 1;
                         if (shapes::IntersectSphere(BlockSphere(block, lane), ray, t_min, t_max) !=
                             shapes::kNoHit)
                           return true;
                       }
                       return false;
                     }))
      return true;
  }
  return !boxes_.empty() &&
         TraverseAny(box_bvh_.nodes.data(), traversal, t_min_float, t_max_float,
                     [&](std::uint32_t first, std::uint32_t count) {
                       for (std::uint32_t i = first; i < first + count; ++i)
                         if (shapes::IntersectBox(boxes_[i], ray, t_min, t_max) != shapes::kNoHit)
                           return true;
                       return false;
                     });
}

}  // namespace lancer::accel
