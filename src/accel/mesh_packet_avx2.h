#pragma once

// The triangle walk of a packet of up to eight rays over a TriangleBvh's AVX2 tree (8-wide
// nodes, 8-triangle leaves), compiled for AVX2 (mesh_packet_avx2.cpp); call it only where
// DetectedSimd() is at least kAvx2. The packet is culled node by node as one frustum, as the sphere
// packets are (packet_avx2.h); at a leaf each ray that enters its box runs its own float
// prefilter and double decision, as avx2::ClosestTriangle does, so the hits are that walk's.

#include <cstdint>

#include "accel/bvh.h"
#include "accel/packet_avx2.h"
#include "accel/triangles.h"
#include "geometry/ray.h"

namespace lancer::accel::avx2 {

// The state of a packet's triangle walk. In: the rays, which of them to walk (`active`; the
// others are ignored), t_min, and for each active ray its closest distance so far (its t_max:
// a hit at exactly it is not taken). Out: for each ray whose bit of `found` is set, the closest
// triangle below that, as ClosestTriangle gives it (distance, slot block * 8 + lane,
// barycentric weights; ties to the lower triangle id).
struct TrianglePacket {
  TrianglePacket(const Ray* rays_, int count_, unsigned active_, double t_min_)
      : rays(rays_), count(count_), active(active_), t_min(t_min_) {}

  const Ray* rays;
  int count;  // 1..kPacketSize
  unsigned active;
  double t_min;
  double closest[kPacketSize] = {};
  std::uint32_t slot[kPacketSize] = {};
  double u[kPacketSize] = {}, v[kPacketSize] = {};
  unsigned found = 0;
};

// Walks the tree for the packet's active rays. Returns false, having done nothing, when they
// cannot be one frustum: their origins differ, or the signs of their directions along some
// axis (the caller then walks them one by one).
bool ClosestTrianglePacket(const Bvh8Node* nodes, const TriangleBlock8* blocks,
                           TrianglePacket& packet);

}  // namespace lancer::accel::avx2
