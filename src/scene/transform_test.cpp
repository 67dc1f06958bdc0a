// Every transformation of every kind of object. The expected values are worked out by hand:
// Rz(pi/2) turns +x to +y and +y to -x, Ry(pi/2) turns +z to +x and +x to -z, Rx(pi/2) turns
// +y to +z (docs/language.md, section 6, R = Rz·Ry·Rx on column vectors).
#include "scene/transform.h"

#include <gtest/gtest.h>

#include "geometry/vec3_testing.h"

namespace lancer::scene {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

TEST(Transform, TranslateMovesSpheresAndBoxesAndShiftsPlanesAlongTheirNormal) {
  const Sphere s = Translated(Sphere{{1, 2, 3}, 0.5, 7}, {10, 20, 30});
  EXPECT_EQ(s.center, (Vec3{11, 22, 33}));
  EXPECT_EQ(s.radius, 0.5);
  EXPECT_EQ(s.material, 7u);
  // The plane y = 2 moved up by 3 is y = 5; moved along x it stays y = 2.
  EXPECT_EQ(Translated(Plane{{0, 1, 0}, 2, 0}, {0, 3, 0}).shift, 5);
  EXPECT_EQ(Translated(Plane{{0, 1, 0}, 2, 0}, {4, 0, 4}).shift, 2);
  // The plane x = -1 (normal -x, shift 1) moved by +2 along x is x = 1: shift -1.
  const Plane p = Translated(Plane{{-1, 0, 0}, 1, 0}, {2, 0, 0});
  EXPECT_EQ(p.normal, (Vec3{-1, 0, 0}));
  EXPECT_EQ(p.shift, -1);
  const Box b = Translated(Box{{1, 1, 1}, {1, 2, 3}, RotationXYZ({0, 0, kHalfPi}), 2}, {-1, 0, 5});
  EXPECT_EQ(b.center, (Vec3{0, 1, 6}));
  EXPECT_EQ(b.lengths, (Vec3{1, 2, 3}));
  EXPECT_EQ(b.orientation, RotationXYZ({0, 0, kHalfPi}));
}

TEST(Transform, TranslateLeavesALightAtInfinityAsItIs) {
  const Light l = Translated(Light{{0, -1, 0}, {0.5, 0.25, 1}}, {100, 200, 300});
  EXPECT_EQ(l.direction, (Vec3{0, -1, 0}));
  EXPECT_EQ(l.intensity, (Vec3{0.5, 0.25, 1}));
}

TEST(Transform, RotateTurnsAboutTheWorldOrigin) {
  const Sphere s = Rotated(Sphere{{1, 0, 0}, 2, 0}, RotationXYZ({0, 0, kHalfPi}));
  ExpectVecNear(s.center, {0, 1, 0});
  EXPECT_EQ(s.radius, 2);
  // The plane y = 3 turned by Rz(pi/2) is x = -3: normal -x, shift still 3.
  const Plane p = Rotated(Plane{{0, 1, 0}, 3, 0}, RotationXYZ({0, 0, kHalfPi}));
  ExpectVecNear(p.normal, {-1, 0, 0});
  EXPECT_EQ(p.shift, 3);
  // A box at (1, 0, 0) turned by Ry(pi/2): centre at (0, 0, -1), its x axis along -z.
  const Box b = Rotated(Box{{1, 0, 0}, {1, 2, 3}, Mat3{}, 0}, RotationXYZ({0, kHalfPi, 0}));
  ExpectVecNear(b.center, {0, 0, -1});
  EXPECT_EQ(b.lengths, (Vec3{1, 2, 3}));
  ExpectVecNear(b.orientation.Column(0), {0, 0, -1});
  ExpectVecNear(b.orientation.Column(1), {0, 1, 0});
  ExpectVecNear(b.orientation.Column(2), {1, 0, 0});
  // Light from above (travelling -y) turned by Rx(pi/2) travels along -z.
  const Light l = Rotated(Light{{0, -1, 0}, {1, 1, 1}}, RotationXYZ({kHalfPi, 0, 0}));
  ExpectVecNear(l.direction, {0, 0, -1});
}

TEST(Transform, RotationsComposeOntoABoxsOwnOrientation) {
  // A box already turned by Rz(pi/2) (x axis along +y), then by Rx(pi/2): +y goes to +z.
  const Box turned{{0, 0, 0}, {1, 1, 1}, RotationXYZ({0, 0, kHalfPi}), 0};
  const Box b = Rotated(turned, RotationXYZ({kHalfPi, 0, 0}));
  ExpectVecNear(b.orientation.Column(0), {0, 0, 1});
  // Its y axis was -x, which Rx leaves alone.
  ExpectVecNear(b.orientation.Column(1), {-1, 0, 0});
}

TEST(Transform, ScaleIsAHomothetyAboutTheOrigin) {
  const Sphere s = Scaled(Sphere{{1, 2, 3}, 0.5, 4}, 2);
  EXPECT_EQ(s.center, (Vec3{2, 4, 6}));
  EXPECT_EQ(s.radius, 1);
  EXPECT_EQ(s.material, 4u);
  // The plane y = 2 scaled by 3 from the origin is y = 6; the factor matters.
  const Plane p = Scaled(Plane{{0, 1, 0}, 2, 0}, 3);
  EXPECT_EQ(p.normal, (Vec3{0, 1, 0}));
  EXPECT_EQ(p.shift, 6);
  const Box b = Scaled(Box{{1, 0, -1}, {1, 2, 3}, RotationXYZ({0.1, 0.2, 0.3}), 0}, 0.5);
  EXPECT_EQ(b.center, (Vec3{0.5, 0, -0.5}));
  EXPECT_EQ(b.lengths, (Vec3{0.5, 1, 1.5}));
  EXPECT_EQ(b.orientation, RotationXYZ({0.1, 0.2, 0.3}));
  const Light l = Scaled(Light{{0, -1, 0}, {1, 1, 1}}, 5);
  EXPECT_EQ(l.direction, (Vec3{0, -1, 0}));
}

// f < 0: the point reflection through the origin, then the homothety of ratio |f|.
TEST(Transform, NegativeScaleIsAPointReflection) {
  const Sphere s = Scaled(Sphere{{1, 2, 3}, 0.5, 0}, -2);
  EXPECT_EQ(s.center, (Vec3{-2, -4, -6}));
  EXPECT_EQ(s.radius, 1);  // sizes stay positive
  // The plane y = 2 reflected through the origin is y = -2. As a half-space (in CSG: the side
  // opposite the normal, y < 2) its image is y > -2: normal -y, shift 2.
  const Plane p = Scaled(Plane{{0, 1, 0}, 2, 0}, -1);
  EXPECT_EQ(p.normal, (Vec3{0, -1, 0}));
  EXPECT_EQ(p.shift, 2);
  const Box b = Scaled(Box{{0, 0, 5}, {1, 2, 3}, RotationXYZ({0.1, 0.2, 0.3}), 0}, -3);
  EXPECT_EQ(b.center, (Vec3{0, 0, -15}));
  EXPECT_EQ(b.lengths, (Vec3{3, 6, 9}));
  EXPECT_EQ(b.orientation, RotationXYZ({0.1, 0.2, 0.3}));  // a box is symmetric
  // Light travelling down travels up once reflected.
  const Light l = Scaled(Light{{0, -1, 0}, {0.5, 0.5, 0.5}}, -1);
  EXPECT_EQ(l.direction, (Vec3{0, 1, 0}));
  EXPECT_EQ(l.intensity, (Vec3{0.5, 0.5, 0.5}));
}

}  // namespace
}  // namespace lancer::scene
