// The triangle walk of a packet of rays, compiled for AVX2 as wide_avx2.cpp is (and nothing
// more: not FMA, so that no multiply-add is contracted and every float operation rounds as in
// the single-ray walks). Every header is included before the target switch, for the reason
// given in wide_avx2.cpp, but the two whose functions this file compiles as its own:
// packet_walk_avx2.h (the frustum walk of the sphere packets) and triangle_leaf_avx2.h (the
// single-ray walk's 8-wide prefilter).
//
// Why the hits are avx2::ClosestTriangle's: that walk culls with float slab tests measured from
// SlabOrigins, tests each leaf it reaches with the 8-wide float prefilter (unbounded above)
// and decides each candidate in double, keeping the nearest and, of equal distances, the lower
// triangle id, so its answer does not depend on the order it meets the leaves in. Here the
// frustum's planes are measured from the same SlabOrigins (they depend only on the origin,
// which the rays share, and on the signs of the directions, which they share too), every ray
// that enters a leaf's box by its own slab test (its own reciprocal direction and bound) runs
// TriangleCandidates8 itself, the same function the single-ray walk runs, and decides its
// candidates with the same limits and tie rule.
#include "accel/mesh_packet_avx2.h"

#include <immintrin.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#include "accel/bvh.h"
#include "accel/leaf_tests.h"
#include "accel/rounding.h"
#include "accel/target.h"
#include "accel/triangles.h"

LANCER_TARGET_BEGIN("avx2")

#include "accel/packet_walk_avx2.h"
#include "accel/triangle_leaf_avx2.h"

namespace lancer::accel::avx2 {
namespace {

constexpr int kLanes = kPacketSize;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// What the walk carries: the frustum, each ray's prefilter ray, each ray's float bound
// (-infinity for the rays not walked) and the largest of them, the bound of the frustum.
struct TriangleWalk {
  Frustum rays;
  TriangleRay8 block_ray[kLanes];
  const TriangleBlock8* blocks;
  TrianglePacket* packet;
  __m256 t_min;
  float t_min_float;
  unsigned valid;
  alignas(32) float bound[kLanes];
  __m256 bounds;
  float packet_bound;

  const Frustum& frustum() const { return rays; }

  // TriangleClosest8 (wide_avx2.cpp) for ray r and the block (prepared for the rays' shared
  // float origin): the same prefilter, the same double test of each lane it passes, with the
  // same limit, the same tie rule.
  [[gnu::always_inline]] void Test(std::uint32_t block_index, const TriangleBlock8& block,
                                   const BlockOrigin8& prepared, int r) {
    TrianglePacket& p = *packet;
    const unsigned bit = 1u << r;
    int lanes = TriangleCandidates8(prepared, block_ray[r].d, t_min_float, kInfinity);
    while (lanes != 0) {
      const int lane = __builtin_ctz(lanes);
      lanes &= lanes - 1;
      const bool found = (p.found & bit) != 0;
      double lane_u = 0, lane_v = 0;
      const double limit = found ? leaf::Above(p.closest[r]) : p.closest[r];
      const double t =
          leaf::TriangleLaneHit(block, lane, p.rays[r], p.t_min, limit, &lane_u, &lane_v);
      if (t < p.closest[r] || (found && t == p.closest[r] &&
                               block.id[lane] < blocks[p.slot[r] / 8].id[p.slot[r] % 8])) {
        p.closest[r] = t;
        p.slot[r] = block_index * 8 + lane;
        p.u[r] = lane_u;
        p.v[r] = lane_v;
        p.found |= bit;
        bound[r] = Bound(t);
      }
    }
  }

  // Tests the block of the leaf child `slot` of `parent` for each ray that enters its box.
  template <class Node>
  [[gnu::always_inline]] void Leaf(const Node& parent, int slot, std::uint32_t block_index) {
    const int entering = RaysInBox(parent, slot, rays, t_min, bounds) & valid;
    if (entering == 0) return;
    const TriangleBlock8& block = blocks[block_index];
    // What the prefilter computes of the block and the shared origin: once for the rays.
    BlockOrigin8 prepared;
    PrepareBlock8(block, block_ray[0].o, &prepared);
    for (int c = entering; c != 0; c &= c - 1) Test(block_index, block, prepared, __builtin_ctz(c));
    bounds = _mm256_load_ps(bound);
    packet_bound = HorizontalMax(bounds);
  }
};

// Loads what the walk needs of the active rays; false when they differ in origin or in the
// sign of a direction component. The lanes of the other rays repeat the first active ray's
// values (masked off by `valid`).
bool Prepare(const TrianglePacket& packet, TriangleWalk* walk) {
  const int first = __builtin_ctz(packet.active);
  const Ray& lead = packet.rays[first];
  alignas(32) float inverse[3][kLanes];
  bool negative[3] = {false, false, false};
  for (int r = 0; r < kLanes; ++r) {
    const bool active = r < packet.count && (packet.active >> r & 1) != 0;
    const Ray& ray = active ? packet.rays[r] : lead;
    if (std::memcmp(&ray.origin, &lead.origin, sizeof(Vec3)) != 0) return false;
    const TraversalRay traversal(ray);
    for (int k = 0; k < 3; ++k) {
      const bool ray_negative = traversal.near_offset[k] >= 16;
      if (r == 0) negative[k] = ray_negative;
      if (ray_negative != negative[k]) return false;
      inverse[k][r] = traversal.inverse_direction[k];
    }
    walk->block_ray[r] = TriangleRay8(ray);
  }
  Frustum& f = walk->rays;
  for (int k = 0; k < 3; ++k) {
    SlabOrigins(lead.origin[k], negative[k], &f.near_origin[k], &f.far_origin[k]);
    f.near_row[k] = (negative[k] ? 3 : 0) + k;
    f.far_row[k] = (negative[k] ? 0 : 3) + k;
    f.inverse[k] = _mm256_load_ps(inverse[k]);
    f.inverse_lo[k] = _mm256_set1_ps(*std::min_element(inverse[k], inverse[k] + kLanes));
    f.inverse_hi[k] = _mm256_set1_ps(*std::max_element(inverse[k], inverse[k] + kLanes));
  }
  return true;
}

}  // namespace

bool ClosestTrianglePacket(const Bvh8Node* nodes, const TriangleBlock8* blocks,
                           TrianglePacket& packet) {
  if (packet.count < 1 || packet.count > kLanes) return false;
  const unsigned valid = packet.active & ((1u << packet.count) - 1);
  if (valid == 0) return true;
  packet.active = valid;
  TriangleWalk walk;
  if (!Prepare(packet, &walk)) return false;
  walk.blocks = blocks;
  walk.packet = &packet;
  walk.t_min_float = RoundDown(packet.t_min);
  walk.t_min = _mm256_set1_ps(walk.t_min_float);
  walk.valid = valid;
  for (int r = 0; r < kLanes; ++r)
    walk.bound[r] = (valid >> r & 1) != 0 ? Bound(packet.closest[r]) : -kInfinity;
  walk.bounds = _mm256_load_ps(walk.bound);
  walk.packet_bound = HorizontalMax(walk.bounds);
  WalkTree(nodes, walk);
  return true;
}

}  // namespace lancer::accel::avx2

LANCER_TARGET_END
