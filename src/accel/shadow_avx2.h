#pragma once

// The sphere any-hit walk of a packet of shadow rays toward one light at infinity: up to eight
// rays with the same direction and t range and their own origins (the points of neighbouring
// pixels), compiled for AVX2 (shadow_avx2.cpp); call it only where DetectedSimd() is at least
// kAvx2. The packet is culled node by node as one beam (one slab test per node for all its rays),
// each leaf is tested for each ray with that ray's own slab test, float prefilter and double
// decision: a ray is occluded exactly when the single-ray any-hit walk says so.

#include <cstdint>

#include "accel/accelerator.h"
#include "accel/bvh.h"
#include "geometry/ray.h"

namespace lancer::accel::avx2 {

inline constexpr int kShadowPacketSize = 8;

// The state of a packet's any-hit walk. In: the rays (1..kShadowPacketSize, one direction:
// the same doubles), their t range, the rays to answer (`open`) and a block to test first.
// Out: `open` without the rays some sphere occludes; `hit_block`, the last block that
// occluded one (when any did). skip_slots: null, or the block slot of each ray's Leaving
// sphere (kNoSurface for none), not tested for that ray.
struct ShadowPacket {
  ShadowPacket(const Ray* rays_, int count_, double t_min_, double t_max_, unsigned open_)
      : rays(rays_), count(count_), t_min(t_min_), t_max(t_max_), open(open_) {}

  const Ray* rays;
  int count;
  double t_min, t_max;
  unsigned open;
  std::uint32_t hint = 0;
  bool has_hint = false;
  const std::uint32_t* skip_slots = nullptr;
  std::uint32_t hit_block = 0;
  bool occluded_any = false;
};

// Whether the rays can be one packet: 1..kShadowPacketSize of them, the same direction.
bool ShadowRaysShareDirection(const Ray* rays, int count);

// Walks the 8-wide or 4-wide sphere tree for the open rays of a packet whose rays share their
// direction (ShadowRaysShareDirection).
void AnyPacket(const Bvh8Node* nodes, const SphereBlock* blocks, ShadowPacket& packet);
void AnyPacket(const Bvh4Node* nodes, const SphereBlock* blocks, ShadowPacket& packet);

}  // namespace lancer::accel::avx2
