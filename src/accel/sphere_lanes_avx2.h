#pragma once

// The float prefilter of the sphere leaves for a packet's rays at once (lanes = rays), shared by
// the camera-ray packets (packet_spheres_avx2.h: 8 and 16 rays) and the shadow-ray packets
// (shadow_avx2.cpp). Include it after the AVX2 (or AVX-512) target switch, after <immintrin.h>
// and accel/accelerator.h: its functions are compiled for that instruction set in each file that
// includes it, and sit in an unnamed namespace so that no copy of them is shared with a file
// compiled for another.

#include "accel/lanes_avx2.h"

namespace lancer::accel::avx2 {
namespace {

// leaf::SphereCandidates for one sphere of the block and the rays in the lanes of L (Lanes8,
// lanes_avx2.h, or Lanes16): the same float operations in the same order, so each lane is that
// ray's answer. Rays: leaf::SphereRay's values of each ray, lane by lane (members o[3], d[3],
// inverse_a, inverse_length, origin_magnitude, each an L::Float).
template <class L = Lanes8, class Rays>
[[gnu::always_inline]] inline int SphereCandidates(const SphereBlock& block, int lane,
                                                   const Rays& ray, typename L::Float t_min,
                                                   typename L::Float t_max) {
  using Float = typename L::Float;
  const Float x = L::Floats(block.x[lane]), y = L::Floats(block.y[lane]);
  const Float z = L::Floats(block.z[lane]), r = L::Floats(block.radius[lane]);
  const Float fx = ray.o[0] - x, fy = ray.o[1] - y, fz = ray.o[2] - z;
  const Float b = fx * ray.d[0] + fy * ray.d[1] + fz * ray.d[2];
  const Float s = b * ray.inverse_a;
  const Float lx = fx - ray.d[0] * s, ly = fy - ray.d[1] * s, lz = fz - ray.d[2] * s;
  const Float ll = lx * lx + ly * ly + lz * lz;
  const Float centre_magnitude = L::Max(L::Max(L::Abs(x), L::Abs(y)), L::Abs(z));
  const Float widen =
      r * L::Floats(1e-4f) + (ray.origin_magnitude + centre_magnitude) * L::Floats(1e-5f);
  const Float wide_r = r + widen;
  const Float discriminant = wide_r * wide_r - ll;
  const Float zero = L::Floats(0.0f);
  const int meets = L::AtLeast(discriminant, zero);
  if (meets == 0) return 0;
  const Float half_chord = L::Sqrt(L::Max(discriminant, zero) * ray.inverse_a);
  const Float slack = widen * ray.inverse_length + L::Abs(s) * L::Floats(1e-5f);
  const Float t_centre = zero - s;
  const Float t_near = t_centre - half_chord - slack;
  const Float t_far = t_centre + half_chord + slack;
  return meets & L::AtLeast(t_far, t_min) & L::AtMost(t_near, t_max);
}

}  // namespace
}  // namespace lancer::accel::avx2
