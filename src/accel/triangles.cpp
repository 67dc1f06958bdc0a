#include "accel/triangles.h"

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "accel/rounding.h"
#include "shapes/triangle.h"

namespace lancer::accel {
namespace {

constexpr int kBlock = 4;

// A ray broadcast for the SSE triangle prefilter.
struct BlockRay {
  __m128 o[3], d[3];
  explicit BlockRay(const Ray& ray) {
    for (int k = 0; k < 3; ++k) {
      o[k] = _mm_set1_ps(static_cast<float>(ray.origin[k]));
      d[k] = _mm_set1_ps(static_cast<float>(ray.direction[k]));
    }
  }
};

__m128 Abs(__m128 v) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), v); }

// Lanes whose triangle the ray may cross with t in [t_min, t_max]: Möller-Trumbore in float on
// the triangle widened by 1e-4 of its size (and t by 1e-4 of itself), so that float rounding
// does not reject a true hit; the double test decides.
[[gnu::always_inline]] inline int CandidateLanes(const TriangleBlock& block, const BlockRay& ray,
                                                 float t_min, float t_max) {
  __m128 a[3], e1[3], e2[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = _mm_load_ps(block.corner[0][k]);
    e1[k] = _mm_sub_ps(_mm_load_ps(block.corner[1][k]), a[k]);
    e2[k] = _mm_sub_ps(_mm_load_ps(block.corner[2][k]), a[k]);
  }
  const auto cross = [](const __m128* x, const __m128* y, int i, int j) {
    return _mm_sub_ps(_mm_mul_ps(x[i], y[j]), _mm_mul_ps(x[j], y[i]));
  };
  const auto dot = [](const __m128* x, const __m128* y) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(x[0], y[0]), _mm_mul_ps(x[1], y[1])),
                      _mm_mul_ps(x[2], y[2]));
  };
  const __m128 p[3] = {cross(ray.d, e2, 1, 2), cross(ray.d, e2, 2, 0), cross(ray.d, e2, 0, 1)};
  const __m128 det = dot(e1, p);
  const __m128 s[3] = {_mm_sub_ps(ray.o[0], a[0]), _mm_sub_ps(ray.o[1], a[1]),
                       _mm_sub_ps(ray.o[2], a[2])};
  const __m128 sign = _mm_and_ps(det, _mm_set1_ps(-0.0f));
  const __m128 abs_det = Abs(det);
  const __m128 u = _mm_xor_ps(dot(s, p), sign);
  const __m128 q[3] = {cross(s, e1, 1, 2), cross(s, e1, 2, 0), cross(s, e1, 0, 1)};
  const __m128 v = _mm_xor_ps(dot(ray.d, q), sign);
  const __m128 margin = _mm_mul_ps(abs_det, _mm_set1_ps(1e-4f));
  const __m128 minus_margin = _mm_sub_ps(_mm_setzero_ps(), margin);
  __m128 mask = _mm_and_ps(_mm_cmpge_ps(u, minus_margin), _mm_cmpge_ps(v, minus_margin));
  mask = _mm_and_ps(mask, _mm_cmple_ps(_mm_add_ps(u, v), _mm_add_ps(abs_det, margin)));
  if (_mm_movemask_ps(mask) == 0) return 0;
  const __m128 t = _mm_xor_ps(dot(e2, q), sign);
  const __m128 t_slack = _mm_mul_ps(Abs(t), _mm_set1_ps(1e-4f));
  mask = _mm_and_ps(mask,
                    _mm_cmpge_ps(_mm_add_ps(t, t_slack), _mm_mul_ps(_mm_set1_ps(t_min), abs_det)));
  mask = _mm_and_ps(mask,
                    _mm_cmple_ps(_mm_sub_ps(t, t_slack), _mm_mul_ps(_mm_set1_ps(t_max), abs_det)));
  mask = _mm_and_ps(mask, _mm_cmpgt_ps(abs_det, _mm_setzero_ps()));
  return _mm_movemask_ps(mask);
}

// The double test of one lane, on the float corners.
double LaneHit(const TriangleBlock& block, int lane, const Ray& ray, double t_min, double t_max,
               double* u, double* v) {
  const auto corner = [&](int k) {
    return Vec3{block.corner[k][0][lane], block.corner[k][1][lane], block.corner[k][2][lane]};
  };
  return shapes::IntersectTriangle(corner(0), corner(1), corner(2), ray, t_min, t_max, u, v);
}

}  // namespace

TriangleBvh::TriangleBvh(std::size_t count, const std::function<void(std::size_t, float*)>& corners,
                         const BuildOptions& options) {
  if (count == 0) return;
  BuildOptions leaf_options = options;
  leaf_options.max_leaf_size = kBlock;
  leaf_options.leaf_block = kBlock;
  Bvh bvh = Bvh::Build(
      count,
      [&corners](std::size_t i) {
        float xyz[9];
        corners(i, xyz);
        Aabb box;
        for (int k = 0; k < 3; ++k) {
          box.lo[k] = std::min({xyz[k], xyz[3 + k], xyz[6 + k]});
          box.hi[k] = std::max({xyz[k], xyz[3 + k], xyz[6 + k]});
        }
        return box;
      },
      leaf_options);
  std::size_t leaves = 0;
  for (const BvhNode& node : bvh.nodes) leaves += node.count > 0;
  blocks_.resize(leaves);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::uint32_t next = 0;
  for (BvhNode& node : bvh.nodes) {
    if (node.count == 0) continue;
    TriangleBlock& block = blocks_[next];
    for (int lane = 0; lane < kBlock; ++lane) {
      float xyz[9];
      if (lane < node.count) {
        const std::uint32_t id = bvh.order[node.index + lane];
        corners(id, xyz);
        block.id[lane] = id;
      } else {
        std::fill(xyz, xyz + 9, nan);
        block.id[lane] = 0;
      }
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) block.corner[k][c][lane] = xyz[3 * k + c];
    }
    node.index = next++;
  }
  nodes_ = CollapseToBvh4(bvh.nodes);
}

std::size_t TriangleBvh::MemoryBytes() const {
  return nodes_.size() * sizeof(Bvh4Node) + blocks_.size() * sizeof(TriangleBlock);
}

bool TriangleBvh::Intersect(const Ray& ray, double t_min, double t_max, TriangleHit* hit) const {
  if (nodes_.empty()) return false;
  const double origin[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const double direction[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  const TraversalRay traversal(origin, direction);
  const BlockRay block_ray(ray);
  const float t_min_float = RoundDown(t_min);
  double closest = t_max;
  std::uint32_t slot = 0;
  double best_u = 0, best_v = 0;
  bool found = false;
  TraverseClosest4(
      nodes_.data(), TraversalRay4(traversal), t_min_float,
      Bound(closest), [&](std::uint32_t block_index, float bound) __attribute__((always_inline)) {
        const TriangleBlock& block = blocks_[block_index];
        int lanes = CandidateLanes(block, block_ray, t_min_float, bound);
        while (lanes != 0) {
          const int lane = __builtin_ctz(lanes);
          lanes &= lanes - 1;
          double u = 0, v = 0;
          const double t = LaneHit(block, lane, ray, t_min, closest, &u, &v);
          if (t < closest) {
            closest = t;
            slot = block_index * kBlock + lane;
            best_u = u;
            best_v = v;
            found = true;
            bound = Bound(t);
          }
        }
        return bound;
      });
  if (!found) return false;
  const TriangleBlock& block = blocks_[slot / kBlock];
  const int lane = static_cast<int>(slot % kBlock);
  const auto corner = [&](int k) {
    return Vec3{block.corner[k][0][lane], block.corner[k][1][lane], block.corner[k][2][lane]};
  };
  const Vec3 a = corner(0);
  *hit = {closest, block.id[lane], best_u, best_v, Cross(corner(1) - a, corner(2) - a)};
  return true;
}

bool TriangleBvh::Occluded(const Ray& ray, double t_min, double t_max) const {
  if (nodes_.empty()) return false;
  const double origin[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const double direction[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  const TraversalRay traversal(origin, direction);
  const BlockRay block_ray(ray);
  const float t_min_float = RoundDown(t_min), t_max_float = Bound(t_max);
  return TraverseAny4(nodes_.data(), TraversalRay4(traversal), t_min_float, t_max_float,
                      [&](std::uint32_t block_index) {
                        const TriangleBlock& block = blocks_[block_index];
                        int lanes = CandidateLanes(block, block_ray, t_min_float, t_max_float);
                        while (lanes != 0) {
                          const int lane = __builtin_ctz(lanes);
                          lanes &= lanes - 1;
                          double u = 0, v = 0;
                          if (LaneHit(block, lane, ray, t_min, t_max, &u, &v) != kNoHit)
                            return true;
                        }
                        return false;
                      });
}

}  // namespace lancer::accel
