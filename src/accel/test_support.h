#pragma once

// What the accelerator's tests share: the walks this processor runs, and values that float
// represents exactly (so that the accelerator's stored spheres equal the tests' own).

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "accel/simd.h"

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

// A uniform value in [lo, hi) rounded to float. Out of line, as in mixed_shapes_test.cpp:
// inlined at -O2 (the tsan preset), GCC 12 gave spheres whose hits differed from the
// accelerator's in the last bits.
[[gnu::noinline]] inline double FloatValue(std::mt19937& rng, double lo, double hi) {
  return static_cast<float>(std::uniform_real_distribution<double>(lo, hi)(rng));
}

}  // namespace lancer::accel::test_support
