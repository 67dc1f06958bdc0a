// The sphere walk of a packet of up to sixteen rays (packet_spheres_avx2.h, which says why its
// hits are the single-ray walks'), compiled for AVX-512 F/BW/DQ/VL: the walk of packet_avx2.cpp
// in the lanes of Lanes16 below, its leaf prefilter sixteen rays at once in 512-bit registers and
// its double decision eight at once. Every header is included before the target switch, for the
// reason given in wide_avx2.cpp, but packet_spheres_avx2.h and those it includes (the frustum
// walk of the 8-ray packets among them, its node test, stack and order written once), compiled
// here for AVX-512 as functions of this file's own; only this file's own functions are AVX-512.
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

#include "accel/packet_spheres_avx2.h"

namespace lancer::accel::avx512 {
namespace {

// The lanes of the 16-ray packets (one ray a lane): sixteen floats in an __m512, eight doubles
// in an __m512d, with the operations of lanes_avx2.h's Lanes8, the same instruction for each.
struct Lanes16 {
  using Float = __m512;
  using Double = __m512d;       // half the rays
  using DoubleMask = __mmask8;  // a comparison's lanes, a bit each
  static constexpr int kFloats = 16, kDoubles = 8;

  // Floats: comparisons give the mask of the lanes that hold (ordered, signalling).
  [[gnu::always_inline]] static Float Floats(float x) { return _mm512_set1_ps(x); }
  [[gnu::always_inline]] static Float Load(const float* p) { return _mm512_load_ps(p); }
  [[gnu::always_inline]] static Float Min(Float a, Float b) { return _mm512_min_ps(a, b); }
  [[gnu::always_inline]] static Float Max(Float a, Float b) { return _mm512_max_ps(a, b); }
  [[gnu::always_inline]] static Float Sqrt(Float a) { return _mm512_sqrt_ps(a); }
  [[gnu::always_inline]] static Float Abs(Float a) {
    return _mm512_andnot_ps(_mm512_set1_ps(-0.0f), a);
  }
  [[gnu::always_inline]] static int AtLeast(Float a, Float b) {
    return _mm512_cmp_ps_mask(a, b, _CMP_GE_OS);
  }
  [[gnu::always_inline]] static int AtMost(Float a, Float b) {
    return _mm512_cmp_ps_mask(a, b, _CMP_LE_OS);
  }
  // The largest lane (no NaN here: bounds are rounded distances or -infinity).
  [[gnu::always_inline]] static float Largest(Float v) {
    return avx2::HorizontalMax(
        _mm256_max_ps(_mm512_castps512_ps256(v), _mm512_extractf32x8_ps(v, 1)));
  }

  // Doubles: comparisons are quiet, as C++'s <, > and != are.
  [[gnu::always_inline]] static Double Doubles(double x) { return _mm512_set1_pd(x); }
  [[gnu::always_inline]] static Double Load(const double* p) { return _mm512_load_pd(p); }
  [[gnu::always_inline]] static void Store(double* p, Double v) { _mm512_store_pd(p, v); }
  // Each lane rounded to float, into kDoubles floats at p.
  [[gnu::always_inline]] static void StoreRounded(float* p, Double v) {
    _mm256_store_ps(p, _mm512_cvtpd_ps(v));
  }
  [[gnu::always_inline]] static Double Max(Double a, Double b) { return _mm512_max_pd(a, b); }
  [[gnu::always_inline]] static Double Sqrt(Double a) { return _mm512_sqrt_pd(a); }
  [[gnu::always_inline]] static Double Abs(Double a) {
    return _mm512_andnot_pd(_mm512_set1_pd(-0.0), a);
  }
  // |magnitude| with the sign of `sign`.
  [[gnu::always_inline]] static Double CopySign(Double magnitude, Double sign) {
    const __m512d bit = _mm512_set1_pd(-0.0);
    return _mm512_or_pd(_mm512_andnot_pd(bit, magnitude), _mm512_and_pd(bit, sign));
  }
  [[gnu::always_inline]] static DoubleMask Less(Double a, Double b) {
    return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ);
  }
  [[gnu::always_inline]] static DoubleMask Greater(Double a, Double b) {
    return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ);
  }
  [[gnu::always_inline]] static DoubleMask NotEqual(Double a, Double b) {
    return _mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ);
  }
  [[gnu::always_inline]] static int Bits(DoubleMask m) { return m; }
  // Lane by lane, if_true where the mask holds, else if_false.
  [[gnu::always_inline]] static Double Select(DoubleMask m, Double if_false, Double if_true) {
    return _mm512_mask_blend_pd(m, if_false, if_true);
  }
};

static_assert(Lanes16::kFloats == kPacketSize);

}  // namespace

bool ClosestPacket(const Bvh8Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet) {
  return avx2::ClosestWith<Lanes16>(nodes, blocks, ids, packet);
}

bool ClosestPacket(const Bvh4Node* nodes, const SphereBlock* blocks, const std::uint32_t* ids,
                   SpherePacket& packet) {
  return avx2::ClosestWith<Lanes16>(nodes, blocks, ids, packet);
}

}  // namespace lancer::accel::avx512

LANCER_TARGET_END
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
