// The sphere walk of a packet of up to sixteen rays, compiled for AVX-512 F/BW/DQ/VL: the walk
// of packet_avx2.cpp (whose comment says why its hits are the single-ray walks'), its leaf
// prefilter sixteen rays at once in 512-bit registers and its double decision eight at once.
// Every header is included before the target switch, for the reason given in wide_avx2.cpp,
// but packet_walk_avx2.h: the frustum walk of the 8-ray packets (its node test, stack and order,
// written once), compiled here for AVX-512 as a function of this file's own; only this file's
// own functions are AVX-512.
//
// AVX-512 brings FMA with it, and GCC and clang would fuse a multiply and an add into one
// rounding: this file is compiled with -ffp-contract=off (CMakeLists.txt), so that every float
// and double operation rounds as in the single-ray walks (tests/simd/baseline_has_no_avx_test.sh
// fails on any fused multiply-add in the binary).
#include "accel/packet_avx512.h"

// GCC 12 warns that the undefined vectors its AVX-512 intrinsics start from (_mm512_undefined_pd
// and the like, initialised from themselves on purpose) may be used uninitialised (GCC bug
// 105593): not for this file's code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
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

LANCER_TARGET_BEGIN("avx512f,avx512bw,avx512dq,avx512vl")

#include "accel/packet_walk_avx2.h"

namespace lancer::accel::avx512 {
namespace {

using avx2::Frustum;
constexpr int kLanes = kPacketSize;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The packet's rays, lane i holding ray i (lanes past the count repeat ray 0, masked off).
struct PacketRays {
  // The node test's (its `inverse`, of 8 lanes, unused here): every ray's float origin (they
  // are the same), the rows of the node bounds, the smallest and largest reciprocal direction.
  Frustum frustum;
  __m512 inverse[3];  // each ray's reciprocal direction, rounded as TraversalRay's
  // leaf::SphereRay's values of each ray.
  __m512 o[3], d[3], inverse_a, inverse_length, origin_magnitude;
  // What shapes::Intersect computes with in double: the origin, each direction and its a.
  Vec3 double_origin;
  alignas(64) double direction[3][kLanes];
  alignas(64) double a[kLanes];
};

// What Prepare computes of eight rays in double, each rounded to float as TraversalRay and
// leaf::SphereRay round it (division and square root are correctly rounded on every path).
struct RayValues {
  alignas(64) float inverse[3][kLanes], o[3][kLanes], d[3][kLanes];
  alignas(64) float inverse_a[kLanes], inverse_length[kLanes], magnitude[kLanes];
  int negative[3] = {0, 0, 0};   // bit r: ray r's component is negative
  alignas(64) double a[kLanes];  // Dot(d, d)
};

[[gnu::always_inline]] inline __m512d Abs(__m512d v) {
  return _mm512_andnot_pd(_mm512_set1_pd(-0.0), v);
}

[[gnu::always_inline]] inline void EightRays(const double (*origin)[kLanes],
                                             const double (*direction)[kLanes], int first,
                                             RayValues* out) {
  const __m512d sign = _mm512_set1_pd(-0.0), one = _mm512_set1_pd(1.0);
  __m512d a = _mm512_setzero_pd(), magnitude = _mm512_setzero_pd();
  for (int k = 0; k < 3; ++k) {
    const __m512d o = _mm512_load_pd(&origin[k][first]), d = _mm512_load_pd(&direction[k][first]);
    _mm256_store_ps(&out->o[k][first], _mm512_cvtpd_ps(o));
    _mm256_store_ps(&out->d[k][first], _mm512_cvtpd_ps(d));
    // TraversalRay's stand-in for a zero component: 1e-30 with the component's sign.
    const __mmask8 tiny = _mm512_cmp_pd_mask(Abs(d), _mm512_set1_pd(1e-30), _CMP_LT_OQ);
    const __m512d stand_in = _mm512_or_pd(_mm512_and_pd(d, sign), _mm512_set1_pd(1e-30));
    const __m512d component = _mm512_mask_blend_pd(tiny, d, stand_in);
    _mm256_store_ps(&out->inverse[k][first], _mm512_cvtpd_ps(_mm512_div_pd(one, component)));
    out->negative[k] |= _mm512_cmp_pd_mask(component, _mm512_setzero_pd(), _CMP_LT_OQ) << first;
    // Dot(d, d) adds in this order; max |o_k| as std::max does (no NaN here).
    a = k == 0 ? _mm512_mul_pd(d, d) : _mm512_add_pd(a, _mm512_mul_pd(d, d));
    magnitude = _mm512_max_pd(magnitude, Abs(o));
  }
  _mm512_store_pd(&out->a[first], a);
  _mm256_store_ps(&out->inverse_a[first], _mm512_cvtpd_ps(_mm512_div_pd(one, a)));
  _mm256_store_ps(&out->inverse_length[first],
                  _mm512_cvtpd_ps(_mm512_div_pd(one, _mm512_sqrt_pd(a))));
  _mm256_store_ps(&out->magnitude[first], _mm512_cvtpd_ps(magnitude));
}

// Loads what the walk needs of the rays; false when they differ in origin or in the sign of a
// direction component.
bool Prepare(const SpherePacket& packet, PacketRays* out) {
  alignas(64) double origin[3][kLanes];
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
  EightRays(origin, direction, 0, &v);
  EightRays(origin, direction, 8, &v);
  for (int k = 0; k < 3; ++k) {
    if (v.negative[k] != 0 && v.negative[k] != (1 << kLanes) - 1) return false;
    const bool negative = v.negative[k] != 0;
    Frustum& f = out->frustum;
    f.near_origin[k] = f.far_origin[k] = v.o[k][0];
    f.near_row[k] = (negative ? 3 : 0) + k;
    f.far_row[k] = (negative ? 0 : 3) + k;
    f.inverse[k] = _mm256_setzero_ps();
    out->inverse[k] = _mm512_load_ps(v.inverse[k]);
    const float* lo = v.inverse[k];
    const float* hi = v.inverse[k] + packet.count;
    f.inverse_lo[k] = _mm256_set1_ps(*std::min_element(lo, hi));
    f.inverse_hi[k] = _mm256_set1_ps(*std::max_element(lo, hi));
    out->o[k] = _mm512_load_ps(v.o[k]);
    out->d[k] = _mm512_load_ps(v.d[k]);
  }
  out->double_origin = first.origin;
  std::memcpy(out->a, v.a, sizeof v.a);
  out->inverse_a = _mm512_load_ps(v.inverse_a);
  out->inverse_length = _mm512_load_ps(v.inverse_length);
  out->origin_magnitude = _mm512_load_ps(v.magnitude);
  return true;
}

// The rays (lanes) whose own slab test passes the box of child `slot` of `parent` with their
// own bounds: ChildEntries8's and ChildEntries's float operations, lane by lane.
template <class Node>
[[gnu::always_inline]] inline unsigned RaysInBox(const Node& parent, int slot, const PacketRays& p,
                                                 __m512 t_min, __m512 t_max) {
  const Frustum& f = p.frustum;
  const auto distance = [&](int row, int k) {
    return _mm512_mul_ps(
        _mm512_sub_ps(_mm512_set1_ps(parent.bounds[row][slot]), _mm512_set1_ps(f.near_origin[k])),
        p.inverse[k]);
  };
  const __m512 x0 = distance(f.near_row[0], 0), x1 = distance(f.far_row[0], 0);
  const __m512 y0 = distance(f.near_row[1], 1), y1 = distance(f.far_row[1], 1);
  const __m512 z0 = distance(f.near_row[2], 2), z1 = distance(f.far_row[2], 2);
  const __m512 entry = _mm512_max_ps(_mm512_max_ps(x0, y0), _mm512_max_ps(z0, t_min));
  const __m512 exit = _mm512_mul_ps(_mm512_min_ps(_mm512_min_ps(x1, y1), _mm512_min_ps(z1, t_max)),
                                    _mm512_set1_ps(kSlabWiden));
  return _mm512_cmp_ps_mask(entry, exit, _CMP_LE_OS);
}

[[gnu::always_inline]] inline __m512 Abs(__m512 v) {
  return _mm512_andnot_ps(_mm512_set1_ps(-0.0f), v);
}

// leaf::SphereCandidates for one sphere of the block and the packet's rays (lanes = rays):
// the same float operations in the same order, so each lane is that ray's answer.
[[gnu::always_inline]] inline unsigned SphereCandidates(const SphereBlock& block, int lane,
                                                        const PacketRays& ray, __m512 t_min,
                                                        __m512 t_max) {
  const __m512 x = _mm512_set1_ps(block.x[lane]), y = _mm512_set1_ps(block.y[lane]);
  const __m512 z = _mm512_set1_ps(block.z[lane]), r = _mm512_set1_ps(block.radius[lane]);
  const __m512 fx = _mm512_sub_ps(ray.o[0], x), fy = _mm512_sub_ps(ray.o[1], y);
  const __m512 fz = _mm512_sub_ps(ray.o[2], z);
  const __m512 b =
      _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(fx, ray.d[0]), _mm512_mul_ps(fy, ray.d[1])),
                    _mm512_mul_ps(fz, ray.d[2]));
  const __m512 s = _mm512_mul_ps(b, ray.inverse_a);
  const __m512 lx = _mm512_sub_ps(fx, _mm512_mul_ps(ray.d[0], s));
  const __m512 ly = _mm512_sub_ps(fy, _mm512_mul_ps(ray.d[1], s));
  const __m512 lz = _mm512_sub_ps(fz, _mm512_mul_ps(ray.d[2], s));
  const __m512 ll = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(lx, lx), _mm512_mul_ps(ly, ly)),
                                  _mm512_mul_ps(lz, lz));
  const __m512 centre_magnitude = _mm512_max_ps(_mm512_max_ps(Abs(x), Abs(y)), Abs(z));
  const __m512 widen = _mm512_add_ps(
      _mm512_mul_ps(r, _mm512_set1_ps(1e-4f)),
      _mm512_mul_ps(_mm512_add_ps(ray.origin_magnitude, centre_magnitude), _mm512_set1_ps(1e-5f)));
  const __m512 wide_r = _mm512_add_ps(r, widen);
  const __m512 discriminant = _mm512_sub_ps(_mm512_mul_ps(wide_r, wide_r), ll);
  const __m512 zero = _mm512_setzero_ps();
  const __mmask16 meets = _mm512_cmp_ps_mask(discriminant, zero, _CMP_GE_OS);
  if (meets == 0) return 0;
  const __m512 half_chord =
      _mm512_sqrt_ps(_mm512_mul_ps(_mm512_max_ps(discriminant, zero), ray.inverse_a));
  const __m512 slack = _mm512_add_ps(_mm512_mul_ps(widen, ray.inverse_length),
                                     _mm512_mul_ps(Abs(s), _mm512_set1_ps(1e-5f)));
  const __m512 t_centre = _mm512_sub_ps(zero, s);
  const __m512 t_near = _mm512_sub_ps(_mm512_sub_ps(t_centre, half_chord), slack);
  const __m512 t_far = _mm512_add_ps(_mm512_add_ps(t_centre, half_chord), slack);
  return _mm512_mask_cmp_ps_mask(_mm512_mask_cmp_ps_mask(meets, t_far, t_min, _CMP_GE_OS), t_near,
                                 t_max, _CMP_LE_OS);
}

// The largest lane (no NaN here: bounds are rounded distances or -infinity).
[[gnu::always_inline]] inline float HorizontalMax(__m512 v) {
  __m256 m = _mm256_max_ps(_mm512_castps512_ps256(v), _mm512_extractf32x8_ps(v, 1));
  __m128 q = _mm_max_ps(_mm256_castps256_ps128(m), _mm256_extractf128_ps(m, 1));
  q = _mm_max_ps(q, _mm_movehl_ps(q, q));
  q = _mm_max_ss(q, _mm_shuffle_ps(q, q, 1));
  return _mm_cvtss_f32(q);
}

// What the walk carries: the rays, each ray's float bound (-infinity past the count) and the
// largest of them, the bound of the frustum.
struct Walk {
  PacketRays rays;
  const SphereBlock* blocks;
  const std::uint32_t* ids;
  SpherePacket* packet;
  __m256 t_min;       // for the node tests (8 children)
  __m512 rays_t_min;  // and for the rays' own tests (16 rays)
  unsigned valid;
  alignas(64) float bound[kLanes];
  __m512 bounds;
  float packet_bound;

  const Frustum& frustum() const { return rays.frustum; }

  // shapes::Intersect of the sphere in `lane` of the block for the rays in `mask`, without
  // its upper bound (Decide applies it): packet_avx2.cpp's double operations, eight rays at a
  // time.
  [[gnu::always_inline]] void Distances(const SphereBlock& block, int lane, unsigned mask,
                                        double* t) const {
    const shapes::Sphere sphere = leaf::BlockSphere(block, lane);
    const Vec3 f = rays.double_origin - sphere.center;
    const double r2 = sphere.radius * sphere.radius;
    const __m512d fx = _mm512_set1_pd(f.x), fy = _mm512_set1_pd(f.y), fz = _mm512_set1_pd(f.z);
    const __m512d r2s = _mm512_set1_pd(r2), c = _mm512_set1_pd(Dot(f, f) - r2);
    const __m512d sign = _mm512_set1_pd(-0.0), t_low = _mm512_set1_pd(packet->t_min);
    const __m512d zero = _mm512_setzero_pd(), none = _mm512_set1_pd(kNoHit);
    for (int first = 0; first < kLanes; first += 8) {
      if ((mask >> first & 0xff) == 0) continue;
      const __m512d dx = _mm512_load_pd(&rays.direction[0][first]);
      const __m512d dy = _mm512_load_pd(&rays.direction[1][first]);
      const __m512d dz = _mm512_load_pd(&rays.direction[2][first]);
      const __m512d a = _mm512_load_pd(&rays.a[first]);
      const __m512d b = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(fx, dx), _mm512_mul_pd(fy, dy)),
                                      _mm512_mul_pd(fz, dz));
      const __m512d s = _mm512_div_pd(b, a);
      const __m512d lx = _mm512_sub_pd(fx, _mm512_mul_pd(dx, s));
      const __m512d ly = _mm512_sub_pd(fy, _mm512_mul_pd(dy, s));
      const __m512d lz = _mm512_sub_pd(fz, _mm512_mul_pd(dz, s));
      const __m512d ll = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(lx, lx), _mm512_mul_pd(ly, ly)),
                                       _mm512_mul_pd(lz, lz));
      const __m512d root = _mm512_sqrt_pd(_mm512_mul_pd(a, _mm512_sub_pd(r2s, ll)));
      const __m512d signed_root = _mm512_or_pd(Abs(root), _mm512_and_pd(sign, b));
      const __m512d q = _mm512_xor_pd(_mm512_add_pd(b, signed_root), sign);
      const __m512d t0 = _mm512_div_pd(q, a);
      const __m512d t1 =
          _mm512_mask_blend_pd(_mm512_cmp_pd_mask(q, zero, _CMP_NEQ_UQ), t0, _mm512_div_pd(c, q));
      const __mmask8 swap = _mm512_cmp_pd_mask(t0, t1, _CMP_GT_OQ);
      const __m512d near = _mm512_mask_blend_pd(swap, t0, t1);
      const __m512d far = _mm512_mask_blend_pd(swap, t1, t0);
      const __m512d far_or_none =
          _mm512_mask_blend_pd(_mm512_cmp_pd_mask(far, t_low, _CMP_GT_OQ), none, far);
      _mm512_store_pd(&t[first], _mm512_mask_blend_pd(_mm512_cmp_pd_mask(near, t_low, _CMP_GT_OQ),
                                                      far_or_none, near));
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
    const unsigned entering = RaysInBox(parent, slot, rays, rays_t_min, bounds) & valid;
    if (entering == 0) return;
    const SphereBlock& block = blocks[block_index];
    unsigned candidates[leaf::kBlock];
    unsigned any = 0;
    for (int lane = 0; lane < leaf::kBlock; ++lane) {
      // Unused lanes hold NaN.
      const bool used = block.radius[lane] == block.radius[lane];
      candidates[lane] =
          used ? SphereCandidates(block, lane, rays, rays_t_min, bounds) & entering : 0;
      any |= candidates[lane];
    }
    if (any == 0) return;
    for (int lane = 0; lane < leaf::kBlock; ++lane) {
      if (candidates[lane] == 0) continue;
      alignas(64) double t[kLanes];
      Distances(block, lane, candidates[lane], t);
      for (unsigned c = candidates[lane]; c != 0; c &= c - 1) {
        const int r = __builtin_ctz(c);
        Decide(block_index, lane, r, t[r]);
      }
    }
    bounds = _mm512_load_ps(bound);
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
  const float t_min = RoundDown(packet.t_min);
  walk.t_min = _mm256_set1_ps(t_min);
  walk.rays_t_min = _mm512_set1_ps(t_min);
  walk.valid = (1u << packet.count) - 1;
  for (int r = 0; r < kLanes; ++r)
    walk.bound[r] = r < packet.count ? Bound(packet.closest[r]) : -kInfinity;
  walk.bounds = _mm512_load_ps(walk.bound);
  walk.packet_bound = HorizontalMax(walk.bounds);
  avx2::WalkTree(nodes, walk);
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

}  // namespace lancer::accel::avx512

LANCER_TARGET_END
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
