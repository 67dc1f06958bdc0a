#pragma once

// The sphere walk of a packet of camera rays, written once for both widths: 8 rays in the lanes
// of Lanes8 (lanes_avx2.h; packet_avx2.cpp, compiled for AVX2) and 16 in those of Lanes16
// (packet_avx512.cpp, compiled for AVX-512). Include it after the target switch, after
// <immintrin.h>, <algorithm>, <cstring>, <limits>, accel/bvh.h, accel/leaf_tests.h,
// accel/rounding.h and shapes/sphere.h: its functions are compiled for that instruction set in each
// file that includes it, and sit in an unnamed namespace of avx2 (the namespace of the walks whose
// AVX instructions tests/simd/baseline_has_no_avx_test.sh allows), as packet_walk_avx2.h's do.
//
// Why the hits are the single-ray walks' hits: those walks cull with float slab tests (and a
// float prefilter per sphere) and decide each candidate in double, keeping the nearest and, of
// equal distances, the lower input index, so their answer does not depend on the order they
// meet the leaves in. Here a node is culled for the whole packet by packet_walk_avx2.h's frustum
// test, which keeps every node some ray's own test keeps. At a leaf each ray then runs its own
// slab test on the leaf's box, the same float operations as ChildEntries8 / ChildEntries with
// its own bound, and the same prefilter (lanes = rays here, the same operations lane by lane)
// and the same double decision as leaf::SphereClosest.

#include "accel/packet_walk_avx2.h"
#include "accel/sphere_lanes_avx2.h"

namespace lancer::accel::avx2 {
namespace {

// The arrays loaded as vectors are aligned to the vector's size: alignof would give baseline
// x86-64's 16 bytes, the vector types being declared before the target switch.

// The packet's rays, lane i holding ray i (lanes past the count repeat ray 0, masked off).
template <class L>
struct PacketRays {
  using Float = typename L::Float;
  static constexpr int kLanes = L::kFloats, kAlign = sizeof(Float);
  // The node test's: every ray's float origin (they are the same), the rows of the node bounds,
  // the smallest and largest reciprocal direction (its `inverse`, of 8 lanes, is unused).
  Frustum frustum;
  Float inverse[3];  // each ray's reciprocal direction, rounded as TraversalRay's
  // leaf::SphereRay's values of each ray.
  Float o[3], d[3], inverse_a, inverse_length, origin_magnitude;
  // What shapes::Intersect computes with in double: the origin, each direction and its a.
  Vec3 double_origin;
  alignas(kAlign) double direction[3][kLanes];
  alignas(kAlign) double a[kLanes];
};

// What Prepare computes of the rays in double, each rounded to float as TraversalRay and
// leaf::SphereRay round it (division and square root are correctly rounded on every path).
template <class L>
struct RayValues {
  static constexpr int kLanes = L::kFloats, kAlign = sizeof(typename L::Float);
  alignas(kAlign) float inverse[3][kLanes], o[3][kLanes], d[3][kLanes];
  alignas(kAlign) float inverse_a[kLanes], inverse_length[kLanes], magnitude[kLanes];
  int negative[3] = {0, 0, 0};       // bit r: ray r's component is negative
  alignas(kAlign) double a[kLanes];  // Dot(d, d)
};

// RayValues of the L::kDoubles rays from `first` on.
template <class L>
[[gnu::always_inline]] inline void SomeRays(const double (*origin)[L::kFloats],
                                            const double (*direction)[L::kFloats], int first,
                                            RayValues<L>* out) {
  using Double = typename L::Double;
  const Double one = L::Doubles(1.0), zero = L::Doubles(0.0), tiny = L::Doubles(1e-30);
  Double a = zero, magnitude = zero;
  for (int k = 0; k < 3; ++k) {
    const Double o = L::Load(&origin[k][first]), d = L::Load(&direction[k][first]);
    L::StoreRounded(&out->o[k][first], o);
    L::StoreRounded(&out->d[k][first], d);
    // TraversalRay's stand-in for a zero component: 1e-30 with the component's sign.
    const Double component = L::Select(L::Less(L::Abs(d), tiny), d, L::CopySign(tiny, d));
    L::StoreRounded(&out->inverse[k][first], one / component);
    out->negative[k] |= L::Bits(L::Less(component, zero)) << first;
    // Dot(d, d) adds in this order; max |o_k| as std::max does (no NaN here).
    a = k == 0 ? d * d : a + d * d;
    magnitude = L::Max(magnitude, L::Abs(o));
  }
  L::Store(&out->a[first], a);
  L::StoreRounded(&out->inverse_a[first], one / a);
  L::StoreRounded(&out->inverse_length[first], one / L::Sqrt(a));
  L::StoreRounded(&out->magnitude[first], magnitude);
}

// The frustum and the rays' float values from their RayValues; false when the rays differ in
// the sign of a direction component.
template <class L>
bool LoadRays(const RayValues<L>& v, int count, PacketRays<L>* out) {
  constexpr int kLanes = L::kFloats;
  for (int k = 0; k < 3; ++k) {
    if (v.negative[k] != 0 && v.negative[k] != (1 << kLanes) - 1) return false;
    const bool negative = v.negative[k] != 0;
    Frustum& f = out->frustum;
    f.near_origin[k] = f.far_origin[k] = v.o[k][0];
    f.near_row[k] = (negative ? 3 : 0) + k;
    f.far_row[k] = (negative ? 0 : 3) + k;
    f.inverse[k] = _mm256_setzero_ps();
    out->inverse[k] = L::Load(v.inverse[k]);
    const float* lo = v.inverse[k];
    const float* hi = v.inverse[k] + count;
    f.inverse_lo[k] = _mm256_set1_ps(*std::min_element(lo, hi));
    f.inverse_hi[k] = _mm256_set1_ps(*std::max_element(lo, hi));
    out->o[k] = L::Load(v.o[k]);
    out->d[k] = L::Load(v.d[k]);
  }
  std::memcpy(out->a, v.a, sizeof v.a);
  out->inverse_a = L::Load(v.inverse_a);
  out->inverse_length = L::Load(v.inverse_length);
  out->origin_magnitude = L::Load(v.magnitude);
  return true;
}

// Loads what the walk needs of the rays; false when they differ in origin or in the sign of a
// direction component.
template <class L>
bool Prepare(const SpherePacketOf<L::kFloats>& packet, PacketRays<L>* out) {
  constexpr int kLanes = L::kFloats;
  alignas(sizeof(typename L::Double)) double origin[3][kLanes];
  double(*direction)[kLanes] = out->direction;
  const Ray& first = packet.rays[0];
  for (int r = 0; r < kLanes; ++r) {
    const Ray& ray = packet.rays[r < packet.count ? r : 0];
    if (std::memcmp(&ray.origin, &first.origin, sizeof(Vec3)) != 0) return false;
    for (int k = 0; k < 3; ++k) {
      origin[k][r] = ray.origin[k];
      direction[k][r] = ray.direction[k];
    }
  }
  RayValues<L> v;
  for (int r = 0; r < kLanes; r += L::kDoubles) SomeRays(origin, direction, r, &v);
  out->double_origin = first.origin;
  return LoadRays(v, packet.count, out);
}

// What the walk carries: the rays, each ray's float bound (-infinity past the count) and the
// largest of them, the bound of the frustum. L: Lanes8 or Lanes16.
template <class L>
struct Walk {
  using Float = typename L::Float;
  using Double = typename L::Double;
  static constexpr int kLanes = L::kFloats;

  PacketRays<L> rays;
  const SphereBlock* blocks;
  const std::uint32_t* ids;
  SpherePacketOf<kLanes>* packet;
  __m256 t_min;      // for the node tests (8 children)
  Float rays_t_min;  // and for the rays' own tests
  unsigned valid;
  alignas(sizeof(Float)) float bound[kLanes];
  Float bounds;
  float packet_bound;

  const Frustum& frustum() const { return rays.frustum; }

  // shapes::Intersect of the sphere in `lane` of the block for the rays in `mask`, without
  // its upper bound (Decide applies it): the same double operations in the same order,
  // L::kDoubles rays at a time (shapes::Intersect's early return on a negative discriminant
  // gives the same no-hit as the NaN that goes on here).
  [[gnu::always_inline]] void Distances(const SphereBlock& block, int lane, int mask,
                                        double* t) const {
    const shapes::Sphere sphere = leaf::BlockSphere(block, lane);
    const Vec3 f = rays.double_origin - sphere.center;
    const double r2 = sphere.radius * sphere.radius;
    const Double fx = L::Doubles(f.x), fy = L::Doubles(f.y), fz = L::Doubles(f.z);
    const Double r2s = L::Doubles(r2), c = L::Doubles(Dot(f, f) - r2);
    const Double t_low = L::Doubles(packet->t_min), zero = L::Doubles(0.0);
    for (int first = 0; first < kLanes; first += L::kDoubles) {
      if ((mask >> first & ((1 << L::kDoubles) - 1)) == 0) continue;
      const Double dx = L::Load(&rays.direction[0][first]);
      const Double dy = L::Load(&rays.direction[1][first]);
      const Double dz = L::Load(&rays.direction[2][first]);
      const Double a = L::Load(&rays.a[first]);
      const Double b = fx * dx + fy * dy + fz * dz;
      const Double s = b / a;
      const Double lx = fx - dx * s, ly = fy - dy * s, lz = fz - dz * s;
      const Double ll = lx * lx + ly * ly + lz * lz;
      const Double root = L::Sqrt(a * (r2s - ll));
      const Double q = -(b + L::CopySign(root, b));
      const Double t0 = q / a;
      const Double t1 = L::Select(L::NotEqual(q, zero), t0, c / q);
      const typename L::DoubleMask swap = L::Greater(t0, t1);
      const Double near = L::Select(swap, t0, t1), far = L::Select(swap, t1, t0);
      const Double far_or_none = L::Select(L::Greater(far, t_low), L::Doubles(kNoHit), far);
      L::Store(&t[first], L::Select(L::Greater(near, t_low), far_or_none, near));
    }
  }

  // leaf::SphereClosest's decision for ray r and lane `lane` of the block, given the sphere's
  // first distance t past t_min: taken below the closest so far, or at it for a lower input
  // index (what SphereClosest's bound Above(closest) and its comparisons let through).
  [[gnu::always_inline]] void Decide(std::uint32_t block_index, int lane, int r, double t) {
    SpherePacketOf<kLanes>& p = *packet;
    const unsigned bit = 1u << r;
    const bool found = (p.found & bit) != 0;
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
    const int entering =
        RaysInBox<L>(parent, slot, rays.frustum, rays.inverse, rays_t_min, bounds) & valid;
    if (entering == 0) return;
    const SphereBlock& block = blocks[block_index];
    int candidates[leaf::kBlock];
    int any = 0;
    for (int lane = 0; lane < leaf::kBlock; ++lane) {
      // Unused lanes hold NaN.
      const bool used = block.radius[lane] == block.radius[lane];
      candidates[lane] =
          used ? SphereCandidates<L>(block, lane, rays, rays_t_min, bounds) & entering : 0;
      any |= candidates[lane];
    }
    if (any == 0) return;
    for (int lane = 0; lane < leaf::kBlock; ++lane) {
      if (candidates[lane] == 0) continue;
      alignas(sizeof(Double)) double t[kLanes];
      Distances(block, lane, candidates[lane], t);
      for (int c = candidates[lane]; c != 0; c &= c - 1) {
        const int r = __builtin_ctz(c);
        Decide(block_index, lane, r, t[r]);
      }
    }
    bounds = L::Load(bound);
    packet_bound = L::Largest(bounds);
  }
};

// The walk of the packet over the tree of `nodes`: false, having done nothing, when the rays
// cannot be one frustum. Inlined into each entry point (ClosestPacket), so that the entry points
// of packet_avx512.cpp are AVX-512 code of lancer::accel::avx512, where
// baseline_has_no_avx_test.sh looks for the AVX-512 walk.
template <class L, class Node>
[[gnu::always_inline]] inline bool ClosestWith(const Node* nodes, const SphereBlock* blocks,
                                               const std::uint32_t* ids,
                                               SpherePacketOf<L::kFloats>& packet) {
  constexpr int kLanes = L::kFloats;
  Walk<L> walk;
  if (packet.count < 1 || packet.count > kLanes || !Prepare(packet, &walk.rays)) return false;
  walk.blocks = blocks;
  walk.ids = ids;
  walk.packet = &packet;
  const float t_min = RoundDown(packet.t_min);
  walk.t_min = _mm256_set1_ps(t_min);
  walk.rays_t_min = L::Floats(t_min);
  walk.valid = (1u << packet.count) - 1;
  for (int r = 0; r < kLanes; ++r)
    walk.bound[r] =
        r < packet.count ? Bound(packet.closest[r]) : -std::numeric_limits<float>::infinity();
  walk.bounds = L::Load(walk.bound);
  walk.packet_bound = L::Largest(walk.bounds);
  WalkTree(nodes, walk);
  return true;
}

}  // namespace
}  // namespace lancer::accel::avx2
