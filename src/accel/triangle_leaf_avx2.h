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

// What leaf::TriangleCandidates computes of a TriangleBlock8 and a ray's float origin alone,
// before the ray's direction enters: the same for every ray of a packet (they share it).
struct BlockOrigin8 {
  __m256 e1[3], e2[3], s[3], q[3];
  __m256 e2_dot_q;
};

// Capturing lambdas below: a captureless one's function-pointer thunk is compiled without AVX.
[[gnu::always_inline]] inline void PrepareBlock8(const TriangleBlock8& block, const __m256* o,
                                                 BlockOrigin8* out) {
  __m256 a[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = _mm256_load_ps(block.corner[0][k]);
    out->e1[k] = _mm256_sub_ps(_mm256_load_ps(block.corner[1][k]), a[k]);
    out->e2[k] = _mm256_sub_ps(_mm256_load_ps(block.corner[2][k]), a[k]);
    out->s[k] = _mm256_sub_ps(o[k], a[k]);
  }
  const auto cross = [&](const __m256* x, const __m256* y, int i, int j) {
    return _mm256_sub_ps(_mm256_mul_ps(x[i], y[j]), _mm256_mul_ps(x[j], y[i]));
  };
  out->q[0] = cross(out->s, out->e1, 1, 2);
  out->q[1] = cross(out->s, out->e1, 2, 0);
  out->q[2] = cross(out->s, out->e1, 0, 1);
  const __m256* e2 = out->e2;
  const __m256* q = out->q;
  out->e2_dot_q =
      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(e2[0], q[0]), _mm256_mul_ps(e2[1], q[1])),
                    _mm256_mul_ps(e2[2], q[2]));
}

// leaf::TriangleCandidates for the eight lanes of a prepared block and a ray's float
// direction d: the same float operations lane by lane (no multiply-add), so the same lanes
// pass.
[[gnu::always_inline]] inline int TriangleCandidates8(const BlockOrigin8& b, const __m256* d,
                                                      float t_min, float t_max) {
  const auto cross = [&](const __m256* x, const __m256* y, int i, int j) {
    return _mm256_sub_ps(_mm256_mul_ps(x[i], y[j]), _mm256_mul_ps(x[j], y[i]));
  };
  const auto dot = [&](const __m256* x, const __m256* y) {
    return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(x[0], y[0]), _mm256_mul_ps(x[1], y[1])),
                         _mm256_mul_ps(x[2], y[2]));
  };
  const auto ge = [&](__m256 x, __m256 y) { return _mm256_cmp_ps(x, y, _CMP_GE_OS); };
  const auto le = [&](__m256 x, __m256 y) { return _mm256_cmp_ps(x, y, _CMP_LE_OS); };
  const __m256 p[3] = {cross(d, b.e2, 1, 2), cross(d, b.e2, 2, 0), cross(d, b.e2, 0, 1)};
  const __m256 det = dot(b.e1, p);
  const __m256 sign = _mm256_and_ps(det, _mm256_set1_ps(-0.0f));
  const __m256 abs_det = Abs8(det);
  const __m256 u = _mm256_xor_ps(dot(b.s, p), sign);
  const __m256 v = _mm256_xor_ps(dot(d, b.q), sign);
  const __m256 margin = _mm256_mul_ps(abs_det, _mm256_set1_ps(1e-4f));
  const __m256 minus_margin = _mm256_sub_ps(_mm256_setzero_ps(), margin);
  __m256 mask = _mm256_and_ps(ge(u, minus_margin), ge(v, minus_margin));
  mask = _mm256_and_ps(mask, le(_mm256_add_ps(u, v), _mm256_add_ps(abs_det, margin)));
  if (_mm256_movemask_ps(mask) == 0) return 0;
  const __m256 t = _mm256_xor_ps(b.e2_dot_q, sign);
  const __m256 t_slack = _mm256_mul_ps(Abs8(t), _mm256_set1_ps(1e-4f));
  mask = _mm256_and_ps(
      mask, ge(_mm256_add_ps(t, t_slack), _mm256_mul_ps(_mm256_set1_ps(t_min), abs_det)));
  mask = _mm256_and_ps(
      mask, le(_mm256_sub_ps(t, t_slack), _mm256_mul_ps(_mm256_set1_ps(t_max), abs_det)));
  mask = _mm256_and_ps(mask, _mm256_cmp_ps(abs_det, _mm256_setzero_ps(), _CMP_GT_OS));
  return _mm256_movemask_ps(mask);
}

// The same for one ray: the block prepared for its origin, then its direction.
[[gnu::always_inline]] inline int TriangleCandidates8(const TriangleBlock8& block,
                                                      const TriangleRay8& ray, float t_min,
                                                      float t_max) {
  BlockOrigin8 prepared;
  PrepareBlock8(block, ray.o, &prepared);
  return TriangleCandidates8(prepared, ray.d, t_min, t_max);
}

}  // namespace
}  // namespace lancer::accel::avx2
