// The sphere any-hit walk of a packet of shadow rays, compiled for AVX2 as wide_avx2.cpp is
// (and nothing more: not FMA, so that no multiply-add is contracted and every float operation
// rounds as in the single-ray walks). Every header is included before the target switch, for
// the reason given in wide_avx2.cpp; only this file's own functions are AVX2.
//
// Why a ray is occluded exactly when the single-ray walk (Accelerator::Occluded: the float slab
// tests of TraverseAny8 / TraverseAny4, leaf::SphereAny's float prefilter and double test)
// says so: the rays share their direction, so they share its reciprocal and the rows of the
// node bounds they test. A node is culled for the packet by one slab test from the largest of
// the rays' float origins for the near planes and the smallest for the far ones (the other way
// round along a negative direction): float subtraction and multiplication are monotonic, so its
// entry is at most and its exit at least every ray's own, and it keeps every node some ray's own
// test keeps. At a leaf each ray runs its own slab test on the leaf's box (ChildEntries8's and
// ChildEntries's float operations, lanes = rays), leaf::SphereCandidates' operations lane by
// lane, and shapes::Intersect in double on each candidate. Which occluder a walk meets first
// does not matter: the answer is whether there is one.
#include "accel/shadow_avx2.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "accel/bvh.h"
#include "accel/leaf_tests.h"
#include "accel/rounding.h"
#include "accel/target.h"
#include "shapes/sphere.h"

LANCER_TARGET_BEGIN("avx2")

#include "accel/packet_walk_avx2.h"
#include "accel/sphere_lanes_avx2.h"

namespace lancer::accel::avx2 {
namespace {

constexpr int kLanes = kShadowPacketSize;

// The packet's rays, lane i holding ray i (lanes past the count repeat ray 0, never open).
struct BeamRays {
  int near_row[3], far_row[3];  // the rows of the node bounds (one direction: the same)
  __m256 inverse[3];            // the reciprocal direction, rounded as TraversalRay's
  __m256 near_origin[3];        // the beam's origins for the near and the far planes
  __m256 far_origin[3];
  __m256 o[3];  // each ray's float origin (TraversalRay's, SphereRay's)
  __m256 d[3];  // leaf::SphereRay's values: the same for every ray...
  __m256 inverse_a, inverse_length;
  __m256 origin_magnitude;  // ... but this one
};

// TraversalRay's and leaf::SphereRay's values of the rays, and the beam's origins over the
// open rays.
void Prepare(const ShadowPacket& packet, BeamRays* out) {
  const Vec3 direction = packet.rays[0].direction;
  alignas(32) float o[3][kLanes], magnitude[kLanes];
  for (int r = 0; r < kLanes; ++r) {
    const Vec3& origin = packet.rays[r < packet.count ? r : 0].origin;
    for (int k = 0; k < 3; ++k) o[k][r] = static_cast<float>(origin[k]);
    magnitude[r] =
        static_cast<float>(std::max({std::abs(origin.x), std::abs(origin.y), std::abs(origin.z)}));
  }
  const TraversalRay traversal(packet.rays[0]);
  for (int k = 0; k < 3; ++k) {
    const bool negative = traversal.near_offset[k] >= 16;
    out->near_row[k] = (negative ? 3 : 0) + k;
    out->far_row[k] = (negative ? 0 : 3) + k;
    out->inverse[k] = _mm256_set1_ps(traversal.inverse_direction[k]);
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (int r = 0; r < packet.count; ++r) {
      if ((packet.open >> r & 1) == 0) continue;
      lo = std::min(lo, o[k][r]);
      hi = std::max(hi, o[k][r]);
    }
    out->near_origin[k] = _mm256_set1_ps(negative ? lo : hi);
    out->far_origin[k] = _mm256_set1_ps(negative ? hi : lo);
    out->o[k] = _mm256_load_ps(o[k]);
    out->d[k] = _mm256_set1_ps(static_cast<float>(direction[k]));
  }
  const double a = Dot(direction, direction);
  out->inverse_a = _mm256_set1_ps(static_cast<float>(1 / a));
  out->inverse_length = _mm256_set1_ps(static_cast<float>(1 / std::sqrt(a)));
  out->origin_magnitude = _mm256_load_ps(magnitude);
}

// The beam's slab test of the eight children of a node (lanes = children).
[[gnu::always_inline]] inline int BeamHits(const Bvh8Node& node, const BeamRays& p, __m256 t_min,
                                           __m256 t_max) {
  const auto distance = [&](int row, const __m256* origin, int k) {
    return _mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(node.bounds[row]), origin[k]), p.inverse[k]);
  };
  const __m256 x0 = distance(p.near_row[0], p.near_origin, 0);
  const __m256 x1 = distance(p.far_row[0], p.far_origin, 0);
  const __m256 y0 = distance(p.near_row[1], p.near_origin, 1);
  const __m256 y1 = distance(p.far_row[1], p.far_origin, 1);
  const __m256 z0 = distance(p.near_row[2], p.near_origin, 2);
  const __m256 z1 = distance(p.far_row[2], p.far_origin, 2);
  const __m256 entry = _mm256_max_ps(_mm256_max_ps(x0, y0), _mm256_max_ps(z0, t_min));
  const __m256 exit = _mm256_mul_ps(_mm256_min_ps(_mm256_min_ps(x1, y1), _mm256_min_ps(z1, t_max)),
                                    _mm256_set1_ps(kSlabWiden));
  return _mm256_movemask_ps(_mm256_cmp_ps(entry, exit, _CMP_LE_OS)) & ((1 << node.count) - 1);
}

// The same for the four children of a 4-wide node.
[[gnu::always_inline]] inline int BeamHits(const Bvh4Node& node, const BeamRays& p, __m256 t_min,
                                           __m256 t_max) {
  const auto distance = [&](int row, const __m256* origin, int k) {
    return _mm_mul_ps(_mm_sub_ps(_mm_load_ps(node.bounds[row]), _mm256_castps256_ps128(origin[k])),
                      _mm256_castps256_ps128(p.inverse[k]));
  };
  const __m128 x0 = distance(p.near_row[0], p.near_origin, 0);
  const __m128 x1 = distance(p.far_row[0], p.far_origin, 0);
  const __m128 y0 = distance(p.near_row[1], p.near_origin, 1);
  const __m128 y1 = distance(p.far_row[1], p.far_origin, 1);
  const __m128 z0 = distance(p.near_row[2], p.near_origin, 2);
  const __m128 z1 = distance(p.far_row[2], p.far_origin, 2);
  const __m128 entry =
      _mm_max_ps(_mm_max_ps(x0, y0), _mm_max_ps(z0, _mm256_castps256_ps128(t_min)));
  const __m128 exit =
      _mm_mul_ps(_mm_min_ps(_mm_min_ps(x1, y1), _mm_min_ps(z1, _mm256_castps256_ps128(t_max))),
                 _mm_set1_ps(kSlabWiden));
  return _mm_movemask_ps(_mm_cmple_ps(entry, exit)) & ((1 << node.count) - 1);
}

// The rays (lanes) whose own slab test passes the box of child `slot` of `parent`.
template <class Node>
[[gnu::always_inline]] inline int RaysInBox(const Node& parent, int slot, const BeamRays& p,
                                            __m256 t_min, __m256 t_max) {
  const auto distance = [&](int row, int k) {
    return _mm256_mul_ps(_mm256_sub_ps(_mm256_set1_ps(parent.bounds[row][slot]), p.o[k]),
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

// What the walk carries.
struct Walk {
  BeamRays rays;
  const SphereBlock* blocks;
  ShadowPacket* packet;
  __m256 t_min, t_max;  // RoundDown(t_min), Bound(t_max): leaf::SphereAny's

  // leaf::SphereAny for each open ray in `rays` (lanes): a ray with a candidate whose double
  // test hits is occluded.
  [[gnu::always_inline]] void Block(std::uint32_t block_index, int rays_in) {
    ShadowPacket& p = *packet;
    const SphereBlock& block = blocks[block_index];
    for (int lane = 0; lane < leaf::kBlock && rays_in != 0; ++lane) {
      if (block.radius[lane] != block.radius[lane]) continue;  // unused lanes hold NaN
      int candidates = SphereCandidates(block, lane, rays, t_min, t_max) & rays_in;
      if (candidates == 0) continue;
      const shapes::Sphere sphere = leaf::BlockSphere(block, lane);
      const std::uint32_t slot = block_index * leaf::kBlock + lane;
      for (; candidates != 0; candidates &= candidates - 1) {
        const int r = __builtin_ctz(candidates);
        if (p.skip_slots != nullptr && p.skip_slots[r] == slot) continue;
        if (shapes::Intersect(sphere, p.rays[r], p.t_min, p.t_max) == kNoHit) continue;
        rays_in &= ~(1 << r);
        p.open &= ~(1u << r);
        p.hit_block = block_index;
        p.occluded_any = true;
      }
    }
  }

  template <class Node>
  [[gnu::always_inline]] void Leaf(const Node& parent, int slot, std::uint32_t block_index) {
    const int entering =
        RaysInBox(parent, slot, rays, t_min, t_max) & static_cast<int>(packet->open);
    if (entering != 0) Block(block_index, entering);
  }
};

// Every child the beam enters: leaves tested at once, interior nodes stacked; ends when no ray
// is open.
template <class Node>
void WalkTree(const Node* nodes, Walk& walk) {
  constexpr int kWidth = sizeof(Node::child) / sizeof(std::uint32_t);
  std::uint32_t stack[(kWidth - 1) * kMaxDepth + kWidth];
  int size = 0;
  std::uint32_t current = 0;  // always an interior node
  for (;;) {
    const Node& node = nodes[current];
    for (int hits = BeamHits(node, walk.rays, walk.t_min, walk.t_max); hits != 0;
         hits &= hits - 1) {
      const int slot = __builtin_ctz(hits);
      const std::uint32_t child = node.child[slot];
      if ((child & kBvh4Leaf) == 0) {
        stack[size++] = child;
        PrefetchNode(nodes, child);
        continue;
      }
      walk.Leaf(node, slot, child & ~kBvh4Leaf);
      if (walk.packet->open == 0) return;
    }
    if (size == 0) return;
    current = stack[--size];
  }
}

template <class Node>
void AnyWith(const Node* nodes, const SphereBlock* blocks, ShadowPacket& packet) {
  packet.open &= (1u << packet.count) - 1;
  if (packet.open == 0) return;
  Walk walk;
  walk.blocks = blocks;
  walk.packet = &packet;
  walk.t_min = _mm256_set1_ps(RoundDown(packet.t_min));
  walk.t_max = _mm256_set1_ps(Bound(packet.t_max));
  Prepare(packet, &walk.rays);
  // The hint is tested as Accelerator::Occluded tests it: the block alone, no box test.
  if (packet.has_hint) walk.Block(packet.hint, static_cast<int>(packet.open));
  if (packet.open == 0) return;
  WalkTree(nodes, walk);
}

}  // namespace

bool ShadowRaysShareDirection(const Ray* rays, int count) {
  if (count < 1 || count > kLanes) return false;
  for (int r = 1; r < count; ++r)
    if (std::memcmp(&rays[r].direction, &rays[0].direction, sizeof(Vec3)) != 0) return false;
  return true;
}

void AnyPacket(const Bvh8Node* nodes, const SphereBlock* blocks, ShadowPacket& packet) {
  AnyWith(nodes, blocks, packet);
}

void AnyPacket(const Bvh4Node* nodes, const SphereBlock* blocks, ShadowPacket& packet) {
  AnyWith(nodes, blocks, packet);
}

}  // namespace lancer::accel::avx2

LANCER_TARGET_END
