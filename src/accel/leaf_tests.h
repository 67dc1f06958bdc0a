#pragma once

// The leaf tests of the sphere and triangle walks, shared by the SSE2 walks (accelerator.cpp,
// triangles.cpp) and the AVX2 ones (wide_avx2.cpp, which includes this before it switches
// its target: this code stays baseline, and is inlined into either walk).

#include <emmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "accel/accelerator.h"
#include "accel/rounding.h"
#include "accel/triangles.h"
#include "shapes/sphere.h"
#include "shapes/triangle.h"

namespace lancer::accel::leaf {

inline constexpr int kBlock = 4;

inline __m128 Abs(__m128 v) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), v); }

// The smallest double above t >= 0 (infinity stays infinity): the bound a leaf tests the next
// candidate against, so that a hit at exactly the closest distance so far is seen.
inline double Above(double t) {
  if (!(t < kNoHit)) return t;
  if (t == 0) return std::numeric_limits<double>::denorm_min();
  std::uint64_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  bits = t > 0 ? bits + 1 : bits - 1;
  std::memcpy(&t, &bits, sizeof t);
  return t;
}

inline shapes::Sphere BlockSphere(const SphereBlock& block, int lane) {
  return {{block.x[lane], block.y[lane], block.z[lane]}, block.radius[lane]};
}

// A ray broadcast for the SSE sphere prefilter.
struct SphereRay {
  __m128 ox, oy, oz, dx, dy, dz;
  __m128 inverse_a;         // 1 / |d|^2
  __m128 inverse_length;    // 1 / |d|
  __m128 origin_magnitude;  // max |o_k|

  explicit SphereRay(const Ray& ray) {
    ox = _mm_set1_ps(static_cast<float>(ray.origin.x));
    oy = _mm_set1_ps(static_cast<float>(ray.origin.y));
    oz = _mm_set1_ps(static_cast<float>(ray.origin.z));
    dx = _mm_set1_ps(static_cast<float>(ray.direction.x));
    dy = _mm_set1_ps(static_cast<float>(ray.direction.y));
    dz = _mm_set1_ps(static_cast<float>(ray.direction.z));
    const double a = Dot(ray.direction, ray.direction);
    inverse_a = _mm_set1_ps(static_cast<float>(1 / a));
    inverse_length = _mm_set1_ps(static_cast<float>(1 / std::sqrt(a)));
    origin_magnitude = _mm_set1_ps(static_cast<float>(
        std::max({std::abs(ray.origin.x), std::abs(ray.origin.y), std::abs(ray.origin.z)})));
  }
};

// Lanes whose sphere the ray may meet with t in [t_min, t_max]: a float test on a sphere
// widened by more than float rounding can move it, so it never rejects a true hit; the
// double test decides. Inlined into the leaf tests of both walks (one call per leaf otherwise).
[[gnu::always_inline]] inline int SphereCandidates(const SphereBlock& block, const SphereRay& ray,
                                                   float t_min, float t_max) {
  const __m128 x = _mm_load_ps(block.x), y = _mm_load_ps(block.y), z = _mm_load_ps(block.z);
  const __m128 r = _mm_load_ps(block.radius);
  const __m128 fx = _mm_sub_ps(ray.ox, x), fy = _mm_sub_ps(ray.oy, y), fz = _mm_sub_ps(ray.oz, z);
  const __m128 b = _mm_add_ps(_mm_add_ps(_mm_mul_ps(fx, ray.dx), _mm_mul_ps(fy, ray.dy)),
                              _mm_mul_ps(fz, ray.dz));
  const __m128 s = _mm_mul_ps(b, ray.inverse_a);  // -t of the point closest to the centre
  const __m128 lx = _mm_sub_ps(fx, _mm_mul_ps(ray.dx, s));
  const __m128 ly = _mm_sub_ps(fy, _mm_mul_ps(ray.dy, s));
  const __m128 lz = _mm_sub_ps(fz, _mm_mul_ps(ray.dz, s));
  const __m128 ll =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(lx, lx), _mm_mul_ps(ly, ly)), _mm_mul_ps(lz, lz));
  const __m128 centre_magnitude = _mm_max_ps(_mm_max_ps(Abs(x), Abs(y)), Abs(z));
  const __m128 widen = _mm_add_ps(
      _mm_mul_ps(r, _mm_set1_ps(1e-4f)),
      _mm_mul_ps(_mm_add_ps(ray.origin_magnitude, centre_magnitude), _mm_set1_ps(1e-5f)));
  const __m128 wide_r = _mm_add_ps(r, widen);
  const __m128 discriminant = _mm_sub_ps(_mm_mul_ps(wide_r, wide_r), ll);
  // Most blocks a ray reaches it passes between: no line meets a sphere, no distances needed.
  const int meets = _mm_movemask_ps(_mm_cmpge_ps(discriminant, _mm_setzero_ps()));
  if (meets == 0) return 0;
  const __m128 half_chord =
      _mm_sqrt_ps(_mm_mul_ps(_mm_max_ps(discriminant, _mm_setzero_ps()), ray.inverse_a));
  const __m128 slack =
      _mm_add_ps(_mm_mul_ps(widen, ray.inverse_length), _mm_mul_ps(Abs(s), _mm_set1_ps(1e-5f)));
  const __m128 t_centre = _mm_sub_ps(_mm_setzero_ps(), s);
  const __m128 t_near = _mm_sub_ps(_mm_sub_ps(t_centre, half_chord), slack);
  const __m128 t_far = _mm_add_ps(_mm_add_ps(t_centre, half_chord), slack);
  const __m128 mask =
      _mm_and_ps(_mm_cmpge_ps(t_far, _mm_set1_ps(t_min)), _mm_cmple_ps(t_near, _mm_set1_ps(t_max)));
  return meets & _mm_movemask_ps(mask);
}

// The closest-hit leaf tests keep the nearest hit, and of hits at exactly the same distance
// the shape put first (the lower input index): so the answer does not depend on the order the
// walk reaches the leaves in (the SSE2 and AVX2 trees reach them in different orders), and it
// is the brute-force answer.
//
// The closest-hit leaf test of the sphere walks: leaf(block, bound) returns the new float
// bound. `closest` starts as the caller's bound (a hit at exactly it is not taken: it belongs
// to a shape tested before); slot is block * 4 + lane of the closest sphere when found. ids
// are the input index of each slot.
//
// Both skip the sphere in block slot `skip` (Leaving), kNoSurface for none: its lane is taken
// out of the candidates of its block.
struct SkipSlot {
  std::uint32_t block;
  int keep;  // the lanes of `block` tested

  explicit SkipSlot(std::uint32_t slot)
      : block(slot == kNoSurface ? kNoSurface : slot / kBlock),
        keep(slot == kNoSurface ? 0xf : 0xf & ~(1 << slot % kBlock)) {}
  // Without a branch: which block a leaf is, against the skipped one, is data.
  int Lanes(std::uint32_t block_index, int lanes) const {
    return lanes & (keep | -static_cast<int>(block_index != block));
  }
};

struct SphereClosest {
  const SphereBlock* blocks;
  const std::uint32_t* ids;
  const Ray* ray;
  SphereRay block_ray;
  double t_min;
  float t_min_float;
  double closest;
  std::uint32_t slot = 0;
  bool found = false;
  SkipSlot skip;

  SphereClosest(const SphereBlock* blocks_, const std::uint32_t* ids_, const Ray& ray_,
                double t_min_, double t_max, std::uint32_t skip_slot = kNoSurface)
      : blocks(blocks_),
        ids(ids_),
        ray(&ray_),
        block_ray(ray_),
        t_min(t_min_),
        t_min_float(RoundDown(t_min_)),
        closest(t_max),
        skip(skip_slot) {}

  [[gnu::always_inline]] float operator()(std::uint32_t block_index, float bound) {
    const SphereBlock& block = blocks[block_index];
    int lanes = skip.Lanes(block_index, SphereCandidates(block, block_ray, t_min_float, bound));
    while (lanes != 0) {
      const int lane = __builtin_ctz(lanes);
      lanes &= lanes - 1;
      bound = Decide(block_index, lane, bound);
    }
    return bound;
  }

  // The double test of a candidate, the sphere in `lane` of block `block_index`: kept if it is
  // the closest so far; returns the new float bound.
  [[gnu::always_inline]] float Decide(std::uint32_t block_index, int lane, float bound) {
    const double limit = found ? Above(closest) : closest;
    const double t = shapes::Intersect(BlockSphere(blocks[block_index], lane), *ray, t_min, limit);
    const std::uint32_t s = block_index * kBlock + lane;
    if (t < closest || (found && t == closest && ids[s] < ids[slot])) {
      closest = t;
      slot = s;
      found = true;
      bound = Bound(t);
      // The hit's input index is read once the walk ends (a cache miss in a large scene).
      __builtin_prefetch(&ids[s]);
    }
    return bound;
  }
};

// The any-hit leaf test of the sphere walks: whether a sphere of the block is hit (the block
// is then hit_block).
struct SphereAny {
  const SphereBlock* blocks;
  const Ray* ray;
  SphereRay block_ray;
  double t_min, t_max;
  float t_min_float, t_max_float;
  mutable std::uint32_t hit_block = 0;
  SkipSlot skip;

  SphereAny(const SphereBlock* blocks_, const Ray& ray_, double t_min_, double t_max_,
            std::uint32_t skip_slot = kNoSurface)
      : blocks(blocks_),
        ray(&ray_),
        block_ray(ray_),
        t_min(t_min_),
        t_max(t_max_),
        t_min_float(RoundDown(t_min_)),
        t_max_float(Bound(t_max_)),
        skip(skip_slot) {}

  [[gnu::always_inline]] bool operator()(std::uint32_t block_index) const {
    const SphereBlock& block = blocks[block_index];
    int lanes =
        skip.Lanes(block_index, SphereCandidates(block, block_ray, t_min_float, t_max_float));
    while (lanes != 0) {
      const int lane = __builtin_ctz(lanes);
      lanes &= lanes - 1;
      if (shapes::Intersect(BlockSphere(block, lane), *ray, t_min, t_max) != kNoHit) {
        hit_block = block_index;
        return true;
      }
    }
    return false;
  }
};

// A ray broadcast for the SSE triangle prefilter.
struct TriangleRay {
  __m128 o[3], d[3];
  explicit TriangleRay(const Ray& ray) {
    for (int k = 0; k < 3; ++k) {
      o[k] = _mm_set1_ps(static_cast<float>(ray.origin[k]));
      d[k] = _mm_set1_ps(static_cast<float>(ray.direction[k]));
    }
  }
};

// Lanes whose triangle the ray may cross with t in [t_min, t_max]: Möller-Trumbore in float on
// the triangle widened by 1e-4 of its size (and t by 1e-4 of itself), so that float rounding
// does not reject a true hit; the double test decides.
[[gnu::always_inline]] inline int TriangleCandidates(const TriangleBlock& block,
                                                     const TriangleRay& ray, float t_min,
                                                     float t_max) {
  __m128 a[3], e1[3], e2[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = _mm_load_ps(block.corner[0][k]);
    e1[k] = _mm_sub_ps(_mm_load_ps(block.corner[1][k]), a[k]);
    e2[k] = _mm_sub_ps(_mm_load_ps(block.corner[2][k]), a[k]);
  }
  const auto cross = [](const __m128* x, const __m128* y, int i, int j) {
    return _mm_sub_ps(_mm_mul_ps(x[i], y[j]), _mm_mul_ps(x[j], y[i]));
  };
  const auto dot = [](const __m128* x, const __m128* y) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(x[0], y[0]), _mm_mul_ps(x[1], y[1])),
                      _mm_mul_ps(x[2], y[2]));
  };
  const __m128 p[3] = {cross(ray.d, e2, 1, 2), cross(ray.d, e2, 2, 0), cross(ray.d, e2, 0, 1)};
  const __m128 det = dot(e1, p);
  const __m128 s[3] = {_mm_sub_ps(ray.o[0], a[0]), _mm_sub_ps(ray.o[1], a[1]),
                       _mm_sub_ps(ray.o[2], a[2])};
  const __m128 sign = _mm_and_ps(det, _mm_set1_ps(-0.0f));
  const __m128 abs_det = Abs(det);
  const __m128 u = _mm_xor_ps(dot(s, p), sign);
  const __m128 q[3] = {cross(s, e1, 1, 2), cross(s, e1, 2, 0), cross(s, e1, 0, 1)};
  const __m128 v = _mm_xor_ps(dot(ray.d, q), sign);
  const __m128 margin = _mm_mul_ps(abs_det, _mm_set1_ps(1e-4f));
  const __m128 minus_margin = _mm_sub_ps(_mm_setzero_ps(), margin);
  __m128 mask = _mm_and_ps(_mm_cmpge_ps(u, minus_margin), _mm_cmpge_ps(v, minus_margin));
  mask = _mm_and_ps(mask, _mm_cmple_ps(_mm_add_ps(u, v), _mm_add_ps(abs_det, margin)));
  if (_mm_movemask_ps(mask) == 0) return 0;
  const __m128 t = _mm_xor_ps(dot(e2, q), sign);
  const __m128 t_slack = _mm_mul_ps(Abs(t), _mm_set1_ps(1e-4f));
  mask = _mm_and_ps(mask,
                    _mm_cmpge_ps(_mm_add_ps(t, t_slack), _mm_mul_ps(_mm_set1_ps(t_min), abs_det)));
  mask = _mm_and_ps(mask,
                    _mm_cmple_ps(_mm_sub_ps(t, t_slack), _mm_mul_ps(_mm_set1_ps(t_max), abs_det)));
  mask = _mm_and_ps(mask, _mm_cmpgt_ps(abs_det, _mm_setzero_ps()));
  return _mm_movemask_ps(mask);
}

// The double test of one lane, on the float corners (of a TriangleBlock or TriangleBlock8).
template <class Block>
inline double TriangleLaneHit(const Block& block, int lane, const Ray& ray, double t_min,
                              double t_max, double* u, double* v) {
  const auto corner = [&](int k) {
    return Vec3{block.corner[k][0][lane], block.corner[k][1][lane], block.corner[k][2][lane]};
  };
  return shapes::IntersectTriangle(corner(0), corner(1), corner(2), ray, t_min, t_max, u, v);
}

// The closest-hit leaf test of the triangle walks, as SphereClosest.
struct TriangleClosest {
  const TriangleBlock* blocks;
  const Ray* ray;
  TriangleRay block_ray;
  double t_min;
  float t_min_float;
  double closest;
  std::uint32_t slot = 0;
  double u = 0, v = 0;
  bool found = false;

  TriangleClosest(const TriangleBlock* blocks_, const Ray& ray_, double t_min_, double t_max)
      : blocks(blocks_),
        ray(&ray_),
        block_ray(ray_),
        t_min(t_min_),
        t_min_float(RoundDown(t_min_)),
        closest(t_max) {}

  // The prefilter is not given the bound: its float distance can be far off for a ray that
  // grazes a triangle's plane, so culling by the bound would make the answer depend on which
  // hit the walk met first (on the tree); every lane it passes is decided in double.
  [[gnu::always_inline]] float operator()(std::uint32_t block_index, float bound) {
    const TriangleBlock& block = blocks[block_index];
    int lanes =
        TriangleCandidates(block, block_ray, t_min_float, std::numeric_limits<float>::infinity());
    while (lanes != 0) {
      const int lane = __builtin_ctz(lanes);
      lanes &= lanes - 1;
      double lane_u = 0, lane_v = 0;
      const double limit = found ? Above(closest) : closest;
      const double t = TriangleLaneHit(block, lane, *ray, t_min, limit, &lane_u, &lane_v);
      const std::uint32_t s = block_index * kBlock + lane;
      if (t < closest ||
          (found && t == closest && block.id[lane] < blocks[slot / kBlock].id[slot % kBlock])) {
        closest = t;
        slot = s;
        u = lane_u;
        v = lane_v;
        found = true;
        bound = Bound(t);
      }
    }
    return bound;
  }
};

// The any-hit leaf test of the triangle walks (the block hit is then hit_block).
struct TriangleAny {
  const TriangleBlock* blocks;
  const Ray* ray;
  TriangleRay block_ray;
  double t_min, t_max;
  float t_min_float, t_max_float;
  mutable std::uint32_t hit_block = 0;

  TriangleAny(const TriangleBlock* blocks_, const Ray& ray_, double t_min_, double t_max_)
      : blocks(blocks_),
        ray(&ray_),
        block_ray(ray_),
        t_min(t_min_),
        t_max(t_max_),
        t_min_float(RoundDown(t_min_)),
        t_max_float(Bound(t_max_)) {}

  [[gnu::always_inline]] bool operator()(std::uint32_t block_index) const {
    const TriangleBlock& block = blocks[block_index];
    int lanes = TriangleCandidates(block, block_ray, t_min_float, t_max_float);
    while (lanes != 0) {
      const int lane = __builtin_ctz(lanes);
      lanes &= lanes - 1;
      double u = 0, v = 0;
      if (TriangleLaneHit(block, lane, *ray, t_min, t_max, &u, &v) != kNoHit) {
        hit_block = block_index;
        return true;
      }
    }
    return false;
  }
};

}  // namespace lancer::accel::leaf
