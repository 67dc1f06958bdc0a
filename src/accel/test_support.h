#pragma once

// What the accelerator's tests share: the walks this processor runs, and values that float
// represents exactly (so that the accelerator's stored spheres equal the tests' own).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "accel/simd.h"
#include "geometry/vec3.h"
#include "shapes/shape_set.h"

namespace lancer::accel::test_support {

// The walks this processor can run: SSE2, AVX2, and AVX-512 where it has it (an accelerator
// asked for AVX-512 on a processor without it runs AVX2, which packet_test.cpp checks, and
// says so in simd(): asking for it here would test AVX2 twice). Without AVX2 the 8-wide
// cases are said to be missing rather than passed.
inline std::vector<SimdPath> AvailablePaths() {
  if (DetectedSimd() >= SimdPath::kAvx512)
    return {SimdPath::kSse2, SimdPath::kAvx2, SimdPath::kAvx512};
  if (DetectedSimd() >= SimdPath::kAvx2) return {SimdPath::kSse2, SimdPath::kAvx2};
  ADD_FAILURE() << "this processor has no AVX2: the 8-wide walks are not tested";
  return {SimdPath::kSse2};
}

// Where the tracer starts a ray leaving a surface point (render::SurfaceOffset): moved off
// along the normal on the side the ray goes to, by 1e-9 of the largest coordinate of the
// ray that reached the point (its origin `from`) and of the point.
inline Vec3 OffSurface(const Vec3& from, const Vec3& point, const Vec3& side) {
  const double magnitude =
      std::max({std::abs(from.x), std::abs(from.y), std::abs(from.z), std::abs(point.x),
                std::abs(point.y), std::abs(point.z), 1e-3});
  return point + side * (1e-9 * magnitude);
}

// A uniform value in [lo, hi) rounded to float. Out of line, as in mixed_shapes_test.cpp:
// inlined at -O2 (the tsan preset), GCC 12 gave spheres whose hits differed from the
// accelerator's in the last bits.
[[gnu::noinline]] inline double FloatValue(std::mt19937& rng, double lo, double hi) {
  return static_cast<float>(std::uniform_real_distribution<double>(lo, hi)(rng));
}

// Spheres packed closely enough that a ray leaving one meets others, 20 boxes (the generic
// tree, never skipped by a Leaving), `triangles` loose triangles, a floor and a tilted plane.
inline shapes::ShapeSet DenseScene(std::mt19937& rng, int spheres, int triangles = 0) {
  shapes::ShapeSet scene;
  for (int i = 0; i < spheres; ++i)
    scene.spheres.push_back(
        {{FloatValue(rng, -10, 10), FloatValue(rng, -10, 10), FloatValue(rng, -10, 10)},
         FloatValue(rng, 0.3, 1.2)});
  for (int i = 0; i < 20; ++i)
    scene.boxes.push_back(
        {{FloatValue(rng, -10, 10), FloatValue(rng, -10, 10), FloatValue(rng, -10, 10)},
         {0.5, 0.7, 0.4},
         {}});
  for (int i = 0; i < triangles; ++i) {
    const Vec3 a{FloatValue(rng, -10, 10), FloatValue(rng, -10, 10), FloatValue(rng, -10, 10)};
    scene.triangles.push_back({a, a + Vec3{1, 0, 0.2}, a + Vec3{0, 1, -0.3}});
  }
  scene.planes.push_back({{0, 1, 0}, -11});
  scene.planes.push_back({Normalize({0.2, -1, 0.1}), -12});
  return scene;
}

}  // namespace lancer::accel::test_support
