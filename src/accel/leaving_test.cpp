// Leaving: the surface a secondary ray starts from, which the queries then do not test.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "accel/accelerator.h"
#include "accel/test_support.h"

namespace lancer::accel {
namespace {

using lancer::kNoHit;

using test_support::AvailablePaths;
using test_support::DenseScene;
using test_support::FloatValue;
using test_support::OffSurface;

void ExpectSameHit(const Accelerator& accelerator, const Ray& ray, Leaving leaving, int* skipped) {
  Hit plain, skipping;
  const bool found = accelerator.Intersect(ray, 0, kNoHit, &plain);
  ASSERT_EQ(accelerator.Intersect(ray, 0, kNoHit, &skipping, true, leaving), found);
  EXPECT_EQ(accelerator.Occluded(ray, 0, kNoHit, leaving), accelerator.Occluded(ray, 0, kNoHit));
  if (leaving.surface != kNoSurface) ++*skipped;
  if (!found) return;
  EXPECT_EQ(skipping.t, plain.t);
  EXPECT_EQ(skipping.kind, plain.kind);
  EXPECT_EQ(skipping.index, plain.index);
  EXPECT_EQ(skipping.surface, plain.surface);
  EXPECT_EQ(skipping.normal.x, plain.normal.x);
  EXPECT_EQ(skipping.normal.y, plain.normal.y);
  EXPECT_EQ(skipping.normal.z, plain.normal.z);
}

// Rays leaving the surfaces that camera-like rays hit, as the tracer makes them (mirror rays,
// shadow rays toward a light, and random directions on the normal's side, grazing ones too),
// get the same answers with their Leaving as without, one by one and in shadow packets.
TEST(Leaving, ChangesNoAnswer) {
  std::mt19937 rng(31);
  const shapes::ShapeSet scene = DenseScene(rng, 1500);
  std::normal_distribution<double> gaussian;
  const Vec3 to_light = Normalize({-0.4, 1, -0.3});
  for (const SimdPath simd : AvailablePaths()) {
    SCOPED_TRACE(SimdName(simd));
    const Accelerator accelerator(scene, {.max_leaf_size = 4, .simd = simd});
    int skipped = 0, inner = 0;
    std::vector<Ray> shadow;
    std::vector<Leaving> shadow_leaving;
    for (int r = 0; r < 3000; ++r) {
      // From outside the spheres' cube, and from inside it (a ray may start inside a sphere
      // and meet its inner side).
      const Vec3 eye =
          r % 2 ? Vec3{FloatValue(rng, -3, 3), FloatValue(rng, -3, 3), -30}
                : Vec3{FloatValue(rng, -8, 8), FloatValue(rng, -8, 8), FloatValue(rng, -8, 8)};
      const Vec3 direction = Normalize({gaussian(rng), gaussian(rng), gaussian(rng) + 1.5});
      Hit hit;
      if (!accelerator.Intersect({eye, direction}, 0, kNoHit, &hit)) continue;
      const Vec3 point = eye + direction * hit.t;
      const bool inner_side = Dot(hit.normal, direction) > 0;
      inner += inner_side;
      const Vec3 side = inner_side ? -hit.normal : hit.normal;
      const Vec3 origin = OffSurface(eye, point, side);
      const Leaving leaving = LeavingSurface(hit, !inner_side);
      const Vec3 mirror = direction - side * (2 * Dot(direction, side));
      ExpectSameHit(accelerator, {origin, mirror}, leaving, &skipped);
      Vec3 random{gaussian(rng), gaussian(rng), gaussian(rng)};
      if (Dot(random, side) < 0) random = -random;
      ExpectSameHit(accelerator, {origin, Normalize(random)}, leaving, &skipped);
      // Nearly along the surface: the side's component a millionth of the rest.
      const Vec3 along = random - side * Dot(random, side);
      ExpectSameHit(accelerator, {origin, Normalize(along + side * (1e-6 * Length(along)))},
                    leaving, &skipped);
      if (Dot(side, to_light) > 0) {
        ExpectSameHit(accelerator, {origin, to_light}, leaving, &skipped);
        shadow.push_back({origin, to_light});
        shadow_leaving.push_back(leaving);
      }
    }
    EXPECT_GE(skipped, 3000);
    EXPECT_GE(inner, 100);
    // Shadow packets: neighbouring points of the list (hits of the fan above) together.
    int occluded = 0;
    for (std::size_t first = 0; first + Accelerator::kPacket <= shadow.size();
         first += Accelerator::kPacket) {
      const std::span<const Ray> rays(shadow.data() + first, Accelerator::kPacket);
      const unsigned plain = accelerator.OccludedPacket(rays, 0, kNoHit);
      EXPECT_EQ(accelerator.OccludedPacket(rays, 0, kNoHit, shadow_leaving.data() + first), plain);
      occluded += __builtin_popcount(plain);
    }
    EXPECT_GE(occluded, 100);
  }
}

// What is skipped is that surface and no other: a ray given a Leaving it does not leave (a
// misuse, to see the skip) passes through that sphere or plane and meets what is behind.
TEST(Leaving, SkipsThatSurfaceAlone) {
  shapes::ShapeSet scene;
  scene.spheres.push_back({{0, 0, 0}, 1});
  scene.spheres.push_back({{0, 0, 5}, 1});
  for (int i = 0; i < 30; ++i) scene.spheres.push_back({{20.0 + i, 0, 0}, 0.5});
  scene.planes.push_back({{0, 0, -1}, -10});  // z = 10, facing the eye
  const Ray ray{{0, 0, -3}, {0, 0, 1}};
  for (const SimdPath simd : AvailablePaths()) {
    SCOPED_TRACE(SimdName(simd));
    const Accelerator accelerator(scene, {.max_leaf_size = 4, .simd = simd});
    Hit first;
    ASSERT_TRUE(accelerator.Intersect(ray, 0, kNoHit, &first));
    EXPECT_EQ(first.index, 0u);
    EXPECT_EQ(first.t, 2);
    Hit next;
    ASSERT_TRUE(
        accelerator.Intersect(ray, 0, kNoHit, &next, true, {ShapeKind::kSphere, first.surface}));
    EXPECT_EQ(next.kind, ShapeKind::kSphere);
    EXPECT_EQ(next.index, 1u);
    EXPECT_EQ(next.t, 7);
    // Past both spheres, the plane; past the plane too, nothing.
    const Ray between{{0, 0, 6.5}, {0, 0, 1}};
    Hit plane;
    ASSERT_TRUE(accelerator.Intersect(between, 0, kNoHit, &plane));
    EXPECT_EQ(plane.kind, ShapeKind::kPlane);
    EXPECT_EQ(plane.surface, 0u);
    EXPECT_FALSE(
        accelerator.Intersect(between, 0, kNoHit, &plane, true, LeavingSurface(plane, false)));
    EXPECT_TRUE(accelerator.Occluded(between, 0, kNoHit));
    EXPECT_FALSE(accelerator.Occluded(between, 0, kNoHit, {ShapeKind::kPlane, 0}));
    // Any-hit: the first sphere skipped, the second still occludes; both skipped in turn.
    EXPECT_TRUE(accelerator.Occluded(ray, 0, 8, {ShapeKind::kSphere, first.surface}));
    EXPECT_FALSE(accelerator.Occluded(ray, 0, 3.5, {ShapeKind::kSphere, first.surface}));
    // In a shadow packet, each ray its own: rays 0..7 skip the first sphere, the odd ones
    // stopping before the second.
    std::vector<Ray> rays;
    std::vector<Leaving> leaving;
    for (int r = 0; r < 8; ++r) {
      rays.push_back({{0.01 * r, 0, -3}, {0, 0, 1}});
      leaving.push_back(r < 4 ? Leaving{ShapeKind::kSphere, first.surface} : Leaving{});
    }
    EXPECT_EQ(accelerator.OccludedPacket(rays, 0, 3.5), 0xffu);
    EXPECT_EQ(accelerator.OccludedPacket(rays, 0, 3.5, leaving.data()), 0xf0u);
  }
}

// Only planes and the outer side of spheres are left for good.
TEST(Leaving, OnlyPlanesAndTheOuterSideOfSpheres) {
  Hit sphere;
  sphere.kind = ShapeKind::kSphere;
  sphere.surface = 7;
  EXPECT_EQ(LeavingSurface(sphere, true).surface, 7u);
  EXPECT_EQ(LeavingSurface(sphere, false).surface, kNoSurface);
  Hit plane;
  plane.kind = ShapeKind::kPlane;
  plane.surface = 2;
  EXPECT_EQ(LeavingSurface(plane, true).surface, 2u);
  EXPECT_EQ(LeavingSurface(plane, false).surface, 2u);
  EXPECT_EQ(LeavingSurface(plane, false).kind, ShapeKind::kPlane);
  for (const ShapeKind kind : {ShapeKind::kBox, ShapeKind::kTriangle, ShapeKind::kInstance}) {
    Hit other;
    other.kind = kind;
    other.surface = 3;
    EXPECT_EQ(LeavingSurface(other, true).surface, kNoSurface);
  }
}

}  // namespace
}  // namespace lancer::accel
