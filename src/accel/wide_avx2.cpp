// The 8-wide BVH walks, compiled for AVX2 (and nothing more: not FMA, so that no multiply-add
// is contracted and every float operation rounds as in the SSE2 walks).
//
// Every header is included before the target switch: the inline functions they define (the
// leaf tests, the vector maths, the standard library) stay baseline x86-64 wherever the linker
// takes their out-of-line copies from, and are inlined into the AVX2 walks below, which is
// allowed (a subset of the caller's instruction set). Only what is defined after the pragma is
// AVX2: this file's own functions, all in an anonymous namespace but the four entry points, and
// triangle_leaf_avx2.h's, included after the switch for that reason.
#include "accel/wide_avx2.h"

#include <immintrin.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <new>

#include "accel/bvh.h"
#include "accel/leaf_tests.h"
#include "accel/rounding.h"
#include "accel/target.h"
#include "accel/triangles.h"

LANCER_TARGET_BEGIN("avx2")

#include "accel/triangle_leaf_avx2.h"

namespace lancer::accel::avx2 {
namespace {

// A ray broadcast to eight lanes, with the rows of Bvh8Node::bounds holding the near and far
// planes along each axis.
struct TraversalRay8 {
  __m256 origin[3];
  __m256 inverse_direction[3];
  int near_row[3];
  int far_row[3];

  explicit TraversalRay8(const TraversalRay& ray) {
    for (int k = 0; k < 3; ++k) {
      origin[k] = _mm256_set1_ps(ray.origin[k]);
      inverse_direction[k] = _mm256_set1_ps(ray.inverse_direction[k]);
      const bool negative = ray.near_offset[k] >= 16;
      near_row[k] = (negative ? 3 : 0) + k;
      far_row[k] = (negative ? 0 : 3) + k;
    }
  }
};

// The slab test of ChildEntries (bvh.h) for eight children, the same float operations lane
// by lane: the lanes' comparison (all ones where the ray may enter the child, past the count
// too), their entry distances in *entries.
[[gnu::always_inline]] inline __m256 ChildTest8(const Bvh8Node& node, const TraversalRay8& ray,
                                                __m256 t_min, __m256 t_max, __m256* entries) {
  constexpr float kWiden = kSlabWiden;
  auto distance = [&](int row, int k) {
    return _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(node.bounds[row]), ray.origin[k]),
                         ray.inverse_direction[k]);
  };
  const __m256 x0 = distance(ray.near_row[0], 0), x1 = distance(ray.far_row[0], 0);
  const __m256 y0 = distance(ray.near_row[1], 1), y1 = distance(ray.far_row[1], 1);
  const __m256 z0 = distance(ray.near_row[2], 2), z1 = distance(ray.far_row[2], 2);
  const __m256 entry = _mm256_max_ps(_mm256_max_ps(x0, y0), _mm256_max_ps(z0, t_min));
  const __m256 exit = _mm256_mul_ps(_mm256_min_ps(_mm256_min_ps(x1, y1), _mm256_min_ps(z1, t_max)),
                                    _mm256_set1_ps(kWiden));
  *entries = entry;
  return _mm256_cmp_ps(entry, exit, _CMP_LE_OS);
}

// ChildEntries (bvh.h) for eight children: the bits of the children the ray may enter.
[[gnu::always_inline]] inline int ChildEntries8(const Bvh8Node& node, const TraversalRay8& ray,
                                                __m256 t_min, __m256 t_max, __m256* entries) {
  return _mm256_movemask_ps(ChildTest8(node, ray, t_min, t_max, entries)) & ((1 << node.count) - 1);
}

// SlabRay4 (bvh.h) for eight lanes: the triangle walks' ray.
struct SlabRay8 {
  __m256 near_origin[3], far_origin[3];
  __m256 inverse_direction[3];
  int near_row[3];
  int far_row[3];

  explicit SlabRay8(const Ray& exact) {
    const TraversalRay ray(exact);
    for (int k = 0; k < 3; ++k) {
      const bool negative = ray.near_offset[k] >= 16;
      float near, far;
      SlabOrigins(exact.origin[k], negative, &near, &far);
      near_origin[k] = _mm256_set1_ps(near);
      far_origin[k] = _mm256_set1_ps(far);
      inverse_direction[k] = _mm256_set1_ps(ray.inverse_direction[k]);
      near_row[k] = (negative ? 3 : 0) + k;
      far_row[k] = (negative ? 0 : 3) + k;
    }
  }
};

// ChildEntries8 for a SlabRay8.
[[gnu::always_inline]] inline int ChildEntries8(const Bvh8Node& node, const SlabRay8& ray,
                                                __m256 t_min, __m256 t_max, __m256* entries) {
  constexpr float kWiden = kSlabWiden;
  auto distance = [&](int row, __m256 origin, int k) {
    return _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(node.bounds[row]), origin),
                         ray.inverse_direction[k]);
  };
  const __m256 x0 = distance(ray.near_row[0], ray.near_origin[0], 0);
  const __m256 x1 = distance(ray.far_row[0], ray.far_origin[0], 0);
  const __m256 y0 = distance(ray.near_row[1], ray.near_origin[1], 1);
  const __m256 y1 = distance(ray.far_row[1], ray.far_origin[1], 1);
  const __m256 z0 = distance(ray.near_row[2], ray.near_origin[2], 2);
  const __m256 z1 = distance(ray.far_row[2], ray.far_origin[2], 2);
  const __m256 entry = _mm256_max_ps(_mm256_max_ps(x0, y0), _mm256_max_ps(z0, t_min));
  const __m256 exit = _mm256_mul_ps(_mm256_min_ps(_mm256_min_ps(x1, y1), _mm256_min_ps(z1, t_max)),
                                    _mm256_set1_ps(kWiden));
  *entries = entry;
  return _mm256_movemask_ps(_mm256_cmp_ps(entry, exit, _CMP_LE_OS)) & ((1 << node.count) - 1);
}

// Starts fetching a child that waits on the stack (its four cache lines).
[[gnu::always_inline]] inline void Prefetch(const Bvh8Node* nodes, std::uint32_t child) {
  if ((child & kBvh4Leaf) == 0) {
    const char* line = reinterpret_cast<const char*>(&nodes[child]);
    for (int i = 0; i < 4; ++i) __builtin_prefetch(line + 64 * i);
  }
}

// TraverseClosest4 (bvh.h) for eight children: nearest first, the others on the stack.
// Ray8: TraversalRay8, or SlabRay8 (the triangle walks).
// From node `start` (the root: 0) on; returns the bound the walk ended with.
template <class Leaf, class Ray8>
float TraverseClosest8(const Bvh8Node* nodes, const Ray8& ray, float t_min, float t_max, Leaf& leaf,
                       std::uint32_t start = 0) {
  struct Entry {
    std::uint32_t child;
    float t;
  };
  // Each level pushes at most 7 entries, and the tree is no deeper than the binary one.
  Entry stack[7 * kMaxDepth + 1];
  int size = 0;
  const __m256 t_min8 = _mm256_set1_ps(t_min);
  std::uint32_t current = start;
  for (;;) {
    const Bvh8Node& node = nodes[current];
    __m256 entries;
    int hits = ChildEntries8(node, ray, t_min8, _mm256_set1_ps(t_max), &entries);
    if (hits != 0) {
      std::uint32_t next;
      const int first = __builtin_ctz(hits);
      const int others = hits & (hits - 1);
      if (others == 0) {
        next = node.child[first];
      } else {
        alignas(32) float t[8];
        _mm256_store_ps(t, entries);
        int order[8];
        const int n = NearestFirst(hits, t, order);
        for (int j = n - 1; j > 0; --j) {
          stack[size++] = {node.child[order[j]], t[order[j]]};
          Prefetch(nodes, node.child[order[j]]);
        }
        next = node.child[order[0]];
      }
      if ((next & kBvh4Leaf) == 0) {
        current = next;
        continue;
      }
      t_max = leaf(next & ~kBvh4Leaf, t_max);
    }
    for (;;) {
      if (size == 0) return t_max;
      const Entry entry = stack[--size];
      if (!StillOpen(entry.t, t_max)) continue;
      if ((entry.child & kBvh4Leaf) == 0) {
        current = entry.child;
        break;
      }
      t_max = leaf(entry.child & ~kBvh4Leaf, t_max);
    }
  }
}

// TraverseClosest8 for up to eight rays walked together: a node is tested for each ray of
// the group that reached it (its own slab test, ChildTest8), the children entered by any of
// them are visited nearest first by the smallest entry among those rays, each with the rays
// that entered it, and a leaf is tested for each of those rays with its own leaf test and
// bound. A ray's leaf test thus sees every leaf its own walk would test (a node it enters is
// visited with it; a node is dropped for a ray only past that ray's bound), and the leaf tests'
// answers do not depend on the order they meet the leaves in.
template <class Leaf>
void TraverseClosestGroup8(const Bvh8Node* nodes, const TraversalRay8* rays, int count, float t_min,
                           float* bound, Leaf* leaves) {
  struct Entry {
    std::uint32_t child;
    std::uint32_t rays;
    float t;
  };
  Entry stack[7 * kMaxDepth + 1];
  int size = 0;
  const __m256 t_min8 = _mm256_set1_ps(t_min);
  const __m256 infinity = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::uint32_t current = 0;
  unsigned active = (1u << count) - 1;
  const auto bounds = [&] {
    return _mm256_mul_ps(_mm256_load_ps(bound), _mm256_set1_ps(kSlabWiden));
  };
  const auto test_leaf = [&](std::uint32_t block, unsigned group) {
    for (; group != 0; group &= group - 1) {
      const int r = __builtin_ctz(group);
      bound[r] = leaves[r](block, bound[r]);
    }
  };
  for (;;) {
    if ((active & (active - 1)) == 0) {
      // One ray of the group reached this node: its own walk of the subtree.
      const int r = __builtin_ctz(active);
      bound[r] = TraverseClosest8(nodes, rays[r], t_min, bound[r], leaves[r], current);
    } else {
      const Bvh8Node& node = nodes[current];
      const __m256 counted = _mm256_castsi256_ps(
          _mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(node.count)), lane));
      __m256 nearest = infinity;
      __m256i entered = _mm256_setzero_si256();
      for (unsigned rest = active; rest != 0; rest &= rest - 1) {
        const int r = __builtin_ctz(rest);
        __m256 entries;
        const __m256 in = _mm256_and_ps(
            ChildTest8(node, rays[r], t_min8, _mm256_set1_ps(bound[r]), &entries), counted);
        nearest = _mm256_min_ps(nearest, _mm256_blendv_ps(infinity, entries, in));
        entered = _mm256_or_si256(
            entered, _mm256_and_si256(_mm256_castps_si256(in), _mm256_set1_epi32(1 << r)));
      }
      const int hits = _mm256_movemask_ps(
          _mm256_castsi256_ps(_mm256_cmpgt_epi32(entered, _mm256_setzero_si256())));
      if (hits != 0) {
        alignas(32) float t[8];
        alignas(32) std::uint32_t group[8];
        _mm256_store_ps(t, nearest);
        _mm256_store_si256(reinterpret_cast<__m256i*>(group), entered);
        int first = __builtin_ctz(hits);
        if ((hits & (hits - 1)) != 0) {
          int order[8];
          const int n = NearestFirst(hits, t, order);
          for (int j = n - 1; j > 0; --j) {
            stack[size++] = {node.child[order[j]], group[order[j]], t[order[j]]};
            Prefetch(nodes, node.child[order[j]]);
          }
          first = order[0];
        }
        const std::uint32_t next = node.child[first];
        if ((next & kBvh4Leaf) == 0) {
          current = next;
          active = group[first];
          continue;
        }
        test_leaf(next & ~kBvh4Leaf, group[first]);
      }
    }
    for (;;) {
      if (size == 0) return;
      const Entry entry = stack[--size];
      const unsigned open = entry.rays & static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(
                                             _mm256_set1_ps(entry.t), bounds(), _CMP_LE_OS)));
      if (open == 0) continue;
      if ((entry.child & kBvh4Leaf) == 0) {
        current = entry.child;
        active = open;
        break;
      }
      test_leaf(entry.child & ~kBvh4Leaf, open);
    }
  }
}

// TraverseAny4 (bvh.h) for eight children.
template <class Leaf, class Ray8>
bool TraverseAny8(const Bvh8Node* nodes, const Ray8& ray, float t_min, float t_max,
                  const Leaf& leaf) {
  std::uint32_t stack[7 * kMaxDepth + 1];
  int size = 0;
  const __m256 t_min8 = _mm256_set1_ps(t_min), t_max8 = _mm256_set1_ps(t_max);
  std::uint32_t current = 0;
  for (;;) {
    const Bvh8Node& node = nodes[current];
    __m256 unused;
    const int hits = ChildEntries8(node, ray, t_min8, t_max8, &unused);
    if (hits != 0) {
      const int last = 31 - __builtin_clz(hits);
      for (int rest = hits & ~(1 << last); rest != 0; rest &= rest - 1) {
        stack[size++] = node.child[__builtin_ctz(rest)];
        Prefetch(nodes, node.child[__builtin_ctz(rest)]);
      }
      const std::uint32_t next = node.child[last];
      if ((next & kBvh4Leaf) == 0) {
        current = next;
        continue;
      }
      if (leaf(next & ~kBvh4Leaf)) return true;
    }
    for (;;) {
      if (size == 0) return false;
      const std::uint32_t child = stack[--size];
      if ((child & kBvh4Leaf) == 0) {
        current = child;
        break;
      }
      if (leaf(child & ~kBvh4Leaf)) return true;
    }
  }
}

// The leaf test is copied in and out, so that its state lives in registers during the walk.
template <class Leaf, class Ray8>
void ClosestWith(const Bvh8Node* nodes, const Ray8& ray, float t_min, float t_max, Leaf& leaf) {
  Leaf local = leaf;
  TraverseClosest8(nodes, ray, t_min, t_max, local);
  leaf = local;
}

// leaf::TriangleClosest on 8-triangle leaves: the same decisions, the same tie rule.
struct TriangleClosest8 {
  const TriangleBlock8* blocks;
  const Ray* ray;
  TriangleRay8 block_ray;
  double t_min;
  float t_min_float;
  double closest;
  std::uint32_t slot = 0;
  double u = 0, v = 0;
  bool found = false;

  TriangleClosest8(const TriangleBlock8* blocks_, const Ray& ray_, double t_min_, double t_max)
      : blocks(blocks_),
        ray(&ray_),
        block_ray(ray_),
        t_min(t_min_),
        t_min_float(RoundDown(t_min_)),
        closest(t_max) {}

  // Not culled by the bound in float, as on the SSE2 path (leaf::TriangleClosest).
  [[gnu::always_inline]] float operator()(std::uint32_t block_index, float bound) {
    const TriangleBlock8& block = blocks[block_index];
    int lanes =
        TriangleCandidates8(block, block_ray, t_min_float, std::numeric_limits<float>::infinity());
    while (lanes != 0) {
      const int lane = __builtin_ctz(lanes);
      lanes &= lanes - 1;
      double lane_u = 0, lane_v = 0;
      const double limit = found ? leaf::Above(closest) : closest;
      const double t = leaf::TriangleLaneHit(block, lane, *ray, t_min, limit, &lane_u, &lane_v);
      if (t < closest ||
          (found && t == closest && block.id[lane] < blocks[slot / 8].id[slot % 8])) {
        closest = t;
        slot = block_index * 8 + lane;
        u = lane_u;
        v = lane_v;
        found = true;
        bound = Bound(t);
      }
    }
    return bound;
  }
};

// leaf::TriangleAny on 8-triangle leaves.
struct TriangleAny8 {
  const TriangleBlock8* blocks;
  const Ray* ray;
  TriangleRay8 block_ray;
  double t_min, t_max;
  float t_min_float, t_max_float;
  mutable std::uint32_t hit_block = 0;

  TriangleAny8(const TriangleBlock8* blocks_, const Ray& ray_, double t_min_, double t_max_)
      : blocks(blocks_),
        ray(&ray_),
        block_ray(ray_),
        t_min(t_min_),
        t_max(t_max_),
        t_min_float(RoundDown(t_min_)),
        t_max_float(Bound(t_max_)) {}

  [[gnu::always_inline]] bool operator()(std::uint32_t block_index) const {
    const TriangleBlock8& block = blocks[block_index];
    int lanes = TriangleCandidates8(block, block_ray, t_min_float, t_max_float);
    while (lanes != 0) {
      const int lane = __builtin_ctz(lanes);
      lanes &= lanes - 1;
      double u = 0, v = 0;
      if (leaf::TriangleLaneHit(block, lane, *ray, t_min, t_max, &u, &v) != kNoHit) {
        hit_block = block_index;
        return true;
      }
    }
    return false;
  }
};

}  // namespace

bool ClosestSphere(const Bvh8Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   const Ray& ray, const TraversalRay& traversal, double t_min, double t_max,
                   std::uint32_t skip_slot, SphereSlotHit* hit) {
  leaf::SphereClosest leaf(blocks, ids, ray, t_min, t_max, skip_slot);
  TraverseClosest8(nodes, TraversalRay8(traversal), leaf.t_min_float, Bound(t_max), leaf);
  if (!leaf.found) return false;
  *hit = {leaf.closest, leaf.slot};
  return true;
}

void ClosestFewSpheres(const SphereBlock* blocks, std::uint32_t block_count,
                       const std::uint32_t* ids, const Ray* rays, int count, double t_min,
                       const double* t_max, const std::uint32_t* skip_slots, SphereSlotHit* hits,
                       unsigned* found) {
  *found = 0;
  if (count < 1 || count > 8) return;
  alignas(leaf::SphereClosest) unsigned char storage[8 * sizeof(leaf::SphereClosest)];
  leaf::SphereClosest* leaves = std::launder(reinterpret_cast<leaf::SphereClosest*>(storage));
  // Each ray's leaf::SphereRay values, one ray per lane (the lanes past the count repeat the
  // first ray, and are never taken).
  enum { kOx, kOy, kOz, kDx, kDy, kDz, kInverseA, kInverseLength, kMagnitude, kValues };
  alignas(32) float lanes[kValues][8];
  alignas(32) float bound[8];
  for (int r = 0; r < count; ++r) {
    new (&leaves[r]) leaf::SphereClosest(blocks, ids, rays[r], t_min, t_max[r],
                                         skip_slots != nullptr ? skip_slots[r] : kNoSurface);
    bound[r] = Bound(t_max[r]);
  }
  for (int r = 0; r < 8; ++r) {
    const leaf::SphereRay& v = leaves[r < count ? r : 0].block_ray;
    const __m128 values[kValues] = {
        v.ox, v.oy, v.oz, v.dx, v.dy, v.dz, v.inverse_a, v.inverse_length, v.origin_magnitude};
    for (int k = 0; k < kValues; ++k) lanes[k][r] = _mm_cvtss_f32(values[k]);
    if (r >= count) bound[r] = -std::numeric_limits<float>::infinity();
  }
  const auto load = [&](int k) { return _mm256_load_ps(lanes[k]); };
  const __m256 ox = load(kOx), oy = load(kOy), oz = load(kOz);
  const __m256 dx = load(kDx), dy = load(kDy), dz = load(kDz);
  const __m256 inverse_a = load(kInverseA), inverse_length = load(kInverseLength);
  const __m256 origin_magnitude = load(kMagnitude);
  const __m256 t_low = _mm256_set1_ps(leaves[0].t_min_float);
  const __m256 zero = _mm256_setzero_ps(), sign = _mm256_set1_ps(-0.0f);
  const auto abs = [sign](__m256 v) { return _mm256_andnot_ps(sign, v); };
  __m256 t_high = _mm256_load_ps(bound);
  const int valid = (1 << count) - 1;
  for (std::uint32_t b = 0; b < block_count; ++b) {
    const SphereBlock& block = blocks[b];
    for (int lane = 0; lane < leaf::kBlock; ++lane) {
      if (std::isnan(block.radius[lane])) continue;
      // leaf::SphereCandidates for this sphere and the eight rays.
      const float sx = block.x[lane], sy = block.y[lane], sz = block.z[lane];
      const __m256 r = _mm256_set1_ps(block.radius[lane]);
      const __m256 fx = _mm256_sub_ps(ox, _mm256_set1_ps(sx));
      const __m256 fy = _mm256_sub_ps(oy, _mm256_set1_ps(sy));
      const __m256 fz = _mm256_sub_ps(oz, _mm256_set1_ps(sz));
      const __m256 b_ = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(fx, dx), _mm256_mul_ps(fy, dy)),
                                      _mm256_mul_ps(fz, dz));
      const __m256 s = _mm256_mul_ps(b_, inverse_a);
      const __m256 lx = _mm256_sub_ps(fx, _mm256_mul_ps(dx, s));
      const __m256 ly = _mm256_sub_ps(fy, _mm256_mul_ps(dy, s));
      const __m256 lz = _mm256_sub_ps(fz, _mm256_mul_ps(dz, s));
      const __m256 ll = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(lx, lx), _mm256_mul_ps(ly, ly)),
                                      _mm256_mul_ps(lz, lz));
      const __m128 centre =
          _mm_max_ps(_mm_max_ps(leaf::Abs(_mm_set_ss(sx)), leaf::Abs(_mm_set_ss(sy))),
                     leaf::Abs(_mm_set_ss(sz)));
      const __m256 centre_magnitude = _mm256_set1_ps(_mm_cvtss_f32(centre));
      const __m256 widen = _mm256_add_ps(
          _mm256_mul_ps(r, _mm256_set1_ps(1e-4f)),
          _mm256_mul_ps(_mm256_add_ps(origin_magnitude, centre_magnitude), _mm256_set1_ps(1e-5f)));
      const __m256 wide_r = _mm256_add_ps(r, widen);
      const __m256 discriminant = _mm256_sub_ps(_mm256_mul_ps(wide_r, wide_r), ll);
      const int meets = _mm256_movemask_ps(_mm256_cmp_ps(discriminant, zero, _CMP_GE_OS)) & valid;
      if (meets == 0) continue;
      const __m256 half_chord =
          _mm256_sqrt_ps(_mm256_mul_ps(_mm256_max_ps(discriminant, zero), inverse_a));
      const __m256 slack = _mm256_add_ps(_mm256_mul_ps(widen, inverse_length),
                                         _mm256_mul_ps(abs(s), _mm256_set1_ps(1e-5f)));
      const __m256 t_centre = _mm256_sub_ps(zero, s);
      const __m256 t_near = _mm256_sub_ps(_mm256_sub_ps(t_centre, half_chord), slack);
      const __m256 t_far = _mm256_add_ps(_mm256_add_ps(t_centre, half_chord), slack);
      const int candidates =
          meets & _mm256_movemask_ps(_mm256_and_ps(_mm256_cmp_ps(t_far, t_low, _CMP_GE_OS),
                                                   _mm256_cmp_ps(t_near, t_high, _CMP_LE_OS)));
      if (candidates == 0) continue;
      for (int c = candidates; c != 0; c &= c - 1) {
        const int ray = __builtin_ctz(c);
        if (leaves[ray].skip.Lanes(b, 1 << lane) == 0) continue;
        bound[ray] = leaves[ray].Decide(b, lane, bound[ray]);
      }
      t_high = _mm256_load_ps(bound);
    }
  }
  for (int r = 0; r < count; ++r) {
    if (!leaves[r].found) continue;
    hits[r] = {leaves[r].closest, leaves[r].slot};
    *found |= 1u << r;
  }
}

void ClosestSpheres(const Bvh8Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                    const Ray* rays, int count, double t_min, const double* t_max,
                    const std::uint32_t* skip_slots, SphereSlotHit* hits, unsigned* found) {
  *found = 0;
  if (count < 1 || count > 8) return;
  // Each ray's leaf test and broadcast ray, constructed for the rays there are.
  alignas(leaf::SphereClosest) unsigned char leaf_storage[8 * sizeof(leaf::SphereClosest)];
  alignas(TraversalRay8) unsigned char ray_storage[8 * sizeof(TraversalRay8)];
  alignas(32) float bound[8];  // -infinity past the count: those lanes are never entered
  for (int r = 0; r < 8; ++r) bound[r] = -std::numeric_limits<float>::infinity();
  for (int r = 0; r < count; ++r) {
    new (leaf_storage + r * sizeof(leaf::SphereClosest)) leaf::SphereClosest(
        blocks, ids, rays[r], t_min, t_max[r], skip_slots ? skip_slots[r] : kNoSurface);
    new (ray_storage + r * sizeof(TraversalRay8)) TraversalRay8(TraversalRay(rays[r]));
    bound[r] = Bound(t_max[r]);
  }
  auto* leaves = std::launder(reinterpret_cast<leaf::SphereClosest*>(leaf_storage));
  const auto* rays8 = std::launder(reinterpret_cast<const TraversalRay8*>(ray_storage));
  TraverseClosestGroup8(nodes, rays8, count, leaves[0].t_min_float, bound, leaves);
  unsigned result = 0;
  for (int r = 0; r < count; ++r) {
    if (!leaves[r].found) continue;
    hits[r] = {leaves[r].closest, leaves[r].slot};
    result |= 1u << r;
  }
  *found = result;
}

void Closest(const Bvh8Node* nodes, const Ray& ray, float t_min, float t_max,
             leaf::TriangleClosest& leaf) {
  ClosestWith(nodes, SlabRay8(ray), t_min, t_max, leaf);
}

bool Any(const Bvh8Node* nodes, const TraversalRay& ray, float t_min, float t_max,
         const leaf::SphereAny& leaf) {
  return TraverseAny8(nodes, TraversalRay8(ray), t_min, t_max, leaf);
}

bool Any(const Bvh8Node* nodes, const Ray& ray, float t_min, float t_max,
         const leaf::TriangleAny& leaf) {
  return TraverseAny8(nodes, SlabRay8(ray), t_min, t_max, leaf);
}

bool ClosestTriangle(const Bvh8Node* nodes, const TriangleBlock8* blocks, const Ray& ray,
                     double t_min, double t_max, TriangleSlotHit* hit) {
  TriangleClosest8 leaf(blocks, ray, t_min, t_max);
  TraverseClosest8(nodes, SlabRay8(ray), leaf.t_min_float, Bound(t_max), leaf);
  if (!leaf.found) return false;
  *hit = {leaf.closest, leaf.slot, leaf.u, leaf.v};
  return true;
}

bool AnyTriangle(const Bvh8Node* nodes, const TriangleBlock8* blocks, const Ray& ray, double t_min,
                 double t_max, std::uint32_t* block) {
  const TriangleAny8 leaf(blocks, ray, t_min, t_max);
  if (*block != kNoBlock && leaf(*block)) return true;
  if (!TraverseAny8(nodes, SlabRay8(ray), leaf.t_min_float, leaf.t_max_float, leaf)) return false;
  *block = leaf.hit_block;
  return true;
}

}  // namespace lancer::accel::avx2

LANCER_TARGET_END
