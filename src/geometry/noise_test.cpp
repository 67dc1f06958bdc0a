#include "geometry/noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace lancer {
namespace {

TEST(PerlinNoise, ZeroAtIntegerPointsSmoothAndBounded) {
  for (int x = -3; x <= 3; ++x) {
    for (int y = -3; y <= 3; ++y) EXPECT_EQ(PerlinNoise({double(x), double(y), 7}), 0.0);
  }
  double largest = 0;
  bool varies = false;
  for (double x = -2; x < 2; x += 0.0937) {
    for (double y = -2; y < 2; y += 0.1031) {
      const double n = PerlinNoise({x, y, 0.37});
      largest = std::max(largest, std::fabs(n));
      varies = varies || std::fabs(n) > 0.05;
      // Continuous: a tiny step moves it very little.
      EXPECT_NEAR(PerlinNoise({x + 1e-7, y, 0.37}), n, 1e-5);
    }
  }
  EXPECT_LE(largest, 1.0);
  EXPECT_TRUE(varies);
}

}  // namespace
}  // namespace lancer
