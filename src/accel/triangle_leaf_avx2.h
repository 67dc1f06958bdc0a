#pragma once

// The 8-wide float prefilter of a TriangleBlock8, shared by the single-ray triangle walks
// (wide_avx2.cpp) and the triangle packets (mesh_packet_avx2.cpp). Include it after the AVX2
// target switch, after <immintrin.h>, geometry/ray.h and accel/triangles.h: its functions are
// compiled for AVX2 in each file that includes it, and sit in an unnamed namespace so that no
// copy of them is shared with a file compiled for another instruction set.

namespace lancer::accel::avx2 {
namespace {

// leaf::TriangleRay for eight lanes.
struct TriangleRay8 {
  __m256 o[3], d[3];
  TriangleRay8() = default;
  explicit TriangleRay8(const Ray& ray) {
    for (int k = 0; k < 3; ++k) {
      o[k] = _mm256_set1_ps(static_cast<float>(ray.origin[k]));
      d[k] = _mm256_set1_ps(static_cast<float>(ray.direction[k]));
    }
  }
};

inline __m256 Abs8(__m256 v) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v); }

// leaf::TriangleCandidates for the eight lanes of a TriangleBlock8: the same float operations
// lane by lane (no multiply-add), so the same lanes pass.
[[gnu::always_inline]] inline int TriangleCandidates8(const TriangleBlock8& block,
                                                      const TriangleRay8& ray, float t_min,
                                                      float t_max) {
  __m256 a[3], e1[3], e2[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = _mm256_load_ps(block.corner[0][k]);
    e1[k] = _mm256_sub_ps(_mm256_load_ps(block.corner[1][k]), a[k]);
    e2[k] = _mm256_sub_ps(_mm256_load_ps(block.corner[2][k]), a[k]);
  }
  // Capturing lambdas: a captureless one's function-pointer thunk is compiled without AVX.
  const auto cross = [&](const __m256* x, const __m256* y, int i, int j) {
    return _mm256_sub_ps(_mm256_mul_ps(x[i], y[j]), _mm256_mul_ps(x[j], y[i]));
  };
  const auto dot = [&](const __m256* x, const __m256* y) {
    return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(x[0], y[0]), _mm256_mul_ps(x[1], y[1])),
                         _mm256_mul_ps(x[2], y[2]));
  };
  const auto ge = [&](__m256 x, __m256 y) { return _mm256_cmp_ps(x, y, _CMP_GE_OS); };
  const auto le = [&](__m256 x, __m256 y) { return _mm256_cmp_ps(x, y, _CMP_LE_OS); };
  const __m256 p[3] = {cross(ray.d, e2, 1, 2), cross(ray.d, e2, 2, 0), cross(ray.d, e2, 0, 1)};
  const __m256 det = dot(e1, p);
  const __m256 s[3] = {_mm256_sub_ps(ray.o[0], a[0]), _mm256_sub_ps(ray.o[1], a[1]),
                       _mm256_sub_ps(ray.o[2], a[2])};
  const __m256 sign = _mm256_and_ps(det, _mm256_set1_ps(-0.0f));
  const __m256 abs_det = Abs8(det);
  const __m256 u = _mm256_xor_ps(dot(s, p), sign);
  const __m256 q[3] = {cross(s, e1, 1, 2), cross(s, e1, 2, 0), cross(s, e1, 0, 1)};
  const __m256 v = _mm256_xor_ps(dot(ray.d, q), sign);
  const __m256 margin = _mm256_mul_ps(abs_det, _mm256_set1_ps(1e-4f));
  const __m256 minus_margin = _mm256_sub_ps(_mm256_setzero_ps(), margin);
  __m256 mask = _mm256_and_ps(ge(u, minus_margin), ge(v, minus_margin));
  mask = _mm256_and_ps(mask, le(_mm256_add_ps(u, v), _mm256_add_ps(abs_det, margin)));
  if (_mm256_movemask_ps(mask) == 0) return 0;
  const __m256 t = _mm256_xor_ps(dot(e2, q), sign);
  const __m256 t_slack = _mm256_mul_ps(Abs8(t), _mm256_set1_ps(1e-4f));
  mask = _mm256_and_ps(
      mask, ge(_mm256_add_ps(t, t_slack), _mm256_mul_ps(_mm256_set1_ps(t_min), abs_det)));
  mask = _mm256_and_ps(
      mask, le(_mm256_sub_ps(t, t_slack), _mm256_mul_ps(_mm256_set1_ps(t_max), abs_det)));
  mask = _mm256_and_ps(mask, _mm256_cmp_ps(abs_det, _mm256_setzero_ps(), _CMP_GT_OS));
  return _mm256_movemask_ps(mask);
}

}  // namespace
}  // namespace lancer::accel::avx2
