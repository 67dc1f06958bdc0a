#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/rotation.h"
#include "geometry/vec3_testing.h"
#include "shapes/box.h"
#include "shapes/plane.h"
#include "shapes/sphere.h"

namespace lancer::shapes {
namespace {

TEST(Sphere, RayThroughCentreHitsNearSide) {
  const Sphere sphere{{0, 0, 10}, 2};
  EXPECT_DOUBLE_EQ(Intersect(sphere, {{0, 0, 0}, {0, 0, 1}}, 0, kNoHit), 8);
}

TEST(Sphere, UnnormalisedDirectionScalesT) {
  const Sphere sphere{{0, 0, 10}, 2};
  EXPECT_DOUBLE_EQ(Intersect(sphere, {{0, 0, 0}, {0, 0, 4}}, 0, kNoHit), 2);
}

TEST(Sphere, RayPassingBesideMisses) {
  const Sphere sphere{{0, 0, 10}, 2};
  EXPECT_EQ(Intersect(sphere, {{0, 2.001, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);
}

TEST(Sphere, RayFromInsideHitsFarSide) {
  const Sphere sphere{{1, 2, 3}, 5};
  EXPECT_DOUBLE_EQ(Intersect(sphere, {{1, 2, 3}, {0, 1, 0}}, 0, kNoHit), 5);
  EXPECT_DOUBLE_EQ(Intersect(sphere, {{1, 2, 1}, {0, 0, -1}}, 0, kNoHit), 3);
}

TEST(Sphere, SphereBehindTheRayIsMissed) {
  const Sphere sphere{{0, 0, -10}, 2};
  EXPECT_EQ(Intersect(sphere, {{0, 0, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);
}

TEST(Sphere, GrazingRayTouchesAtTangentPoint) {
  const Sphere sphere{{0, 0, 10}, 2};
  const double t = Intersect(sphere, {{0, 2, 0}, {0, 0, 1}}, 0, kNoHit);
  EXPECT_NEAR(t, 10, 1e-6);
}

TEST(Sphere, HitBeyondTMaxIsMissed) {
  const Sphere sphere{{0, 0, 10}, 2};
  EXPECT_EQ(Intersect(sphere, {{0, 0, 0}, {0, 0, 1}}, 0, 7.5), kNoHit);
}

TEST(Sphere, SmallFarSphereIsHitAccurately) {
  // Annex A-like magnitudes: a unit sphere 5000 units away, hit off-centre.
  const Sphere sphere{{3000, -2000, 5000}, 1};
  const Vec3 target = sphere.center + Vec3{0.6, 0, -0.8};
  const Ray ray{{0, 0, 0}, Normalize(target)};
  const double t = Intersect(sphere, ray, 0, kNoHit);
  EXPECT_NEAR(Length(ray.At(t) - sphere.center), 1, 1e-9);
}

TEST(Sphere, ReintersectFromOffsetSurfacePointMisses) {
  const Sphere sphere{{4000, 1000, 5000}, 300};
  const Ray primary{{0, 0, 0}, Normalize(sphere.center + Vec3{0, 100, -250})};
  const double t = Intersect(sphere, primary, 0, kNoHit);
  const Vec3 p = primary.At(t);
  const Vec3 n = NormalAt(sphere, p);
  const Vec3 origin = p + n * (1e-9 * 5000);
  // Leaving along the normal, and grazing along the tangent.
  EXPECT_EQ(Intersect(sphere, {origin, n}, 0, kNoHit), kNoHit);
  EXPECT_EQ(Intersect(sphere, {origin, Normalize(Cross(n, Vec3{1, 0, 0}))}, 0, kNoHit), kNoHit);
}

TEST(Sphere, NormalPointsOutward) {
  const Sphere sphere{{1, 1, 1}, 2};
  ExpectVecNear(NormalAt(sphere, {1, 3, 1}), {0, 1, 0});
  ExpectVecNear(NormalAt(sphere, {-1, 1, 1}), {-1, 0, 0});
}

TEST(Sphere, BoundsEncloseTheSphere) {
  const Bounds b = BoundsOf({{1, 2, 3}, 0.5});
  ExpectVecNear(b.lo, {0.5, 1.5, 2.5});
  ExpectVecNear(b.hi, {1.5, 2.5, 3.5});
}

TEST(Plane, RayTowardPlaneHitsIt) {
  const Plane plane{{0, 1, 0}, -2};
  EXPECT_DOUBLE_EQ(Intersect(plane, {{0, 0, 0}, {0, -1, 0}}, 0, kNoHit), 2);
  EXPECT_DOUBLE_EQ(Intersect(plane, {{0, 0, 0}, Normalize({0, -1, 1})}, 0, kNoHit),
                   2 * std::sqrt(2.0));
}

TEST(Plane, HitFromBelowToo) {
  const Plane plane{{0, 1, 0}, 2};
  EXPECT_DOUBLE_EQ(Intersect(plane, {{0, 0, 0}, {0, 1, 0}}, 0, kNoHit), 2);
}

TEST(Plane, ParallelRayMisses) {
  const Plane plane{{0, 1, 0}, -2};
  EXPECT_EQ(Intersect(plane, {{0, 0, 0}, {1, 0, 0}}, 0, kNoHit), kNoHit);
}

TEST(Plane, PlaneBehindTheRayIsMissed) {
  const Plane plane{{0, 1, 0}, -2};
  EXPECT_EQ(Intersect(plane, {{0, 0, 0}, {0, 1, 0}}, 0, kNoHit), kNoHit);
}

// Behind the origin, or at it, for t_min 0; but a negative t_min lets the crossing behind the
// origin count (the early answer for rays going away is only for t_min >= 0).
TEST(Plane, CrossingsAtOrBehindTheOriginCountOnlyAboveTMin) {
  const Plane floor{{0, 1, 0}, -2};
  EXPECT_EQ(Intersect(floor, {{0, 0, 0}, {0, 1, 0}}, 0, kNoHit), kNoHit);    // going up
  EXPECT_EQ(Intersect(floor, {{0, -4, 0}, {0, -1, 0}}, 0, kNoHit), kNoHit);  // going down, below
  EXPECT_EQ(Intersect(floor, {{3, -2, 0}, {0, 1, 0}}, 0, kNoHit), kNoHit);   // starting on it
  EXPECT_EQ(Intersect(floor, {{3, -2, 0}, {0, -1, 0}}, 0, kNoHit), kNoHit);
  EXPECT_DOUBLE_EQ(Intersect(floor, {{0, 0, 0}, {0, 1, 0}}, -5, kNoHit), -2);
  EXPECT_DOUBLE_EQ(Intersect(floor, {{0, -4, 0}, {0, -1, 0}}, -5, kNoHit), -2);
  EXPECT_EQ(Intersect(floor, {{0, 0, 0}, {0, 1, 0}}, -1, kNoHit), kNoHit);    // -2 below t_min
  EXPECT_DOUBLE_EQ(Intersect(floor, {{0, -4, 0}, {0, 1, 0}}, 0, kNoHit), 2);  // from below, up
}

TEST(Plane, GrazingRayFarAwayStillHits) {
  const Plane plane{{0, 1, 0}, -1};
  const double t = Intersect(plane, {{0, 0, 0}, Normalize({0, -1e-6, 1})}, 0, kNoHit);
  EXPECT_NEAR(t, 1e6, 1);
}

TEST(Plane, RayParallelButForRoundingMisses) {
  // A wall turned by a rounded pi/2: its normal keeps a 6e-17 component along y, so a vertical
  // shadow ray "meets" it 1e17 units up. That is a miss, not a shadow.
  const Plane wall{Normalize({1, 6.123233995736766e-17, 0}), 4};
  EXPECT_EQ(Intersect(wall, {{0, -1, 8}, {0, 1, 0}}, 1e-9, kNoHit), kNoHit);
}

// The parallel rule, |n.d| < 1e-12 |d|, holds for directions of any length, on either side of
// the bound and on either side of the shortcut that skips |d| (|n.d| above 2e-12 (|dx| + |dy| +
// |dz|), which is above the bound whatever the rounding). Here |d| is about 3: the bound is
// 3e-12, the shortcut from about 6e-12.
TEST(Plane, TheParallelBoundHoldsForAnyDirectionLength) {
  const Plane floor{{0, 1, 0}, -2};  // 2 below the origin
  for (const double sign : {1.0, -1.0}) {
    for (const double y : {2.9e-12, 3.1e-12, 5e-12, 7e-12}) {
      SCOPED_TRACE(sign * y);
      // From y = -4 going up (sign 1) or from y = 0 going down (sign -1): 2 away either way.
      const Ray from{{0, sign > 0 ? -4.0 : 0.0, 0}, {3, sign * y, 0}};
      const double t = Intersect(floor, from, 0, kNoHit);
      if (y < 3e-12)
        EXPECT_EQ(t, kNoHit);
      else
        EXPECT_EQ(t, 2 / y);
    }
  }
}

TEST(Box, AxisAlignedBoxIsHitOnNearFace) {
  const Box box{{0, 0, 10}, {2, 4, 6}, Mat3::Identity()};
  EXPECT_DOUBLE_EQ(Intersect(box, {{0, 0, 0}, {0, 0, 1}}, 0, kNoHit), 7);
  ExpectVecNear(NormalAt(box, {0.2, 0.3, 7}), {0, 0, -1});
}

TEST(Box, RayPassingBesideMisses) {
  const Box box{{0, 0, 10}, {2, 4, 6}, Mat3::Identity()};
  EXPECT_EQ(Intersect(box, {{1.01, 0, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);
  EXPECT_EQ(Intersect(box, {{0, 0, 0}, Normalize({1, 1, 1})}, 0, kNoHit), kNoHit);
}

TEST(Box, RayFromInsideHitsFarSide) {
  const Box box{{0, 0, 0}, {2, 4, 6}, Mat3::Identity()};
  EXPECT_DOUBLE_EQ(Intersect(box, {{0, 0, 0}, {0, 1, 0}}, 0, kNoHit), 2);
  ExpectVecNear(NormalAt(box, {0, 2, 0}), {0, 1, 0});
}

TEST(Box, BoxBehindTheRayIsMissed) {
  const Box box{{0, 0, -10}, {2, 2, 2}, Mat3::Identity()};
  EXPECT_EQ(Intersect(box, {{0, 0, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);
}

TEST(Box, RayAlongAFaceIsParallelToItsSlab) {
  // Direction components that are exactly zero must not produce NaNs.
  const Box box{{0, 0, 10}, {2, 2, 2}, Mat3::Identity()};
  EXPECT_DOUBLE_EQ(Intersect(box, {{0.5, 0.5, 0}, {0, 0, 1}}, 0, kNoHit), 9);
  EXPECT_EQ(Intersect(box, {{0.5, 1.5, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);
}

TEST(Box, RotatedBoxIsHitOnItsCorner) {
  // A unit cube turned 45 degrees about y shows an edge to the viewer at z = 10 - sqrt(2)/2.
  const Box box{{0, 0, 10}, {1, 1, 1}, RotationXYZ({0, std::numbers::pi / 4, 0})};
  EXPECT_NEAR(Intersect(box, {{0, 0, 0}, {0, 0, 1}}, 0, kNoHit), 10 - std::sqrt(0.5), 1e-12);
  const double t = Intersect(box, {{0.1, 0, 0}, {0, 0, 1}}, 0, kNoHit);
  const Vec3 n = NormalAt(box, Vec3{0.1, 0, t});
  EXPECT_NEAR(n.y, 0, 1e-12);
  EXPECT_NEAR(n.z, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(n.x, std::sqrt(0.5), 1e-12);
  const Bounds b = BoundsOf(box);
  ExpectVecNear(b.lo, {-std::sqrt(0.5), -0.5, 10 - std::sqrt(0.5)});
  ExpectVecNear(b.hi, {std::sqrt(0.5), 0.5, 10 + std::sqrt(0.5)});
}

}  // namespace
}  // namespace lancer::shapes
