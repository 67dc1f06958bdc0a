#include "geometry/rotation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/vec3_testing.h"

namespace lancer {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Rotation, EachAxisTurnsTheWayTheSpecSays) {
  ExpectVecNear(RotationXYZ({kPi / 2, 0, 0}) * Vec3{0, 1, 0}, {0, 0, 1});  // Rx: +y to +z
  ExpectVecNear(RotationXYZ({0, kPi / 2, 0}) * Vec3{0, 0, 1}, {1, 0, 0});  // Ry: +z to +x
  ExpectVecNear(RotationXYZ({0, 0, kPi / 2}) * Vec3{1, 0, 0}, {0, 1, 0});  // Rz: +x to +y
}

TEST(Rotation, XIsAppliedFirstThenYThenZ) {
  const Vec3 angles{0.3, -1.1, 2.0};
  const Mat3 x = RotationXYZ({angles.x, 0, 0}), y = RotationXYZ({0, angles.y, 0}),
             z = RotationXYZ({0, 0, angles.z});
  const Vec3 v{0.2, -0.7, 1.5};
  ExpectVecNear(RotationXYZ(angles) * v, z * (y * (x * v)));
}

TEST(Rotation, QuarterTurnsAreExact) {
  const Mat3 r = RotationXYZ({0, 0, kPi / 2});
  EXPECT_EQ(r * Vec3(0, 1, 0), Vec3(-1, 0, 0));
  EXPECT_EQ(RotationXYZ({kPi, 0, 0}) * Vec3(0, 1, 0), Vec3(0, -1, 0));
}

TEST(Rotation, IsOrthonormal) {
  const Mat3 r = RotationXYZ({0.7, 1.9, -2.4});
  const Mat3 identity = r * r.Transposed();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(identity.m[i][j], i == j ? 1 : 0, 1e-12);
}

}  // namespace
}  // namespace lancer
