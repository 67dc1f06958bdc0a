#pragma once

// The sphere walk of a packet of up to eight rays, compiled for AVX2 (packet_avx2.cpp); call it
// only where DetectedSimd() is at least kAvx2. The packet is culled node by node as one frustum
// (one slab test per node for all its rays), each leaf is tested for each ray with that ray's own
// slab test and bound, and each candidate is decided in double as leaf::SphereClosest does: the
// hits are those of the single-ray walks.

#include <cstdint>

#include "accel/accelerator.h"
#include "accel/bvh.h"
#include "geometry/ray.h"

namespace lancer::accel::avx2 {

inline constexpr int kPacketSize = 8;

// The state of a packet's sphere walk. In: the rays, t_min, and for each ray its closest
// distance so far (its t_max: a hit at exactly it is not taken). Out: for each ray whose bit
// of `found` is set, the closest sphere below that, as leaf::SphereClosest gives it (its
// distance and slot, block * 4 + lane; ties to the lower input index).
struct SpherePacket {
  SpherePacket(const Ray* rays_, int count_, double t_min_)
      : rays(rays_), count(count_), t_min(t_min_) {}

  const Ray* rays;
  int count;  // 1..kPacketSize
  double t_min;
  double closest[kPacketSize] = {};
  std::uint32_t slot[kPacketSize] = {};
  unsigned found = 0;
};

// Walks the 8-wide or 4-wide sphere tree for the packet. Returns false, having done nothing,
// when the rays cannot be one frustum: their float origins differ, or the signs of their
// directions along some axis (the caller then walks them one by one).
bool ClosestPacket(const Bvh8Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet);
bool ClosestPacket(const Bvh4Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet);

}  // namespace lancer::accel::avx2
