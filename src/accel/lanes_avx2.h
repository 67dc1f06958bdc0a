#pragma once

// The lanes of the AVX2 packet walks (one ray a lane): eight floats in an __m256, four doubles in
// an __m256d. What the packet walks write once for any width (sphere_lanes_avx2.h,
// packet_walk_avx2.h's RaysInBox, packet_spheres_avx2.h) take a type like this one as L (the
// other is packet_avx512.cpp's Lanes16) and call through it what is not +, -, * or /: those they
// write on the vectors themselves, GCC's and clang's vector operators, which are what the
// intrinsics are defined with (the same instructions, each rounding once). Each function is one
// instruction or two, with the comparison predicates and operand order of the code it stands
// for, so that a lane rounds as the single-ray walks do.
//
// Include it after the AVX2 (or AVX-512) target switch, after <immintrin.h>: its functions are
// compiled for that instruction set in each file that includes it, and sit in an unnamed
// namespace so that no copy of them is shared with a file compiled for another.

namespace lancer::accel::avx2 {
namespace {

// The largest lane (no NaN here: bounds are rounded distances or -infinity).
[[gnu::always_inline]] inline float HorizontalMax(__m256 v) {
  __m128 m = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  m = _mm_max_ps(m, _mm_movehl_ps(m, m));
  m = _mm_max_ss(m, _mm_shuffle_ps(m, m, 1));
  return _mm_cvtss_f32(m);
}

struct Lanes8 {
  using Float = __m256;
  using Double = __m256d;      // half the rays
  using DoubleMask = __m256d;  // a comparison's lanes, all ones or zero
  static constexpr int kFloats = 8, kDoubles = 4;

  // Floats: comparisons give the mask of the lanes that hold (ordered, signalling).
  [[gnu::always_inline]] static Float Floats(float x) { return _mm256_set1_ps(x); }
  [[gnu::always_inline]] static Float Load(const float* p) { return _mm256_load_ps(p); }
  [[gnu::always_inline]] static Float Min(Float a, Float b) { return _mm256_min_ps(a, b); }
  [[gnu::always_inline]] static Float Max(Float a, Float b) { return _mm256_max_ps(a, b); }
  [[gnu::always_inline]] static Float Sqrt(Float a) { return _mm256_sqrt_ps(a); }
  [[gnu::always_inline]] static Float Abs(Float a) {
    return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a);
  }
  [[gnu::always_inline]] static int AtLeast(Float a, Float b) {
    return _mm256_movemask_ps(_mm256_cmp_ps(a, b, _CMP_GE_OS));
  }
  [[gnu::always_inline]] static int AtMost(Float a, Float b) {
    return _mm256_movemask_ps(_mm256_cmp_ps(a, b, _CMP_LE_OS));
  }
  [[gnu::always_inline]] static float Largest(Float v) { return HorizontalMax(v); }

  // Doubles: comparisons are quiet, as C++'s <, > and != are.
  [[gnu::always_inline]] static Double Doubles(double x) { return _mm256_set1_pd(x); }
  [[gnu::always_inline]] static Double Load(const double* p) { return _mm256_load_pd(p); }
  [[gnu::always_inline]] static void Store(double* p, Double v) { _mm256_store_pd(p, v); }
  // Each lane rounded to float, into kDoubles floats at p.
  [[gnu::always_inline]] static void StoreRounded(float* p, Double v) {
    _mm_store_ps(p, _mm256_cvtpd_ps(v));
  }
  [[gnu::always_inline]] static Double Max(Double a, Double b) { return _mm256_max_pd(a, b); }
  [[gnu::always_inline]] static Double Sqrt(Double a) { return _mm256_sqrt_pd(a); }
  [[gnu::always_inline]] static Double Abs(Double a) {
    return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a);
  }
  // |magnitude| with the sign of `sign`.
  [[gnu::always_inline]] static Double CopySign(Double magnitude, Double sign) {
    const __m256d bit = _mm256_set1_pd(-0.0);
    return _mm256_or_pd(_mm256_andnot_pd(bit, magnitude), _mm256_and_pd(bit, sign));
  }
  [[gnu::always_inline]] static DoubleMask Less(Double a, Double b) {
    return _mm256_cmp_pd(a, b, _CMP_LT_OQ);
  }
  [[gnu::always_inline]] static DoubleMask Greater(Double a, Double b) {
    return _mm256_cmp_pd(a, b, _CMP_GT_OQ);
  }
  [[gnu::always_inline]] static DoubleMask NotEqual(Double a, Double b) {
    return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ);
  }
  [[gnu::always_inline]] static int Bits(DoubleMask m) { return _mm256_movemask_pd(m); }
  // Lane by lane, if_true where the mask holds, else if_false.
  [[gnu::always_inline]] static Double Select(DoubleMask m, Double if_false, Double if_true) {
    return _mm256_blendv_pd(if_false, if_true, m);
  }
};

}  // namespace
}  // namespace lancer::accel::avx2
