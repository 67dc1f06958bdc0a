#pragma once

// The sphere walk of a packet of up to eight rays, compiled for AVX2 (packet_avx2.cpp); call it
// only where DetectedSimd() is at least kAvx2. The packet is culled node by node as one frustum
// (one slab test per node for all its rays), each leaf is tested for each ray with that ray's own
// slab test and bound, and each candidate is decided in double as leaf::SphereClosest does: the
// hits are those of the single-ray walks.

#include <cstdint>

#include "accel/accelerator.h"
#include "accel/bvh.h"
#include "accel/sphere_packet.h"
#include "geometry/ray.h"

namespace lancer::accel::avx2 {

inline constexpr int kPacketSize = 8;

// The state of a packet's sphere walk (sphere_packet.h) of up to eight rays.
using SpherePacket = SpherePacketOf<kPacketSize>;

// Walks the 8-wide or 4-wide sphere tree for the packet. Returns false, having done nothing,
// when the rays cannot be one frustum: their float origins differ, or the signs of their
// directions along some axis (the caller then walks them one by one).
bool ClosestPacket(const Bvh8Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet);
bool ClosestPacket(const Bvh4Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet);

}  // namespace lancer::accel::avx2
