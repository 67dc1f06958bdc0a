// The sphere walk of a packet of rays, compiled for AVX2 as wide_avx2.cpp is (and nothing
// more: not FMA, so that no multiply-add is contracted and every float operation rounds as in
// the single-ray walks). Every header is included before the target switch, for the reason
// given in wide_avx2.cpp; only this file's own functions are AVX2.
//
// Why the hits are the single-ray walks' hits: those walks cull with float slab tests (and a
// float prefilter per sphere) and decide each candidate in double, keeping the nearest and, of
// equal distances, the lower input index, so their answer does not depend on the order they
// meet the leaves in. Here a node is culled for the whole packet by a frustum test whose entry
// and exit are the smallest and largest of the rays' own float slab values (float rounding is
// monotonic, so the extremes over the rays' reciprocal directions bound every ray's value): it
// keeps every node some ray's own test keeps. At a leaf each ray then runs its own slab test
// on the leaf's box, the same float operations as ChildEntries8 / ChildEntries with its own
// bound, and the same prefilter (lanes = rays here, the same operations lane by lane) and the
// same double decision as leaf::SphereClosest.
#include "accel/packet_avx2.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "accel/bvh.h"
#include "accel/leaf_tests.h"
#include "accel/rounding.h"
#include "shapes/sphere.h"

// GCC's pragma; clang (the fuzz build) spells it as an attribute applied to each function.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

namespace lancer::accel::avx2 {
namespace {

constexpr int kLanes = kPacketSize;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The packet's rays, lane i holding ray i (lanes past the count repeat ray 0, masked off).
struct PacketRays {
  float origin[3];              // every ray's float origin (they are the same)
  int near_row[3], far_row[3];  // the rows of the node bounds, the same for every ray
  __m256 inverse[3];            // each ray's reciprocal direction, rounded as TraversalRay's
  __m256 inverse_lo[3], inverse_hi[3];  // the smallest and largest of them, broadcast
  // leaf::SphereRay's values of each ray.
  __m256 o[3], d[3], inverse_a, inverse_length, origin_magnitude;
};

// Loads what the walk needs of the rays; false when they differ in float origin or in the
// sign of a direction component.
bool Prepare(const SpherePacket& packet, PacketRays* out) {
  alignas(32) float inverse[3][kLanes], o[3][kLanes], d[3][kLanes];
  alignas(32) float inverse_a[kLanes], inverse_length[kLanes], magnitude[kLanes];
  bool negative_first[3] = {false, false, false};
  for (int r = 0; r < kLanes; ++r) {
    const Ray& ray = packet.rays[r < packet.count ? r : 0];
    for (int k = 0; k < 3; ++k) {
      o[k][r] = static_cast<float>(ray.origin[k]);
      d[k][r] = static_cast<float>(ray.direction[k]);
      // TraversalRay's stand-in for a zero component, and its rounding.
      double component = ray.direction[k];
      if (std::abs(component) < 1e-30) component = std::copysign(1e-30, component);
      inverse[k][r] = static_cast<float>(1.0 / component);
      const bool negative = component < 0;
      if (r == 0) {
        negative_first[k] = negative;
      } else if (negative != negative_first[k] ||
                 std::memcmp(&o[k][r], &o[k][0], sizeof(float)) != 0) {
        return false;
      }
    }
    const double a = Dot(ray.direction, ray.direction);
    inverse_a[r] = static_cast<float>(1 / a);
    inverse_length[r] = static_cast<float>(1 / std::sqrt(a));
    magnitude[r] = static_cast<float>(
        std::max({std::abs(ray.origin.x), std::abs(ray.origin.y), std::abs(ray.origin.z)}));
  }
  for (int k = 0; k < 3; ++k) {
    out->origin[k] = o[k][0];
    out->near_row[k] = (negative_first[k] ? 3 : 0) + k;
    out->far_row[k] = (negative_first[k] ? 0 : 3) + k;
    out->inverse[k] = _mm256_load_ps(inverse[k]);
    const float* first = inverse[k];
    const float* last = inverse[k] + packet.count;
    out->inverse_lo[k] = _mm256_set1_ps(*std::min_element(first, last));
    out->inverse_hi[k] = _mm256_set1_ps(*std::max_element(first, last));
    out->o[k] = _mm256_load_ps(o[k]);
    out->d[k] = _mm256_load_ps(d[k]);
  }
  out->inverse_a = _mm256_load_ps(inverse_a);
  out->inverse_length = _mm256_load_ps(inverse_length);
  out->origin_magnitude = _mm256_load_ps(magnitude);
  return true;
}

// The frustum's slab test of the eight children of a node (lanes = children): their entry
// distances in entries, and the mask of the children some ray may enter.
[[gnu::always_inline]] inline int FrustumEntries(const Bvh8Node& node, const PacketRays& p,
                                                 __m256 t_min, float t_max, float* entries) {
  const auto distance = [&](int row, int k, bool nearest) {
    const __m256 a = _mm256_sub_ps(_mm256_load_ps(node.bounds[row]), _mm256_set1_ps(p.origin[k]));
    const __m256 lo = _mm256_mul_ps(a, p.inverse_lo[k]), hi = _mm256_mul_ps(a, p.inverse_hi[k]);
    return nearest ? _mm256_min_ps(lo, hi) : _mm256_max_ps(lo, hi);
  };
  const __m256 x0 = distance(p.near_row[0], 0, true), x1 = distance(p.far_row[0], 0, false);
  const __m256 y0 = distance(p.near_row[1], 1, true), y1 = distance(p.far_row[1], 1, false);
  const __m256 z0 = distance(p.near_row[2], 2, true), z1 = distance(p.far_row[2], 2, false);
  const __m256 entry = _mm256_max_ps(_mm256_max_ps(x0, y0), _mm256_max_ps(z0, t_min));
  const __m256 exit =
      _mm256_mul_ps(_mm256_min_ps(_mm256_min_ps(x1, y1), _mm256_min_ps(z1, _mm256_set1_ps(t_max))),
                    _mm256_set1_ps(kSlabWiden));
  _mm256_store_ps(entries, entry);
  return _mm256_movemask_ps(_mm256_cmp_ps(entry, exit, _CMP_LE_OS)) & ((1 << node.count) - 1);
}

// The same for the four children of a 4-wide node.
[[gnu::always_inline]] inline int FrustumEntries(const Bvh4Node& node, const PacketRays& p,
                                                 __m256 t_min, float t_max, float* entries) {
  const auto distance = [&](int row, int k, bool nearest) {
    const __m128 a = _mm_sub_ps(_mm_load_ps(node.bounds[row]), _mm_set1_ps(p.origin[k]));
    const __m128 lo = _mm_mul_ps(a, _mm256_castps256_ps128(p.inverse_lo[k]));
    const __m128 hi = _mm_mul_ps(a, _mm256_castps256_ps128(p.inverse_hi[k]));
    return nearest ? _mm_min_ps(lo, hi) : _mm_max_ps(lo, hi);
  };
  const __m128 x0 = distance(p.near_row[0], 0, true), x1 = distance(p.far_row[0], 0, false);
  const __m128 y0 = distance(p.near_row[1], 1, true), y1 = distance(p.far_row[1], 1, false);
  const __m128 z0 = distance(p.near_row[2], 2, true), z1 = distance(p.far_row[2], 2, false);
  const __m128 entry =
      _mm_max_ps(_mm_max_ps(x0, y0), _mm_max_ps(z0, _mm256_castps256_ps128(t_min)));
  const __m128 exit = _mm_mul_ps(_mm_min_ps(_mm_min_ps(x1, y1), _mm_min_ps(z1, _mm_set1_ps(t_max))),
                                 _mm_set1_ps(kSlabWiden));
  _mm_store_ps(entries, entry);
  return _mm_movemask_ps(_mm_cmple_ps(entry, exit)) & ((1 << node.count) - 1);
}

// The rays (lanes) whose own slab test passes the box of child `slot` of `parent` with their
// own bounds: ChildEntries8's and ChildEntries's float operations, lane by lane.
template <class Node>
[[gnu::always_inline]] inline int RaysInBox(const Node& parent, int slot, const PacketRays& p,
                                            __m256 t_min, __m256 t_max) {
  const auto distance = [&](int row, int k) {
    return _mm256_mul_ps(
        _mm256_sub_ps(_mm256_set1_ps(parent.bounds[row][slot]), _mm256_set1_ps(p.origin[k])),
        p.inverse[k]);
  };
  const __m256 x0 = distance(p.near_row[0], 0), x1 = distance(p.far_row[0], 0);
  const __m256 y0 = distance(p.near_row[1], 1), y1 = distance(p.far_row[1], 1);
  const __m256 z0 = distance(p.near_row[2], 2), z1 = distance(p.far_row[2], 2);
  const __m256 entry = _mm256_max_ps(_mm256_max_ps(x0, y0), _mm256_max_ps(z0, t_min));
  const __m256 exit = _mm256_mul_ps(_mm256_min_ps(_mm256_min_ps(x1, y1), _mm256_min_ps(z1, t_max)),
                                    _mm256_set1_ps(kSlabWiden));
  return _mm256_movemask_ps(_mm256_cmp_ps(entry, exit, _CMP_LE_OS));
}

[[gnu::always_inline]] inline __m256 Abs(__m256 v) {
  return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v);
}

// leaf::SphereCandidates for one sphere of the block and the packet's rays (lanes = rays):
// the same float operations in the same order, so each lane is that ray's answer.
[[gnu::always_inline]] inline int SphereCandidates(const SphereBlock& block, int lane,
                                                   const PacketRays& ray, __m256 t_min,
                                                   __m256 t_max) {
  const __m256 x = _mm256_set1_ps(block.x[lane]), y = _mm256_set1_ps(block.y[lane]);
  const __m256 z = _mm256_set1_ps(block.z[lane]), r = _mm256_set1_ps(block.radius[lane]);
  const __m256 fx = _mm256_sub_ps(ray.o[0], x), fy = _mm256_sub_ps(ray.o[1], y);
  const __m256 fz = _mm256_sub_ps(ray.o[2], z);
  const __m256 b =
      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(fx, ray.d[0]), _mm256_mul_ps(fy, ray.d[1])),
                    _mm256_mul_ps(fz, ray.d[2]));
  const __m256 s = _mm256_mul_ps(b, ray.inverse_a);
  const __m256 lx = _mm256_sub_ps(fx, _mm256_mul_ps(ray.d[0], s));
  const __m256 ly = _mm256_sub_ps(fy, _mm256_mul_ps(ray.d[1], s));
  const __m256 lz = _mm256_sub_ps(fz, _mm256_mul_ps(ray.d[2], s));
  const __m256 ll = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(lx, lx), _mm256_mul_ps(ly, ly)),
                                  _mm256_mul_ps(lz, lz));
  const __m256 centre_magnitude = _mm256_max_ps(_mm256_max_ps(Abs(x), Abs(y)), Abs(z));
  const __m256 widen = _mm256_add_ps(
      _mm256_mul_ps(r, _mm256_set1_ps(1e-4f)),
      _mm256_mul_ps(_mm256_add_ps(ray.origin_magnitude, centre_magnitude), _mm256_set1_ps(1e-5f)));
  const __m256 wide_r = _mm256_add_ps(r, widen);
  const __m256 discriminant = _mm256_sub_ps(_mm256_mul_ps(wide_r, wide_r), ll);
  const __m256 zero = _mm256_setzero_ps();
  const int meets = _mm256_movemask_ps(_mm256_cmp_ps(discriminant, zero, _CMP_GE_OS));
  if (meets == 0) return 0;
  const __m256 half_chord =
      _mm256_sqrt_ps(_mm256_mul_ps(_mm256_max_ps(discriminant, zero), ray.inverse_a));
  const __m256 slack = _mm256_add_ps(_mm256_mul_ps(widen, ray.inverse_length),
                                     _mm256_mul_ps(Abs(s), _mm256_set1_ps(1e-5f)));
  const __m256 t_centre = _mm256_sub_ps(zero, s);
  const __m256 t_near = _mm256_sub_ps(_mm256_sub_ps(t_centre, half_chord), slack);
  const __m256 t_far = _mm256_add_ps(_mm256_add_ps(t_centre, half_chord), slack);
  const __m256 mask = _mm256_and_ps(_mm256_cmp_ps(t_far, t_min, _CMP_GE_OS),
                                    _mm256_cmp_ps(t_near, t_max, _CMP_LE_OS));
  return meets & _mm256_movemask_ps(mask);
}

[[gnu::always_inline]] inline float HorizontalMax(__m256 v) {
  __m128 m = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  m = _mm_max_ps(m, _mm_movehl_ps(m, m));
  m = _mm_max_ss(m, _mm_shuffle_ps(m, m, 1));
  return _mm_cvtss_f32(m);
}

// What the walk carries: the rays, each ray's float bound (-infinity past the count) and the
// largest of them, the bound of the frustum.
struct Walk {
  PacketRays rays;
  const SphereBlock* blocks;
  const std::uint32_t* ids;
  SpherePacket* packet;
  __m256 t_min;
  unsigned valid;
  alignas(32) float bound[kLanes];
  __m256 bounds;
  float packet_bound;

  // leaf::SphereClosest's decision for ray r and lane `lane` of the block.
  [[gnu::always_inline]] void Decide(const SphereBlock& block, std::uint32_t block_index, int lane,
                                     int r) {
    SpherePacket& p = *packet;
    const unsigned bit = 1u << r;
    const bool found = (p.found & bit) != 0;
    const double limit = found ? leaf::Above(p.closest[r]) : p.closest[r];
    const double t = shapes::Intersect(leaf::BlockSphere(block, lane), p.rays[r], p.t_min, limit);
    const std::uint32_t s = block_index * leaf::kBlock + lane;
    if (t < p.closest[r] || (found && t == p.closest[r] && ids[s] < ids[p.slot[r]])) {
      p.closest[r] = t;
      p.slot[r] = s;
      p.found |= bit;
      bound[r] = Bound(t);
    }
  }

  // Tests the block of the leaf child `slot` of `parent` for each ray that enters its box.
  template <class Node>
  [[gnu::always_inline]] void Leaf(const Node& parent, int slot, std::uint32_t block_index) {
    const int entering = RaysInBox(parent, slot, rays, t_min, bounds) & valid;
    if (entering == 0) return;
    const SphereBlock& block = blocks[block_index];
    int candidates[leaf::kBlock];
    int any = 0;
    for (int lane = 0; lane < leaf::kBlock; ++lane) {
      // Unused lanes hold NaN.
      const bool used = block.radius[lane] == block.radius[lane];
      candidates[lane] = used ? SphereCandidates(block, lane, rays, t_min, bounds) & entering : 0;
      any |= candidates[lane];
    }
    if (any == 0) return;
    for (int lane = 0; lane < leaf::kBlock; ++lane) {
      for (int c = candidates[lane]; c != 0; c &= c - 1)
        Decide(block, block_index, lane, __builtin_ctz(c));
    }
    bounds = _mm256_load_ps(bound);
    packet_bound = HorizontalMax(bounds);
  }
};

struct Entry {
  std::uint32_t child;
  float t;  // the frustum's entry distance
  std::uint32_t parent;
  std::uint32_t slot;
};

template <class Node>
[[gnu::always_inline]] inline void Prefetch(const Node* nodes, std::uint32_t child) {
  if ((child & kBvh4Leaf) != 0) return;
  const char* line = reinterpret_cast<const char*>(&nodes[child]);
  for (std::size_t i = 0; i < sizeof(Node); i += 64) __builtin_prefetch(line + i);
}

// Of the children in `hits` (entries t), returns the nearest and pushes the others, farthest
// first, as TraverseClosest8 orders them.
template <class Node>
[[gnu::always_inline]] inline Entry PushChildren(const Node* nodes, std::uint32_t current, int hits,
                                                 const float* t, Entry* stack, int* size) {
  const Node& node = nodes[current];
  const auto entry = [&](int i) {
    return Entry{node.child[i], t[i], current, static_cast<std::uint32_t>(i)};
  };
  const int first = __builtin_ctz(hits);
  const int others = hits & (hits - 1);
  if (others == 0) return entry(first);
  if ((others & (others - 1)) == 0) {
    const int second = __builtin_ctz(others);
    const bool swap = t[second] < t[first];
    const int near = swap ? second : first, far = swap ? first : second;
    stack[(*size)++] = entry(far);
    Prefetch(nodes, node.child[far]);
    return entry(near);
  }
  Entry sorted[8];
  int n = 0;
  while (hits != 0) {
    const int i = __builtin_ctz(hits);
    hits &= hits - 1;
    const Entry e = entry(i);
    int j = n++;
    while (j > 0 && sorted[j - 1].t > e.t) {
      sorted[j] = sorted[j - 1];
      --j;
    }
    sorted[j] = e;
  }
  for (int j = n - 1; j > 0; --j) {
    stack[(*size)++] = sorted[j];
    Prefetch(nodes, sorted[j].child);
  }
  return sorted[0];
}

// Nearest first for the frustum; a node waiting on the stack is dropped once its entry is past
// every ray's bound.
template <class Node>
void WalkTree(const Node* nodes, Walk& walk) {
  constexpr int kWidth = sizeof(Node::child) / sizeof(std::uint32_t);
  Entry stack[(kWidth - 1) * kMaxDepth + 1];
  int size = 0;
  std::uint32_t current = 0;  // always an interior node
  for (;;) {
    alignas(32) float t[kWidth];
    const int hits = FrustumEntries(nodes[current], walk.rays, walk.t_min, walk.packet_bound, t);
    if (hits != 0) {
      const Entry next = PushChildren(nodes, current, hits, t, stack, &size);
      if ((next.child & kBvh4Leaf) == 0) {
        current = next.child;
        continue;
      }
      walk.Leaf(nodes[current], static_cast<int>(next.slot), next.child & ~kBvh4Leaf);
    }
    for (;;) {
      if (size == 0) return;
      const Entry entry = stack[--size];
      if (!StillOpen(entry.t, walk.packet_bound)) continue;
      if ((entry.child & kBvh4Leaf) == 0) {
        current = entry.child;
        break;
      }
      walk.Leaf(nodes[entry.parent], static_cast<int>(entry.slot), entry.child & ~kBvh4Leaf);
    }
  }
}

template <class Node>
bool ClosestWith(const Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                 SpherePacket& packet) {
  Walk walk;
  if (packet.count < 1 || packet.count > kLanes || !Prepare(packet, &walk.rays)) return false;
  walk.blocks = blocks;
  walk.ids = ids;
  walk.packet = &packet;
  walk.t_min = _mm256_set1_ps(RoundDown(packet.t_min));
  walk.valid = (1u << packet.count) - 1;
  for (int r = 0; r < kLanes; ++r)
    walk.bound[r] = r < packet.count ? Bound(packet.closest[r]) : -kInfinity;
  walk.bounds = _mm256_load_ps(walk.bound);
  walk.packet_bound = HorizontalMax(walk.bounds);
  WalkTree(nodes, walk);
  return true;
}

}  // namespace

bool ClosestPacket(const Bvh8Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet) {
  return ClosestWith(nodes, blocks, ids, packet);
}

bool ClosestPacket(const Bvh4Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet) {
  return ClosestWith(nodes, blocks, ids, packet);
}

}  // namespace lancer::accel::avx2

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
