#pragma once

// The state of a packet's sphere walk, one type for each packet width: avx2::SpherePacket (8
// rays, packet_avx2.h) and avx512::SpherePacket (16 rays, packet_avx512.h).

#include <cstdint>

#include "geometry/ray.h"

namespace lancer::accel {

// In: the rays, t_min, and for each ray its closest distance so far (its t_max: a hit at exactly
// it is not taken). Out: for each ray whose bit of `found` is set, the closest sphere below that,
// as leaf::SphereClosest gives it (its distance and slot, block * 4 + lane; ties to the lower
// input index).
template <int kSize>
struct SpherePacketOf {
  SpherePacketOf(const Ray* rays_, int count_, double t_min_)
      : rays(rays_), count(count_), t_min(t_min_) {}

  const Ray* rays;
  int count;  // 1..kSize
  double t_min;
  double closest[kSize] = {};
  std::uint32_t slot[kSize] = {};
  unsigned found = 0;
};

}  // namespace lancer::accel
