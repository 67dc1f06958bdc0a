#pragma once

// Test helper (GoogleTest): component-wise comparison of vectors.
#include <gtest/gtest.h>

#include "geometry/vec3.h"

namespace lancer {

inline void ExpectVecNear(const Vec3& actual, const Vec3& expected, double tolerance = 1e-12) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

}  // namespace lancer
