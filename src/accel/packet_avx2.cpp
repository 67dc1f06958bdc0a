// The sphere walk of a packet of rays, compiled for AVX2 as wide_avx2.cpp is (and nothing
// more: not FMA, so that no multiply-add is contracted and every float operation rounds as in
// the single-ray walks). Every header is included before the target switch, for the reason
// given in wide_avx2.cpp, but packet_walk_avx2.h (the frustum walk, shared with the triangle
// packets: functions of this file's own); only this file's own functions are AVX2.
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
#include "accel/target.h"
#include "shapes/sphere.h"

LANCER_TARGET_BEGIN("avx2")

#include "accel/packet_walk_avx2.h"
#include "accel/sphere_lanes_avx2.h"

namespace lancer::accel::avx2 {
namespace {

constexpr int kLanes = kPacketSize;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The packet's rays, lane i holding ray i (lanes past the count repeat ray 0, masked off).
struct PacketRays {
  // The frustum: every ray's float origin (they are the same) for the near and far planes,
  // each ray's reciprocal direction, rounded as TraversalRay's.
  Frustum frustum;
  // leaf::SphereRay's values of each ray.
  __m256 o[3], d[3], inverse_a, inverse_length, origin_magnitude;
  // What shapes::Intersect computes with in double: the origin, each direction and its a.
  Vec3 double_origin;
  alignas(32) double direction[3][kLanes];
  alignas(32) double a[kLanes];
};

// What Prepare computes of four rays in double, each rounded to float as TraversalRay and
// leaf::SphereRay round it (division and square root are correctly rounded on every path).
struct RayValues {
  alignas(32) float inverse[3][kLanes], o[3][kLanes], d[3][kLanes];
  alignas(32) float inverse_a[kLanes], inverse_length[kLanes], magnitude[kLanes];
  int negative[3] = {0, 0, 0};   // bit r: ray r's component is negative
  alignas(32) double a[kLanes];  // Dot(d, d)
};

[[gnu::always_inline]] inline void FourRays(const double (*origin)[kLanes],
                                            const double (*direction)[kLanes], int first,
                                            RayValues* out) {
  const __m256d sign = _mm256_set1_pd(-0.0), one = _mm256_set1_pd(1.0);
  __m256d a = _mm256_setzero_pd(), magnitude = _mm256_setzero_pd();
  for (int k = 0; k < 3; ++k) {
    const __m256d o = _mm256_load_pd(&origin[k][first]), d = _mm256_load_pd(&direction[k][first]);
    _mm_store_ps(&out->o[k][first], _mm256_cvtpd_ps(o));
    _mm_store_ps(&out->d[k][first], _mm256_cvtpd_ps(d));
    // TraversalRay's stand-in for a zero component: 1e-30 with the component's sign.
    const __m256d tiny =
        _mm256_cmp_pd(_mm256_andnot_pd(sign, d), _mm256_set1_pd(1e-30), _CMP_LT_OQ);
    const __m256d stand_in = _mm256_or_pd(_mm256_and_pd(d, sign), _mm256_set1_pd(1e-30));
    const __m256d component = _mm256_blendv_pd(d, stand_in, tiny);
    _mm_store_ps(&out->inverse[k][first], _mm256_cvtpd_ps(_mm256_div_pd(one, component)));
    out->negative[k] |=
        _mm256_movemask_pd(_mm256_cmp_pd(component, _mm256_setzero_pd(), _CMP_LT_OQ)) << first;
    // Dot(d, d) adds in this order; max |o_k| as std::max does (no NaN here).
    a = k == 0 ? _mm256_mul_pd(d, d) : _mm256_add_pd(a, _mm256_mul_pd(d, d));
    magnitude = _mm256_max_pd(magnitude, _mm256_andnot_pd(sign, o));
  }
  _mm256_store_pd(&out->a[first], a);
  _mm_store_ps(&out->inverse_a[first], _mm256_cvtpd_ps(_mm256_div_pd(one, a)));
  _mm_store_ps(&out->inverse_length[first], _mm256_cvtpd_ps(_mm256_div_pd(one, _mm256_sqrt_pd(a))));
  _mm_store_ps(&out->magnitude[first], _mm256_cvtpd_ps(magnitude));
}

// Loads what the walk needs of the rays; false when they differ in origin or in the sign of a
// direction component.
bool Prepare(const SpherePacket& packet, PacketRays* out) {
  alignas(32) double origin[3][kLanes];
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
  RayValues v;
  FourRays(origin, direction, 0, &v);
  FourRays(origin, direction, 4, &v);
  for (int k = 0; k < 3; ++k) {
    if (v.negative[k] != 0 && v.negative[k] != (1 << kLanes) - 1) return false;
    const bool negative = v.negative[k] != 0;
    Frustum& f = out->frustum;
    f.near_origin[k] = f.far_origin[k] = v.o[k][0];
    f.near_row[k] = (negative ? 3 : 0) + k;
    f.far_row[k] = (negative ? 0 : 3) + k;
    f.inverse[k] = _mm256_load_ps(v.inverse[k]);
    const float* lo = v.inverse[k];
    const float* hi = v.inverse[k] + packet.count;
    f.inverse_lo[k] = _mm256_set1_ps(*std::min_element(lo, hi));
    f.inverse_hi[k] = _mm256_set1_ps(*std::max_element(lo, hi));
    out->o[k] = _mm256_load_ps(v.o[k]);
    out->d[k] = _mm256_load_ps(v.d[k]);
  }
  out->double_origin = first.origin;
  std::memcpy(out->a, v.a, sizeof v.a);
  out->inverse_a = _mm256_load_ps(v.inverse_a);
  out->inverse_length = _mm256_load_ps(v.inverse_length);
  out->origin_magnitude = _mm256_load_ps(v.magnitude);
  return true;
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

  const Frustum& frustum() const { return rays.frustum; }

  // shapes::Intersect of the sphere in `lane` of the block for the rays in `mask`, without
  // its upper bound (Decide applies it): the same double operations in the same order, four
  // rays at a time (shapes::Intersect's early return on a negative discriminant gives the
  // same no-hit as the NaN that goes on here).
  [[gnu::always_inline]] void Distances(const SphereBlock& block, int lane, int mask,
                                        double* t) const {
    const shapes::Sphere sphere = leaf::BlockSphere(block, lane);
    const Vec3 f = rays.double_origin - sphere.center;
    const double r2 = sphere.radius * sphere.radius;
    const __m256d fx = _mm256_set1_pd(f.x), fy = _mm256_set1_pd(f.y), fz = _mm256_set1_pd(f.z);
    const __m256d r2s = _mm256_set1_pd(r2), c = _mm256_set1_pd(Dot(f, f) - r2);
    const __m256d sign = _mm256_set1_pd(-0.0), t_low = _mm256_set1_pd(packet->t_min);
    for (int first = 0; first < kLanes; first += 4) {
      if ((mask >> first & 15) == 0) continue;
      const __m256d dx = _mm256_load_pd(&rays.direction[0][first]);
      const __m256d dy = _mm256_load_pd(&rays.direction[1][first]);
      const __m256d dz = _mm256_load_pd(&rays.direction[2][first]);
      const __m256d a = _mm256_load_pd(&rays.a[first]);
      const __m256d b = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(fx, dx), _mm256_mul_pd(fy, dy)),
                                      _mm256_mul_pd(fz, dz));
      const __m256d s = _mm256_div_pd(b, a);
      const __m256d lx = _mm256_sub_pd(fx, _mm256_mul_pd(dx, s));
      const __m256d ly = _mm256_sub_pd(fy, _mm256_mul_pd(dy, s));
      const __m256d lz = _mm256_sub_pd(fz, _mm256_mul_pd(dz, s));
      const __m256d ll = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(lx, lx), _mm256_mul_pd(ly, ly)),
                                       _mm256_mul_pd(lz, lz));
      const __m256d root = _mm256_sqrt_pd(_mm256_mul_pd(a, _mm256_sub_pd(r2s, ll)));
      const __m256d signed_root =
          _mm256_or_pd(_mm256_andnot_pd(sign, root), _mm256_and_pd(sign, b));
      const __m256d q = _mm256_xor_pd(_mm256_add_pd(b, signed_root), sign);
      const __m256d t0 = _mm256_div_pd(q, a);
      const __m256d t1 = _mm256_blendv_pd(t0, _mm256_div_pd(c, q),
                                          _mm256_cmp_pd(q, _mm256_setzero_pd(), _CMP_NEQ_UQ));
      const __m256d swap = _mm256_cmp_pd(t0, t1, _CMP_GT_OQ);
      const __m256d near = _mm256_blendv_pd(t0, t1, swap), far = _mm256_blendv_pd(t1, t0, swap);
      const __m256d far_or_none =
          _mm256_blendv_pd(_mm256_set1_pd(kNoHit), far, _mm256_cmp_pd(far, t_low, _CMP_GT_OQ));
      _mm256_store_pd(&t[first],
                      _mm256_blendv_pd(far_or_none, near, _mm256_cmp_pd(near, t_low, _CMP_GT_OQ)));
    }
  }

  // leaf::SphereClosest's decision for ray r and lane `lane` of the block, given the sphere's
  // first distance t past t_min: taken below the closest so far, or at it for a lower input
  // index (what SphereClosest's bound Above(closest) and its comparisons let through).
  [[gnu::always_inline]] void Decide(std::uint32_t block_index, int lane, int r, double t) {
    SpherePacket& p = *packet;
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
    const int entering = RaysInBox(parent, slot, rays.frustum, t_min, bounds) & valid;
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
      if (candidates[lane] == 0) continue;
      alignas(32) double t[kLanes];
      Distances(block, lane, candidates[lane], t);
      for (int c = candidates[lane]; c != 0; c &= c - 1) {
        const int r = __builtin_ctz(c);
        Decide(block_index, lane, r, t[r]);
      }
    }
    bounds = _mm256_load_ps(bound);
    packet_bound = HorizontalMax(bounds);
  }
};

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

LANCER_TARGET_END
