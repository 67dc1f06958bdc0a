#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "base/huge_pages.h"

namespace lancer::accel {

// An axis-aligned box in float. Built from double bounds rounded outward, so it always
// contains the shape it bounds.
struct Aabb {
  float lo[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                 std::numeric_limits<float>::infinity()};
  float hi[3] = {-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                 -std::numeric_limits<float>::infinity()};
};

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
    for (int k = 0; k < 3; ++k) {
      origin[k] = static_cast<float>(origin_[k]);
      // A tiny stand-in for a zero component keeps (plane - origin) * inverse free of NaNs.
      double d = direction[k];
      if (std::abs(d) < 1e-30) d = std::copysign(1e-30, d);
      inverse_direction[k] = static_cast<float>(1.0 / d);
      const bool negative = d < 0;
      near_offset[k] = (negative ? 16 : 0) + 4 * k;
      far_offset[k] = (negative ? 0 : 16) + 4 * k;
    }
  }
};

// Ray-box slab test: on a hit, the entry distance into the node, else +infinity.
inline float NodeEntry(const BvhNode& node, const TraversalRay& ray, float t_min, float t_max) {
  // Robust traversal (pbrt, "Conservative Ray-Bounds Intersections"): widen far distances by 2 *
  // gamma(3) of float rounding.
  constexpr float kWiden = 1 + 2 * (3 * std::numeric_limits<float>::epsilon() * 0.5f) /
                                   (1 - 3 * std::numeric_limits<float>::epsilon() * 0.5f);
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
      if (entry.t <= t_max) {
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

}  // namespace lancer::accel
