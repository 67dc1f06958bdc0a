#pragma once

// The float prefilter of the sphere leaves for eight rays at once (lanes = rays), shared by the
// camera-ray packets (packet_avx2.cpp) and the shadow-ray packets (shadow_avx2.cpp). Include it
// after the AVX2 target switch, after <immintrin.h> and accel/accelerator.h: its functions are
// compiled for AVX2 in each file that includes it, and sit in an unnamed namespace so that no
// copy of them is shared with a file compiled for another instruction set.

namespace lancer::accel::avx2 {
namespace {

[[gnu::always_inline]] inline __m256 Abs(__m256 v) {
  return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v);
}

// leaf::SphereCandidates for one sphere of the block and eight rays (lanes = rays): the same
// float operations in the same order, so each lane is that ray's answer. Rays: leaf::SphereRay's
// values of each ray, lane by lane (members o[3], d[3], inverse_a, inverse_length,
// origin_magnitude, each an __m256).
template <class Rays>
[[gnu::always_inline]] inline int SphereCandidates(const SphereBlock& block, int lane,
                                                   const Rays& ray, __m256 t_min, __m256 t_max) {
  const __m256 x = _mm256_set1_ps(block.x[lane]), y = _mm256_set1_ps(block.y[lane]);
  const __m256 z = _mm256_set1_ps(block.z[lane]), r = _mm256_set1_ps(block.radius[lane]);
  const __m256 fx = _mm256_sub_ps(ray.o[0], x), fy = _mm256_sub_ps(ray.o[1], y);
  const __m256 fz = _mm256_sub_ps(ray.o[2], z);
  const __m256 b =
      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(fx, ray.d[0]), _mm256_mul_ps(fy, ray.d[1])),
                    _mm256_mul_ps(fz, ray.d[2]));
  const __m256 s = _mm256_mul_ps(b, ray.inverse_a);
  const __m256 lx = _mm256_sub_ps(fx, _mm256_mul_ps(ray.d[0], s));
  const __m256 ly = _mm256_sub_ps(fy, _mm256_mul_ps(ray.d[1], s));
  const __m256 lz = _mm256_sub_ps(fz, _mm256_mul_ps(ray.d[2], s));
  const __m256 ll = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(lx, lx), _mm256_mul_ps(ly, ly)),
                                  _mm256_mul_ps(lz, lz));
  const __m256 centre_magnitude = _mm256_max_ps(_mm256_max_ps(Abs(x), Abs(y)), Abs(z));
  const __m256 widen = _mm256_add_ps(
      _mm256_mul_ps(r, _mm256_set1_ps(1e-4f)),
      _mm256_mul_ps(_mm256_add_ps(ray.origin_magnitude, centre_magnitude), _mm256_set1_ps(1e-5f)));
  const __m256 wide_r = _mm256_add_ps(r, widen);
  const __m256 discriminant = _mm256_sub_ps(_mm256_mul_ps(wide_r, wide_r), ll);
  const __m256 zero = _mm256_setzero_ps();
  const int meets = _mm256_movemask_ps(_mm256_cmp_ps(discriminant, zero, _CMP_GE_OS));
  if (meets == 0) return 0;
  const __m256 half_chord =
      _mm256_sqrt_ps(_mm256_mul_ps(_mm256_max_ps(discriminant, zero), ray.inverse_a));
  const __m256 slack = _mm256_add_ps(_mm256_mul_ps(widen, ray.inverse_length),
                                     _mm256_mul_ps(Abs(s), _mm256_set1_ps(1e-5f)));
  const __m256 t_centre = _mm256_sub_ps(zero, s);
  const __m256 t_near = _mm256_sub_ps(_mm256_sub_ps(t_centre, half_chord), slack);
  const __m256 t_far = _mm256_add_ps(_mm256_add_ps(t_centre, half_chord), slack);
  const __m256 mask = _mm256_and_ps(_mm256_cmp_ps(t_far, t_min, _CMP_GE_OS),
                                    _mm256_cmp_ps(t_near, t_max, _CMP_LE_OS));
  return meets & _mm256_movemask_ps(mask);
}

}  // namespace
}  // namespace lancer::accel::avx2
