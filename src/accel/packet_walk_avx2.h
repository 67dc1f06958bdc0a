#pragma once

// The frustum walk of a packet of rays over the 8-wide or 4-wide tree, shared by the sphere
// packets (packet_spheres_avx2.h: 8 and 16 rays) and the triangle packets (mesh_packet_avx2.cpp:
// 8). Include it after the AVX2 (or AVX-512) target switch, after <immintrin.h>, accel/bvh.h and
// accel/rounding.h: its functions are compiled for that instruction set in each file that
// includes it, and sit in an unnamed namespace so that no copy of them is shared with a file
// compiled for another.
//
// Why the walk keeps every node a ray's own walk keeps: a node is culled for the whole packet
// by a frustum test whose entry and exit are the smallest and largest of the rays' own float
// slab values (float rounding is monotonic, so the extremes over the rays' reciprocal
// directions bound every ray's value). At a leaf each ray then runs its own slab test on the
// leaf's box (RaysInBox), the same float operations as the single-ray walks with its own bound.

#include "accel/lanes_avx2.h"

namespace lancer::accel::avx2 {
namespace {

// What the frustum test needs of a packet: the planes' origins (the same for every ray: one
// float origin for the sphere walks, SlabOrigins' near and far ones for the triangle walks),
// the rows of the node bounds (the same signs for every ray), each ray's reciprocal direction
// (lane i: ray i) and the smallest and largest of them, broadcast.
struct Frustum {
  float near_origin[3], far_origin[3];
  int near_row[3], far_row[3];
  __m256 inverse[3];
  __m256 inverse_lo[3], inverse_hi[3];
};

// The frustum's slab test of the eight children of a node (lanes = children): their entry
// distances in entries, and the mask of the children some ray may enter.
[[gnu::always_inline]] inline int FrustumEntries(const Bvh8Node& node, const Frustum& p,
                                                 __m256 t_min, float t_max, float* entries) {
  const auto distance = [&](int row, float origin, int k, bool nearest) {
    const __m256 a = _mm256_sub_ps(_mm256_load_ps(node.bounds[row]), _mm256_set1_ps(origin));
    const __m256 lo = _mm256_mul_ps(a, p.inverse_lo[k]), hi = _mm256_mul_ps(a, p.inverse_hi[k]);
    return nearest ? _mm256_min_ps(lo, hi) : _mm256_max_ps(lo, hi);
  };
  const __m256 x0 = distance(p.near_row[0], p.near_origin[0], 0, true);
  const __m256 x1 = distance(p.far_row[0], p.far_origin[0], 0, false);
  const __m256 y0 = distance(p.near_row[1], p.near_origin[1], 1, true);
  const __m256 y1 = distance(p.far_row[1], p.far_origin[1], 1, false);
  const __m256 z0 = distance(p.near_row[2], p.near_origin[2], 2, true);
  const __m256 z1 = distance(p.far_row[2], p.far_origin[2], 2, false);
  const __m256 entry = _mm256_max_ps(_mm256_max_ps(x0, y0), _mm256_max_ps(z0, t_min));
  const __m256 exit =
      _mm256_mul_ps(_mm256_min_ps(_mm256_min_ps(x1, y1), _mm256_min_ps(z1, _mm256_set1_ps(t_max))),
                    _mm256_set1_ps(kSlabWiden));
  _mm256_store_ps(entries, entry);
  return _mm256_movemask_ps(_mm256_cmp_ps(entry, exit, _CMP_LE_OS)) & ((1 << node.count) - 1);
}

// The same for the four children of a 4-wide node.
[[gnu::always_inline]] inline int FrustumEntries(const Bvh4Node& node, const Frustum& p,
                                                 __m256 t_min, float t_max, float* entries) {
  const auto distance = [&](int row, float origin, int k, bool nearest) {
    const __m128 a = _mm_sub_ps(_mm_load_ps(node.bounds[row]), _mm_set1_ps(origin));
    const __m128 lo = _mm_mul_ps(a, _mm256_castps256_ps128(p.inverse_lo[k]));
    const __m128 hi = _mm_mul_ps(a, _mm256_castps256_ps128(p.inverse_hi[k]));
    return nearest ? _mm_min_ps(lo, hi) : _mm_max_ps(lo, hi);
  };
  const __m128 x0 = distance(p.near_row[0], p.near_origin[0], 0, true);
  const __m128 x1 = distance(p.far_row[0], p.far_origin[0], 0, false);
  const __m128 y0 = distance(p.near_row[1], p.near_origin[1], 1, true);
  const __m128 y1 = distance(p.far_row[1], p.far_origin[1], 1, false);
  const __m128 z0 = distance(p.near_row[2], p.near_origin[2], 2, true);
  const __m128 z1 = distance(p.far_row[2], p.far_origin[2], 2, false);
  const __m128 entry =
      _mm_max_ps(_mm_max_ps(x0, y0), _mm_max_ps(z0, _mm256_castps256_ps128(t_min)));
  const __m128 exit = _mm_mul_ps(_mm_min_ps(_mm_min_ps(x1, y1), _mm_min_ps(z1, _mm_set1_ps(t_max))),
                                 _mm_set1_ps(kSlabWiden));
  _mm_store_ps(entries, entry);
  return _mm_movemask_ps(_mm_cmple_ps(entry, exit)) & ((1 << node.count) - 1);
}

// The rays (lanes of L: Lanes8, lanes_avx2.h, or Lanes16) whose own slab test passes the box of
// child `slot` of `parent` with their own bounds: ChildEntries8's and ChildEntries's float
// operations, lane by lane, with each ray's reciprocal direction in `inverse`.
template <class L, class Node>
[[gnu::always_inline]] inline int RaysInBox(const Node& parent, int slot, const Frustum& p,
                                            const typename L::Float* inverse,
                                            typename L::Float t_min, typename L::Float t_max) {
  using Float = typename L::Float;
  const auto distance = [&](int row, float origin, int k) {
    return (L::Floats(parent.bounds[row][slot]) - L::Floats(origin)) * inverse[k];
  };
  const Float x0 = distance(p.near_row[0], p.near_origin[0], 0);
  const Float x1 = distance(p.far_row[0], p.far_origin[0], 0);
  const Float y0 = distance(p.near_row[1], p.near_origin[1], 1);
  const Float y1 = distance(p.far_row[1], p.far_origin[1], 1);
  const Float z0 = distance(p.near_row[2], p.near_origin[2], 2);
  const Float z1 = distance(p.far_row[2], p.far_origin[2], 2);
  const Float entry = L::Max(L::Max(x0, y0), L::Max(z0, t_min));
  const Float exit = L::Min(L::Min(x1, y1), L::Min(z1, t_max)) * L::Floats(kSlabWiden);
  return L::AtMost(entry, exit);
}

// The same for eight rays, with the frustum's reciprocal directions.
template <class Node>
[[gnu::always_inline]] inline int RaysInBox(const Node& parent, int slot, const Frustum& p,
                                            __m256 t_min, __m256 t_max) {
  return RaysInBox<Lanes8>(parent, slot, p, p.inverse, t_min, t_max);
}

struct PacketEntry {
  std::uint32_t child;
  float t;  // the frustum's entry distance
  std::uint32_t parent;
  std::uint32_t slot;
};

template <class Node>
[[gnu::always_inline]] inline void PrefetchNode(const Node* nodes, std::uint32_t child) {
  if ((child & kBvh4Leaf) != 0) return;
  const char* line = reinterpret_cast<const char*>(&nodes[child]);
  for (std::size_t i = 0; i < sizeof(Node); i += 64) __builtin_prefetch(line + i);
}

// Of the children in `hits` (entries t), returns the nearest and pushes the others, farthest
// first, as TraverseClosest8 orders them.
template <class Node>
[[gnu::always_inline]] inline PacketEntry PushChildren(const Node* nodes, std::uint32_t current,
                                                       int hits, const float* t, PacketEntry* stack,
                                                       int* size) {
  const Node& node = nodes[current];
  const auto entry = [&](int i) {
    return PacketEntry{node.child[i], t[i], current, static_cast<std::uint32_t>(i)};
  };
  if ((hits & (hits - 1)) == 0) return entry(__builtin_ctz(hits));
  constexpr int kWidth = sizeof(Node::child) / sizeof(std::uint32_t);
  int order[kWidth];
  const int n = NearestFirst(hits, t, order);
  for (int j = n - 1; j > 0; --j) {
    stack[(*size)++] = entry(order[j]);
    PrefetchNode(nodes, node.child[order[j]]);
  }
  return entry(order[0]);
}

// Nearest first for the frustum; a node waiting on the stack is dropped once its entry is past
// every ray's bound. Walk: frustum() (the Frustum), t_min (__m256), packet_bound (the largest
// of the rays' float bounds) and Leaf(parent, slot, leaf index), which tests a leaf child.
template <class Node, class Walk>
void WalkTree(const Node* nodes, Walk& walk) {
  constexpr int kWidth = sizeof(Node::child) / sizeof(std::uint32_t);
  PacketEntry stack[(kWidth - 1) * kMaxDepth + 1];
  int size = 0;
  std::uint32_t current = 0;  // always an interior node
  for (;;) {
    alignas(32) float t[kWidth];
    const int hits =
        FrustumEntries(nodes[current], walk.frustum(), walk.t_min, walk.packet_bound, t);
    if (hits != 0) {
      const PacketEntry next = PushChildren(nodes, current, hits, t, stack, &size);
      if ((next.child & kBvh4Leaf) == 0) {
        current = next.child;
        continue;
      }
      walk.Leaf(nodes[current], static_cast<int>(next.slot), next.child & ~kBvh4Leaf);
    }
    for (;;) {
      if (size == 0) return;
      const PacketEntry entry = stack[--size];
      if (!StillOpen(entry.t, walk.packet_bound)) continue;
      if ((entry.child & kBvh4Leaf) == 0) {
        current = entry.child;
        break;
      }
      walk.Leaf(nodes[entry.parent], static_cast<int>(entry.slot), entry.child & ~kBvh4Leaf);
    }
  }
}

}  // namespace
}  // namespace lancer::accel::avx2
