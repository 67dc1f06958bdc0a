#pragma once

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "accel/rounding.h"
#include "accel/simd.h"
#include "base/huge_pages.h"
#include "geometry/aabb.h"
#include "geometry/ray.h"
#include "geometry/vec3.h"

namespace lancer::accel {

// One node of the flattened BVH, 32 bytes. Interior nodes (count == 0) have their first child
// right after them and the second at `index`; leaves hold `count` primitives starting at
// position `index` of Bvh::order() (users may renumber leaves to point at their own arrays).
struct alignas(32) BvhNode {
  float lo[3];
  std::uint32_t index;
  float hi[3];
  std::uint16_t count;
  std::uint8_t axis;
  std::uint8_t padding;
};
static_assert(sizeof(BvhNode) == 32);

// Traversal stacks hold this many entries; the build keeps the tree shallower than that.
inline constexpr int kMaxDepth = 128;

struct BuildOptions {
  // Leaves hold at most this many primitives (1..255); the SAH may choose smaller leaves.
  int max_leaf_size = 4;
  // Threads for the build; 0 = all hardware threads.
  int threads = 0;
  // Primitives one leaf test handles together (a SIMD block): the SAH costs a leaf of n
  // primitives as ceil(n / leaf_block) tests.
  int leaf_block = 1;
  // The walks to build for: kAvx2 and kAvx512 give 8-wide trees (walked by wide_avx2.cpp),
  // kSse2 4-wide ones. A path the processor lacks is never used (it falls back to the widest
  // below it the processor has). Unset:
  // DefaultSimd(), except that a sphere tree too small to fill 8-wide nodes is built 4 wide
  // unless LANCER_SIMD forces a path (Accelerator::SpherePath).
  std::optional<SimdPath> simd = std::nullopt;
  // Whether Accelerator::IntersectPacket may walk the sphere and triangle trees with packets of
  // rays, and Accelerator::IntersectGroup the sphere tree with groups of them (only on the AVX2
  // path, and unless LANCER_PACKETS=off); the answers are the same either way.
  bool packets = true;
  // Triangles per leaf of a TriangleBvh's AVX2 tree: 8 (TriangleBlock8, tested 8 wide), or 4
  // (TriangleBlock, tested 4 wide: the layout before the 8-wide leaves, kept so that
  // benchmarks and tests can set the two side by side). The SSE2 tree always has 4.
  int avx2_triangle_leaf = 8;
  // Accelerator: the directions to prepare (Accelerator::PrepareDirection), their grids built
  // beside the sphere tree where there are many spheres and more than one thread.
  std::vector<Vec3> shadow_directions = {};
};

// A bounding volume hierarchy built with the binned surface area heuristic.
struct Bvh {
  static Bvh Build(std::span<const Aabb> bounds, const BuildOptions& options);
  // The same, asking bounds_of(i) for each primitive's box (saves an array of bounds).
  static Bvh Build(std::size_t count, const std::function<Aabb(std::size_t)>& bounds_of,
                   const BuildOptions& options);

  // Bytes in use (node storage is reserved generously but only touched pages are resident).
  std::size_t MemoryBytes() const {
    return nodes.size() * sizeof(BvhNode) + order.size() * sizeof(std::uint32_t);
  }

  // Nodes in depth-first order; nodes[0] is the root. Empty when there are no primitives.
  LargeVector<BvhNode> nodes;
  // Primitive indices (into the span given to Build) in leaf order.
  LargeVector<std::uint32_t> order;
};

// A ray prepared for traversal: float origin, reciprocal direction, and for each axis the byte
// offsets inside a BvhNode of the near and far slab planes.
struct TraversalRay {
  float origin[3];
  float inverse_direction[3];
  int near_offset[3];
  int far_offset[3];

  TraversalRay(const double origin_[3], const double direction[3]) {
    for (int k = 0; k < 3; ++k) SetAxis(k, origin_[k], direction[k]);
  }
  explicit TraversalRay(const Ray& ray) {
    for (int k = 0; k < 3; ++k) SetAxis(k, ray.origin[k], ray.direction[k]);
  }

 private:
  void SetAxis(int k, double origin_k, double direction_k) {
    origin[k] = static_cast<float>(origin_k);
    // A tiny stand-in for a zero component keeps (plane - origin) * inverse free of NaNs.
    double d = direction_k;
    if (std::abs(d) < 1e-30) d = std::copysign(1e-30, d);
    inverse_direction[k] = static_cast<float>(1.0 / d);
    const bool negative = d < 0;
    near_offset[k] = (negative ? 16 : 0) + 4 * k;
    far_offset[k] = (negative ? 0 : 16) + 4 * k;
  }
};

// Robust traversal (pbrt, "Conservative Ray-Bounds Intersections"): far distances, and the
// bound a node's entry is compared with, are widened by 2 * gamma(3) of float rounding.
inline constexpr float kSlabWiden = 1 + 2 * (3 * std::numeric_limits<float>::epsilon() * 0.5f) /
                                            (1 - 3 * std::numeric_limits<float>::epsilon() * 0.5f);

// Whether a node whose entry distance was found before the bound fell to t_max may still hold
// a hit: the slab test's own condition (entry <= t_max * widening), so that a node the walk
// keeps for later is culled exactly as if it were tested again now. (Comparing with t_max
// unwidened culled the leaf of a hit a float ulp below its rounded-up bound, e.g. a mesh's
// flat base resting on a floor, depending on whether the walk reached it directly or later.)
inline bool StillOpen(float entry, float t_max) { return entry <= t_max * kSlabWiden; }

// The children in `hits` (two or more, child i's entry distance t[i]) nearest first, ties in
// slot order: writes their slots to `order` and returns how many. The wide walks visit
// order[0] now and push the others, farthest first, so that they pop nearest first.
[[gnu::always_inline]] inline int NearestFirst(int hits, const float* t, int* order) {
  const int first = __builtin_ctz(hits);
  const int others = hits & (hits - 1);
  if ((others & (others - 1)) == 0) {  // two children, the common case
    const int second = __builtin_ctz(others);
    // Without a branch (which of two children is nearer is data): where swap, both flip.
    const int flip = (first ^ second) & -static_cast<int>(t[second] < t[first]);
    order[0] = first ^ flip;
    order[1] = second ^ flip;
    return 2;
  }
  int n = 0;  // insertion sort by entry distance
  while (hits != 0) {
    const int i = __builtin_ctz(hits);
    hits &= hits - 1;
    int j = n++;
    while (j > 0 && t[order[j - 1]] > t[i]) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = i;
  }
  return n;
}

// Ray-box slab test: on a hit, the entry distance into the node, else +infinity.
inline float NodeEntry(const BvhNode& node, const TraversalRay& ray, float t_min, float t_max) {
  constexpr float kWiden = kSlabWiden;
  const char* base = reinterpret_cast<const char*>(&node);
  auto plane = [base](int offset) { return *reinterpret_cast<const float*>(base + offset); };
  const float x0 = (plane(ray.near_offset[0]) - ray.origin[0]) * ray.inverse_direction[0];
  const float x1 = (plane(ray.far_offset[0]) - ray.origin[0]) * ray.inverse_direction[0];
  const float y0 = (plane(ray.near_offset[1]) - ray.origin[1]) * ray.inverse_direction[1];
  const float y1 = (plane(ray.far_offset[1]) - ray.origin[1]) * ray.inverse_direction[1];
  const float z0 = (plane(ray.near_offset[2]) - ray.origin[2]) * ray.inverse_direction[2];
  const float z1 = (plane(ray.far_offset[2]) - ray.origin[2]) * ray.inverse_direction[2];
  const float entry = std::max(std::max(x0, y0), std::max(z0, t_min));
  const float exit = std::min(std::min(x1, y1), std::min(z1, t_max)) * kWiden;
  return entry <= exit ? entry : std::numeric_limits<float>::infinity();
}

// Closest-hit traversal. leaf(first, count, t_max) tests primitives order[first ..
// first+count) and returns the new (smaller or equal) float bound on the closest hit distance.
template <class Leaf>
void TraverseClosest(const BvhNode* nodes, const TraversalRay& ray, float t_min, float t_max,
                     Leaf&& leaf) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  if (NodeEntry(nodes[0], ray, t_min, t_max) == kInfinity) return;
  struct Entry {
    std::uint32_t node;
    float t;
  };
  Entry stack[kMaxDepth];
  int size = 0;
  std::uint32_t current = 0;
  for (;;) {
    const BvhNode& node = nodes[current];
    if (node.count > 0) {
      t_max = leaf(node.index, node.count, t_max);
    } else {
      const std::uint32_t first = current + 1, second = node.index;
      const float t_first = NodeEntry(nodes[first], ray, t_min, t_max);
      const float t_second = NodeEntry(nodes[second], ray, t_min, t_max);
      if (t_first != kInfinity) {
        if (t_second != kInfinity) {
          // Near child first; the far one waits on the stack with its entry distance.
          if (t_second < t_first) {
            stack[size++] = {first, t_first};
            current = second;
          } else {
            stack[size++] = {second, t_second};
            current = first;
          }
        } else {
          current = first;
        }
        // The next node's first child is adjacent to it; fetch its second child early.
        if (nodes[current].count == 0) __builtin_prefetch(&nodes[nodes[current].index]);
        continue;
      }
      if (t_second != kInfinity) {
        current = second;
        continue;
      }
    }
    // Pop the next node that may still hold a closer hit.
    for (;;) {
      if (size == 0) return;
      const Entry entry = stack[--size];
      if (StillOpen(entry.t, t_max)) {
        current = entry.node;
        break;
      }
    }
  }
}

// Any-hit traversal: stops as soon as leaf(first, count) returns true; returns whether it did.
template <class Leaf>
bool TraverseAny(const BvhNode* nodes, const TraversalRay& ray, float t_min, float t_max,
                 Leaf&& leaf) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  if (NodeEntry(nodes[0], ray, t_min, t_max) == kInfinity) return false;
  std::uint32_t stack[kMaxDepth];
  int size = 0;
  std::uint32_t current = 0;
  for (;;) {
    const BvhNode& node = nodes[current];
    if (node.count > 0) {
      if (leaf(node.index, node.count)) return true;
    } else {
      const std::uint32_t first = current + 1, second = node.index;
      const float t_first = NodeEntry(nodes[first], ray, t_min, t_max);
      const float t_second = NodeEntry(nodes[second], ray, t_min, t_max);
      // Near child first here too: occluders close to the ray origin are the likely ones.
      if (t_first != kInfinity) {
        if (t_second != kInfinity) {
          const bool second_nearer = t_second < t_first;
          stack[size++] = second_nearer ? first : second;
          current = second_nearer ? second : first;
        } else {
          current = first;
        }
        continue;
      }
      if (t_second != kInfinity) {
        current = second;
        continue;
      }
    }
    if (size == 0) return false;
    current = stack[--size];
  }
}

// One node of a 4-wide BVH, 128 bytes (two cache lines): the boxes of its children in SoA
// layout, so that one SSE slab test covers all four. bounds[k] holds the children's lower
// planes along axis k, bounds[3 + k] their upper planes. Children fill slots 0 .. count-1;
// child[i] is a node index, or (with kBvh4Leaf set) the `index` of a leaf of the binary BVH.
// Unused slots hold an empty box and are masked off by `count` as well.
struct alignas(64) Bvh4Node {
  float bounds[6][4];
  std::uint32_t child[4];
  std::uint32_t count;
  std::uint32_t padding[3];
};
static_assert(sizeof(Bvh4Node) == 128);

inline constexpr std::uint32_t kBvh4Leaf = 0x80000000u;

// Collapses a binary BVH into a 4-wide one: each node takes the (up to) four descendants
// reached by repeatedly opening the child of largest surface area. Leaves must hold what one
// leaf call handles (the count is not kept), and their `index` must stay below kBvh4Leaf.
// Nodes are in depth-first order; nodes[0] is the root (also for a tree that is one leaf).
LargeVector<Bvh4Node> CollapseToBvh4(const LargeVector<BvhNode>& binary);

// One node of an 8-wide BVH, 256 bytes (four cache lines): Bvh4Node's layout for eight
// children (kBvh4Leaf marks leaves here too), for the AVX2 walks (wide_avx2.cpp).
struct alignas(64) Bvh8Node {
  float bounds[6][8];
  std::uint32_t child[8];
  std::uint32_t count;
  std::uint32_t padding[7];
};
static_assert(sizeof(Bvh8Node) == 256);

// CollapseToBvh4 for eight children: the same greedy opening of the largest child, the same
// leaves (so both trees reach the same leaf blocks).
LargeVector<Bvh8Node> CollapseToBvh8(const LargeVector<BvhNode>& binary);

// A ray broadcast to four lanes for the 4-wide slab test, with the rows of Bvh4Node::bounds
// that hold the near and far planes along each axis.
struct TraversalRay4 {
  __m128 origin[3];
  __m128 inverse_direction[3];
  int near_row[3];
  int far_row[3];

  explicit TraversalRay4(const TraversalRay& ray) {
    for (int k = 0; k < 3; ++k) {
      origin[k] = _mm_set1_ps(ray.origin[k]);
      inverse_direction[k] = _mm_set1_ps(ray.inverse_direction[k]);
      const bool negative = ray.near_offset[k] >= 16;
      near_row[k] = (negative ? 3 : 0) + k;
      far_row[k] = (negative ? 0 : 3) + k;
    }
  }
};

// The float origins a triangle walk measures one axis's slab planes from, for a double origin
// coordinate o: `near` at or beyond o along the ray (a near plane's distance never above the
// double ray's), `far` at or before it, each one float further than rounding needs, so that a
// ray running along a box's face with a zero direction component still meets the box. With the
// float origin of TraversalRay, a box the double ray crosses within 1 ulp of its face could be
// culled (rounding the origin moves the ray by more than the slab test's widening covers when
// the direction is nearly parallel to the face): a crack between leaves.
// Never subnormal (a subnormal operand slowed every slab test of a ray from an origin
// coordinate 0 by a fifth): the smallest normal float, or 0, on the same side of o instead.
inline void SlabOrigins(double o, bool negative, float* near, float* far) {
  constexpr float kMin = std::numeric_limits<float>::min();
  float up = RoundUp(o), down = RoundDown(o);
  if (std::isfinite(up) && std::isfinite(down)) {
    up = NextUp(up);
    down = NextDown(down);
  }
  if (std::abs(up) < kMin) up = up > 0 ? kMin : 0;
  if (std::abs(down) < kMin) down = down < 0 ? -kMin : 0;
  *near = negative ? down : up;
  *far = negative ? up : down;
}

// A ray for the triangle walks' 4-wide slab test: TraversalRay4's, each plane measured from its
// SlabOrigins origin.
struct SlabRay4 {
  __m128 near_origin[3], far_origin[3];
  __m128 inverse_direction[3];
  int near_row[3];
  int far_row[3];

  SlabRay4(const TraversalRay& ray, const Ray& exact) {
    for (int k = 0; k < 3; ++k) {
      const bool negative = ray.near_offset[k] >= 16;
      float near, far;
      SlabOrigins(exact.origin[k], negative, &near, &far);
      near_origin[k] = _mm_set1_ps(near);
      far_origin[k] = _mm_set1_ps(far);
      inverse_direction[k] = _mm_set1_ps(ray.inverse_direction[k]);
      near_row[k] = (negative ? 3 : 0) + k;
      far_row[k] = (negative ? 0 : 3) + k;
    }
  }
};

// The 4-wide NodeEntry: entry distances into the node's children (lanes whose bit is clear in
// the returned mask are misses). The same float operations as NodeEntry, so it culls exactly
// as the binary walk does.
inline int ChildEntries(const Bvh4Node& node, const TraversalRay4& ray, __m128 t_min, __m128 t_max,
                        __m128* entries) {
  constexpr float kWiden = kSlabWiden;
  auto distance = [&](int row, int k) {
    return _mm_mul_ps(_mm_sub_ps(_mm_load_ps(node.bounds[row]), ray.origin[k]),
                      ray.inverse_direction[k]);
  };
  const __m128 x0 = distance(ray.near_row[0], 0), x1 = distance(ray.far_row[0], 0);
  const __m128 y0 = distance(ray.near_row[1], 1), y1 = distance(ray.far_row[1], 1);
  const __m128 z0 = distance(ray.near_row[2], 2), z1 = distance(ray.far_row[2], 2);
  const __m128 entry = _mm_max_ps(_mm_max_ps(x0, y0), _mm_max_ps(z0, t_min));
  const __m128 exit =
      _mm_mul_ps(_mm_min_ps(_mm_min_ps(x1, y1), _mm_min_ps(z1, t_max)), _mm_set1_ps(kWiden));
  *entries = entry;
  return _mm_movemask_ps(_mm_cmple_ps(entry, exit)) & ((1 << node.count) - 1);
}

// The same for a SlabRay4.
inline int ChildEntries(const Bvh4Node& node, const SlabRay4& ray, __m128 t_min, __m128 t_max,
                        __m128* entries) {
  constexpr float kWiden = kSlabWiden;
  auto distance = [&](int row, __m128 origin, int k) {
    return _mm_mul_ps(_mm_sub_ps(_mm_load_ps(node.bounds[row]), origin), ray.inverse_direction[k]);
  };
  const __m128 x0 = distance(ray.near_row[0], ray.near_origin[0], 0);
  const __m128 x1 = distance(ray.far_row[0], ray.far_origin[0], 0);
  const __m128 y0 = distance(ray.near_row[1], ray.near_origin[1], 1);
  const __m128 y1 = distance(ray.far_row[1], ray.far_origin[1], 1);
  const __m128 z0 = distance(ray.near_row[2], ray.near_origin[2], 2);
  const __m128 z1 = distance(ray.far_row[2], ray.far_origin[2], 2);
  const __m128 entry = _mm_max_ps(_mm_max_ps(x0, y0), _mm_max_ps(z0, t_min));
  const __m128 exit =
      _mm_mul_ps(_mm_min_ps(_mm_min_ps(x1, y1), _mm_min_ps(z1, t_max)), _mm_set1_ps(kWiden));
  *entries = entry;
  return _mm_movemask_ps(_mm_cmple_ps(entry, exit)) & ((1 << node.count) - 1);
}

// Starts fetching a child that waits on a traversal stack (both cache lines of a node).
inline void PrefetchChild(const Bvh4Node* nodes, std::uint32_t child) {
  if ((child & kBvh4Leaf) == 0) {
    __builtin_prefetch(&nodes[child]);
    __builtin_prefetch(reinterpret_cast<const char*>(&nodes[child]) + 64);
  }
}

// Closest-hit traversal of a 4-wide BVH, children visited nearest first. leaf(index, t_max)
// tests the leaf and returns the new (smaller or equal) float bound on the closest hit.
// Ray4: TraversalRay4, or SlabRay4 (the triangle walks).
template <class Leaf, class Ray4>
void TraverseClosest4(const Bvh4Node* nodes, const Ray4& ray, float t_min, float t_max,
                      Leaf&& leaf) {
  struct Entry {
    std::uint32_t child;
    float t;
  };
  // Each level pushes at most 3 entries, and the tree is no deeper than the binary one.
  Entry stack[3 * kMaxDepth + 1];
  int size = 0;
  const __m128 t_min4 = _mm_set1_ps(t_min);
  // Always an interior node; leaves are tested where they are reached.
  std::uint32_t current = 0;
  for (;;) {
    const Bvh4Node& node = nodes[current];
    __m128 entries;
    int hits = ChildEntries(node, ray, t_min4, _mm_set1_ps(t_max), &entries);
    if (hits != 0) {
      std::uint32_t next;
      const int first = __builtin_ctz(hits);
      const int others = hits & (hits - 1);
      if (others == 0) {
        next = node.child[first];
      } else {
        alignas(16) float t[4];
        _mm_store_ps(t, entries);
        int order[4];
        const int n = NearestFirst(hits, t, order);
        for (int j = n - 1; j > 0; --j) {
          stack[size++] = {node.child[order[j]], t[order[j]]};
          PrefetchChild(nodes, node.child[order[j]]);
        }
        next = node.child[order[0]];
      }
      if ((next & kBvh4Leaf) == 0) {
        current = next;
        continue;
      }
      t_max = leaf(next & ~kBvh4Leaf, t_max);
    }
    // Pop the next child that may still hold a closer hit; leaves are tested on the spot.
    for (;;) {
      if (size == 0) return;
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

// Any-hit traversal of a 4-wide BVH: stops as soon as leaf(index) returns true; returns
// whether it did. Children go in slot order, last first: finding the nearest one cost more
// than it saved on the benchmark scenes.
template <class Leaf, class Ray4>
bool TraverseAny4(const Bvh4Node* nodes, const Ray4& ray, float t_min, float t_max, Leaf&& leaf) {
  std::uint32_t stack[3 * kMaxDepth + 1];
  int size = 0;
  const __m128 t_min4 = _mm_set1_ps(t_min), t_max4 = _mm_set1_ps(t_max);
  std::uint32_t current = 0;
  for (;;) {
    const Bvh4Node& node = nodes[current];
    __m128 unused;
    const int hits = ChildEntries(node, ray, t_min4, t_max4, &unused);
    if (hits != 0) {
      const int last = 31 - __builtin_clz(hits);
      for (int rest = hits & ~(1 << last); rest != 0; rest &= rest - 1) {
        stack[size++] = node.child[__builtin_ctz(rest)];
        PrefetchChild(nodes, node.child[__builtin_ctz(rest)]);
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

}  // namespace lancer::accel
