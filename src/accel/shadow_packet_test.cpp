#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "accel/accelerator.h"
#include "accel/shadow_avx2.h"
#include "geometry/rotation.h"

namespace lancer::accel {
namespace {

double Uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Vec3 UnitVector(std::mt19937& rng) {
  std::normal_distribution<double> gaussian;
  return Normalize({gaussian(rng), gaussian(rng), gaussian(rng)});
}

// Spheres in a 40-unit cube, some touching or overlapping; with `others`, a floor, boxes and
// triangles too (the parts of Occluded after the spheres).
shapes::ShapeSet ShadowScene(std::mt19937& rng, int spheres, bool others) {
  shapes::ShapeSet scene;
  for (int i = 0; i < spheres; ++i) {
    const Vec3 centre{Uniform(rng, -20, 20), Uniform(rng, -20, 20), Uniform(rng, -20, 20)};
    scene.spheres.push_back({centre, Uniform(rng, 0.2, 1.5)});
  }
  if (!others) return scene;
  scene.planes.push_back({Normalize({0.1, 1, 0.05}), -18});
  for (int i = 0; i < 30; ++i) {
    const Vec3 at{Uniform(rng, -20, 20), Uniform(rng, -20, 20), Uniform(rng, -20, 20)};
    scene.boxes.push_back({at, Vec3{1, 0.5, 2}, RotationXYZ({0.3, 0.2, 0.1})});
    scene.triangles.push_back({at, at + Vec3{2, 0, 0}, at + Vec3{0, 2, 1}});
  }
  return scene;
}

// A light direction: random, along an axis, or with one zero component.
Vec3 LightDirection(std::mt19937& rng, int kind) {
  switch (kind % 4) {
    case 0:
      return Vec3{0, 1, 0} * (rng() % 2 ? 1.0 : -1.0);
    case 1: {
      Vec3 d = UnitVector(rng);
      d.x = 0;
      return Normalize(d);
    }
    default:
      return UnitVector(rng);
  }
}

// The origins of eight shadow rays as a renderer makes them: points of a sphere's surface
// around one point (neighbouring pixels), moved off the surface along the normal; or points
// anywhere in the scene; or points on different spheres; or the points of rays that graze a
// sphere on their way to the light.
std::vector<Ray> ShadowRays(std::mt19937& rng, const shapes::ShapeSet& scene, int kind) {
  const Vec3 to_light = LightDirection(rng, kind);
  const auto on_sphere = [&](const shapes::Sphere& s, const Vec3& around, double spread) {
    const Vec3 normal = Normalize(around + UnitVector(rng) * spread);
    return s.center + normal * (s.radius * (1 + 1e-9));
  };
  const shapes::Sphere& sphere = scene.spheres[rng() % scene.spheres.size()];
  const Vec3 around = UnitVector(rng);
  std::vector<Ray> rays;
  for (int r = 0; r < 8; ++r) {
    Vec3 origin;
    switch (kind % 5) {
      case 0:
        origin = on_sphere(sphere, around, 0.02);
        break;
      case 1:
        origin = {Uniform(rng, -25, 25), Uniform(rng, -25, 25), Uniform(rng, -25, 25)};
        break;
      case 2:
        origin = on_sphere(scene.spheres[rng() % scene.spheres.size()], to_light, 1);
        break;
      case 3: {
        // Tangent to the sphere: from a point beside it, offset across the direction.
        const Vec3 side = Normalize(Cross(to_light, UnitVector(rng)));
        origin = sphere.center + side * sphere.radius * (1 + (r - 4) * 1e-7) - to_light * 3;
        break;
      }
      default:
        origin = on_sphere(sphere, around, 0.3);
    }
    rays.push_back({origin, to_light});
  }
  return rays;
}

void ExpectSameOcclusion(const Accelerator& accelerator, std::span<const Ray> rays, double t_min,
                         double t_max, int* occluded, int* open) {
  const unsigned bits = accelerator.OccludedPacket(rays, t_min, t_max);
  for (std::size_t r = 0; r < rays.size(); ++r) {
    SCOPED_TRACE(r);
    const bool expected = accelerator.Occluded(rays[r], t_min, t_max);
    EXPECT_EQ((bits >> r & 1) != 0, expected);
    ++(expected ? *occluded : *open);
  }
  EXPECT_EQ(bits >> rays.size(), 0u);
}

// Packets of every kind, of 1 to 8 rays, with and without bounds on t: each ray is occluded
// exactly when Occluded says so, and the test meets both answers often.
void ExpectPacketsAgree(const Accelerator& accelerator, const shapes::ShapeSet& scene,
                        unsigned seed) {
  ASSERT_TRUE(accelerator.packets());
  std::mt19937 rng(seed);
  int occluded = 0, open = 0;
  for (int p = 0; p < 1500; ++p) {
    SCOPED_TRACE(::testing::Message() << "packet " << p);
    const std::vector<Ray> all = ShadowRays(rng, scene, p);
    const std::span<const Ray> rays = std::span(all).first(p % 7 == 0 ? 1 + p % 8 : 8);
    const double t_min = p % 3 == 1 ? 0.5 : 0, t_max = p % 4 == 3 ? 10 : kNoHit;
    ExpectSameOcclusion(accelerator, rays, t_min, t_max, &occluded, &open);
  }
  EXPECT_GE(occluded, 1000);
  EXPECT_GE(open, 1000);
}

TEST(Accelerator, ShadowPacketsAgreeWithSingleRaysOnTheEightWideTree) {
  if (DetectedSimd() < SimdPath::kAvx2) GTEST_FAIL() << "this processor has no AVX2";
  std::mt19937 rng(31);
  const shapes::ShapeSet scene = ShadowScene(rng, 3000, true);
  const Accelerator accelerator(scene, {.simd = SimdPath::kAvx2});
  ASSERT_EQ(accelerator.simd(), SimdPath::kAvx2);
  ExpectPacketsAgree(accelerator, scene, 32);
}

TEST(Accelerator, ShadowPacketsAgreeWithSingleRaysOnTheFourWideTree) {
  if (DetectedSimd() < SimdPath::kAvx2) GTEST_FAIL() << "this processor has no AVX2";
  if (SimdForced()) GTEST_SKIP() << "LANCER_SIMD decides the tree";
  std::mt19937 rng(33);
  // 14 spheres in a smaller cube: a 4-wide tree, shadows often.
  shapes::ShapeSet scene = ShadowScene(rng, 14, true);
  for (shapes::Sphere& s : scene.spheres) s.radius *= 4;
  const Accelerator accelerator(scene, {});
  ASSERT_EQ(accelerator.simd(), SimdPath::kSse2);
  ExpectPacketsAgree(accelerator, scene, 34);
}

// The walk itself, spheres only: AnyPacket closes exactly the rays a sphere occludes, with and
// without a hint block, and leaves closed rays closed.
TEST(Accelerator, ShadowPacketWalkClosesExactlyTheOccludedRays) {
  if (DetectedSimd() < SimdPath::kAvx2) GTEST_FAIL() << "this processor has no AVX2";
  std::mt19937 rng(35);
  const shapes::ShapeSet scene = ShadowScene(rng, 2000, false);
  const Accelerator accelerator(scene, {.simd = SimdPath::kAvx2});
  int closed = 0, hinted = 0;
  for (int p = 0; p < 1000; ++p) {
    SCOPED_TRACE(::testing::Message() << "packet " << p);
    const std::vector<Ray> rays = ShadowRays(rng, scene, p);
    ASSERT_TRUE(avx2::ShadowRaysShareDirection(rays.data(), 8));
    const unsigned open = p % 3 == 0 ? 0b10110111u : 0xffu;
    avx2::ShadowPacket packet(rays.data(), 8, 0, kNoHit, open);
    packet.has_hint = p % 2 == 0;
    packet.hint = static_cast<std::uint32_t>(rng() % accelerator.sphere_blocks().size());
    avx2::AnyPacket(accelerator.sphere_nodes8().data(), accelerator.sphere_blocks().data(), packet);
    unsigned expected_open = 0;
    for (int r = 0; r < 8; ++r)
      if ((open >> r & 1) != 0 && !accelerator.Occluded(rays[r], 0, kNoHit))
        expected_open |= 1u << r;
    EXPECT_EQ(packet.open, expected_open);
    EXPECT_EQ(packet.occluded_any, expected_open != open);
    closed += std::popcount(open & ~expected_open);
    hinted += packet.has_hint && packet.occluded_any;
  }
  EXPECT_GE(closed, 1500);
  EXPECT_GE(hinted, 200);
  // Rays of different directions are not one packet.
  const Ray mixed[2] = {{{0, 0, 0}, {0, 1, 0}}, {{1, 0, 0}, {0, 1, 1e-300}}};
  EXPECT_FALSE(avx2::ShadowRaysShareDirection(mixed, 2));
  EXPECT_TRUE(avx2::ShadowRaysShareDirection(mixed, 1));
}

}  // namespace
}  // namespace lancer::accel
