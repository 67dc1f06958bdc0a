#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <random>
#include <span>
#include <vector>

#include "accel/accelerator.h"
#include "accel/packet_avx2.h"
#include "accel/packet_avx512.h"
#include "accel/test_support.h"
#include "geometry/rotation.h"

namespace lancer::accel {
namespace {

using test_support::FloatValue;

Vec3 FloatPoint(std::mt19937& rng, double extent) {
  return {FloatValue(rng, -extent, extent), FloatValue(rng, -extent, extent),
          FloatValue(rng, -extent, extent)};
}

// Spheres (one in eight put twice, so that some hits are ties), a floor, boxes and triangles.
shapes::ShapeSet MakeScene(std::mt19937& rng, int spheres) {
  shapes::ShapeSet scene;
  for (int i = 0; i < spheres; ++i) {
    const shapes::Sphere s{FloatPoint(rng, 20), FloatValue(rng, 0.2, 1.5),
                           static_cast<std::uint32_t>(i % 3)};
    scene.spheres.push_back(s);
    if (i % 8 == 0) scene.spheres.push_back(s);
  }
  std::shuffle(scene.spheres.begin(), scene.spheres.end(), rng);
  scene.planes.push_back({Normalize({0.1, 1, 0.05}), -18});
  for (int i = 0; i < 20; ++i)
    scene.boxes.push_back({FloatPoint(rng, 20), Vec3{1, 0.5, 2}, RotationXYZ({0.3, 0.2, 0.1})});
  for (int i = 0; i < 20; ++i) {
    const Vec3 a = FloatPoint(rng, 20);
    scene.triangles.push_back({a, a + Vec3{2, 0, 0}, a + Vec3{0, 2, 1}});
  }
  return scene;
}

Vec3 Jitter(std::mt19937& rng, const Vec3& direction, double amount) {
  std::normal_distribution<double> gaussian;
  return Normalize(direction + Vec3{gaussian(rng), gaussian(rng), gaussian(rng)} * amount);
}

// A direction from `origin` that grazes the sphere (tangent to it, up to rounding).
Vec3 Grazing(std::mt19937& rng, const Vec3& origin, const shapes::Sphere& sphere) {
  const Vec3 to_centre = sphere.center - origin;
  const double distance = Length(to_centre);
  const Vec3 axis = to_centre / distance;
  const Vec3 side = Normalize(Cross(axis, Jitter(rng, axis, 1)));
  const double sine = std::min(1.0, sphere.radius / distance), cosine = std::sqrt(1 - sine * sine);
  return Normalize(axis * cosine + side * sine);
}

// Eight rays (or `size`) of one of several kinds: coherent packets (from one point, a small cone,
// aimed at a sphere), rays grazing a sphere, rays from inside a sphere, a wide fan of one octant,
// rays that miss everything; and packets the walk must refuse (mixed octants, several
// origins), which go one ray at a time.
std::vector<Ray> MakePacket(std::mt19937& rng, const shapes::ShapeSet& scene, int kind,
                            int size = 8) {
  const shapes::Sphere& target = scene.spheres[rng() % scene.spheres.size()];
  Vec3 origin = FloatPoint(rng, 30);
  if (kind == 2) origin = target.center;
  const Vec3 aim = Normalize(target.center - origin + Vec3{1e-3, 0, 0});
  std::vector<Ray> rays;
  for (int r = 0; r < size; ++r) {
    Vec3 direction;
    switch (kind) {
      case 0:
        direction = Jitter(rng, aim, 0.004);
        break;
      case 1:
        direction = Jitter(rng, Grazing(rng, origin, target), 1e-12);
        break;
      case 2:
        direction = Jitter(rng, Vec3{0.3, -0.2, 1}, 0.05);
        break;
      case 3:
        direction = Normalize(Jitter(rng, aim, 0.3) + aim * 2);
        break;
      case 4:
        direction = Jitter(rng, Normalize(origin), 0.002);
        break;
      case 5:
        direction = Jitter(rng, aim, 1);
        break;
      default:
        direction = aim;
        origin = origin + Vec3{0, 1e-3 * r, 0};
    }
    rays.push_back({origin, direction});
  }
  // Some rays run exactly along an axis (zero direction components).
  if (kind == 0 && rng() % 4 == 0) {
    for (Ray& ray : rays) ray.direction = {0, 0, 1};
  }
  return rays;
}

void ExpectSameHits(const Accelerator& accelerator, std::span<const Ray> rays, double t_min,
                    double t_max) {
  Hit hits[Accelerator::kPacket];
  const unsigned found = accelerator.IntersectPacket(rays, t_min, t_max, hits);
  for (std::size_t r = 0; r < rays.size(); ++r) {
    SCOPED_TRACE(r);
    Hit expected;
    const bool expected_found = accelerator.Intersect(rays[r], t_min, t_max, &expected);
    ASSERT_EQ((found >> r & 1) != 0, expected_found);
    if (!expected_found) continue;
    EXPECT_EQ(hits[r].t, expected.t);
    EXPECT_EQ(hits[r].kind, expected.kind);
    EXPECT_EQ(hits[r].index, expected.index);
    EXPECT_EQ(hits[r].material, expected.material);
    EXPECT_EQ(hits[r].normal, expected.normal);
  }
  EXPECT_EQ(found >> rays.size(), 0u);
}

// Packets of every kind, of 1 to 8 rays, with and without bounds on t, through the 8-wide
// tree and the 4-wide one: every hit is the single-ray hit (distance, shape, normal, material),
// every miss a miss, and the coherent kinds were walked as packets.
void ExpectPacketsAgree(const Accelerator& accelerator, const shapes::ShapeSet& scene,
                        unsigned seed) {
  ASSERT_TRUE(accelerator.packets());
  std::mt19937 rng(seed);
  int walked = 0, refused = 0, sphere_hits = 0;
  for (int p = 0; p < 1400; ++p) {
    const int kind = p % 7;
    SCOPED_TRACE(::testing::Message() << "packet " << p << ", kind " << kind);
    const std::vector<Ray> all = MakePacket(rng, scene, kind);
    const std::span<const Ray> rays = std::span(all).first(p % 5 == 0 ? 1 + p % 8 : 8);
    const double t_min = p % 3 == 1 ? 0.5 : 0, t_max = p % 4 == 3 ? 25 : kNoHit;
    ExpectSameHits(accelerator, rays, t_min, t_max);
    avx2::SpherePacket packet(rays.data(), static_cast<int>(rays.size()), t_min);
    std::fill(packet.closest, packet.closest + rays.size(), t_max);
    const bool packed = accelerator.simd() >= SimdPath::kAvx2
                            ? avx2::ClosestPacket(accelerator.sphere_nodes8().data(),
                                                  accelerator.sphere_blocks().data(),
                                                  accelerator.sphere_block_ids().data(), packet)
                            : avx2::ClosestPacket(accelerator.sphere_nodes().data(),
                                                  accelerator.sphere_blocks().data(),
                                                  accelerator.sphere_block_ids().data(), packet);
    (packed ? walked : refused) += 1;
    sphere_hits += std::popcount(packet.found);
  }
  EXPECT_GE(walked, 900);
  EXPECT_GE(refused, 150);
  EXPECT_GE(sphere_hits, 2000);
}

TEST(Accelerator, PacketHitsAreTheSingleRayHitsOnTheEightWideTree) {
  if (DetectedSimd() < SimdPath::kAvx2) {
    GTEST_FAIL() << "this processor has no AVX2";
  }
  std::mt19937 rng(21);
  const shapes::ShapeSet scene = MakeScene(rng, 3000);
  const Accelerator accelerator(scene, {.simd = SimdPath::kAvx2});
  ASSERT_EQ(accelerator.simd(), SimdPath::kAvx2);
  ExpectPacketsAgree(accelerator, scene, 22);
}

TEST(Accelerator, PacketHitsAreTheSingleRayHitsOnTheFourWideTree) {
  if (DetectedSimd() < SimdPath::kAvx2) {
    GTEST_FAIL() << "this processor has no AVX2";
  }
  std::mt19937 rng(23);
  shapes::ShapeSet scene = MakeScene(rng, 14);
  // 16 spheres (two put twice): a 4-wide tree, walked by packets all the same.
  const Accelerator accelerator(scene, {});
  if (SimdForced()) GTEST_SKIP() << "LANCER_SIMD decides the tree";
  ASSERT_EQ(accelerator.simd(), SimdPath::kSse2);
  ExpectPacketsAgree(accelerator, scene, 24);
}

// Packets only on the AVX2 path, and only when asked for.
TEST(Accelerator, PacketsRunOnlyWhereAskedAndAvailable) {
  shapes::ShapeSet scene;
  for (int i = 0; i < 40; ++i) scene.spheres.push_back({{1.0 * i, 0, 5}, 0.4});
  EXPECT_FALSE(Accelerator(scene, {.simd = SimdPath::kSse2}).packets());
  EXPECT_FALSE(Accelerator(scene, {.simd = SimdPath::kAvx2, .packets = false}).packets());
  EXPECT_EQ(Accelerator(scene, {.simd = SimdPath::kAvx2}).packets(),
            DetectedSimd() >= SimdPath::kAvx2 && PacketsEnabled());
  // Without packets IntersectPacket still answers, one ray at a time.
  const Accelerator single(scene, {.simd = SimdPath::kSse2});
  const Ray rays[3] = {{{0, 0, 0}, {0, 0, 1}}, {{0, 0, 0}, {0, 0, -1}}, {{3, 0, 0}, {0, 0, 1}}};
  Hit hits[3];
  EXPECT_EQ(single.IntersectPacket(rays, 0, kNoHit, hits), 0b101u);
  EXPECT_EQ(hits[0].index, 0u);
  EXPECT_NEAR(hits[0].t, 5 - static_cast<double>(0.4f), 1e-12);
  EXPECT_EQ(hits[2].index, 3u);
}

}  // namespace
}  // namespace lancer::accel

namespace lancer::accel {
namespace {

// The AVX-512 walk of packets of up to 16 rays (packet_avx512.cpp), through the accelerator
// and directly: every hit is the single-ray hit (distance, shape, normal, material), every miss
// a miss, for packets of every kind (coherent, grazing, from inside, wide fans, misses, refused
// ones), of 1 to 16 rays, with and without bounds on t, among spheres put twice (ties).
// The kernel alone is checked against the single-ray walk of the scene's spheres alone.
void ExpectSixteenRayPacketsAgree(const Accelerator& accelerator, const shapes::ShapeSet& scene,
                                  const BuildOptions& options, unsigned seed) {
  ASSERT_TRUE(accelerator.packets16());
  shapes::ShapeSet sphere_scene;
  sphere_scene.spheres = scene.spheres;
  const Accelerator spheres(sphere_scene, options);
  ASSERT_EQ(spheres.simd(), accelerator.simd());
  std::mt19937 rng(seed);
  int walked = 0, refused = 0, sphere_hits = 0, upper_half = 0;
  for (int p = 0; p < 1400; ++p) {
    const int kind = p % 7;
    SCOPED_TRACE(::testing::Message() << "packet " << p << ", kind " << kind);
    const std::vector<Ray> all = MakePacket(rng, scene, kind, avx512::kPacketSize);
    const std::span<const Ray> rays = std::span(all).first(p % 5 == 0 ? 1 + p % 16 : 16);
    const double t_min = p % 3 == 1 ? 0.5 : 0, t_max = p % 4 == 3 ? 25 : kNoHit;
    ExpectSameHits(accelerator, rays, t_min, t_max);
    // The kernel alone: its distances and slots are the single-ray walk's.
    avx512::SpherePacket packet(rays.data(), static_cast<int>(rays.size()), t_min);
    std::fill(packet.closest, packet.closest + rays.size(), t_max);
    const bool packed =
        spheres.simd() >= SimdPath::kAvx2
            ? avx512::ClosestPacket(spheres.sphere_nodes8().data(), spheres.sphere_blocks().data(),
                                    spheres.sphere_block_ids().data(), packet)
            : avx512::ClosestPacket(spheres.sphere_nodes().data(), spheres.sphere_blocks().data(),
                                    spheres.sphere_block_ids().data(), packet);
    (packed ? walked : refused) += 1;
    for (std::size_t r = 0; packed && r < rays.size(); ++r) {
      Hit expected;
      const bool hit = spheres.Intersect(rays[r], t_min, t_max, &expected, false);
      ASSERT_EQ((packet.found >> r & 1) != 0, hit) << "ray " << r;
      if (!hit) continue;
      EXPECT_EQ(packet.closest[r], expected.t) << "ray " << r;
      EXPECT_EQ(spheres.sphere_block_ids()[packet.slot[r]], expected.index) << "ray " << r;
      upper_half += r >= 8;
    }
    if (packed) sphere_hits += std::popcount(packet.found);
  }
  // Kinds 0-4 make one frustum (a few fans of kind 3 and 5 straddle an axis), 6 never does.
  EXPECT_GE(walked, 850);
  EXPECT_GE(refused, 300);
  EXPECT_GE(sphere_hits, 4000);
  EXPECT_GE(upper_half, 2000);  // rays 8..15 too
}

// A processor without AVX-512 falls back: no 16-ray packets, the AVX2 path (or SSE2).
void ExpectNoAvx512(const shapes::ShapeSet& scene) {
  const Accelerator accelerator(scene, {.simd = SimdPath::kAvx512});
  EXPECT_EQ(accelerator.simd(), DetectedSimd());
  EXPECT_LT(accelerator.simd(), SimdPath::kAvx512);
  EXPECT_FALSE(accelerator.packets16());
  EXPECT_EQ(accelerator.packets(), DetectedSimd() == SimdPath::kAvx2 && PacketsEnabled());
}

TEST(Accelerator, SixteenRayPacketHitsAreTheSingleRayHitsOnTheEightWideTree) {
  std::mt19937 rng(31);
  const shapes::ShapeSet scene = MakeScene(rng, 3000);
  if (DetectedSimd() < SimdPath::kAvx512) return ExpectNoAvx512(scene);
  const BuildOptions options{.simd = SimdPath::kAvx512};
  const Accelerator accelerator(scene, options);
  ASSERT_EQ(accelerator.simd(), SimdPath::kAvx512);
  ASSERT_FALSE(accelerator.sphere_nodes8().empty());
  ExpectSixteenRayPacketsAgree(accelerator, scene, options, 32);
}

TEST(Accelerator, SixteenRayPacketHitsAreTheSingleRayHitsOnTheFourWideTree) {
  std::mt19937 rng(33);
  const shapes::ShapeSet scene = MakeScene(rng, 14);
  if (DetectedSimd() < SimdPath::kAvx512) return ExpectNoAvx512(scene);
  // 16 spheres (two put twice): a 4-wide tree unless LANCER_SIMD forces the 8-wide one,
  // walked by 16-ray packets all the same.
  const Accelerator accelerator(scene, {});
  if (!SimdForced()) {
    ASSERT_EQ(accelerator.simd(), SimdPath::kSse2);
    ASSERT_FALSE(accelerator.sphere_nodes().empty());
  }
  if (DefaultSimd() < SimdPath::kAvx512) {
    // LANCER_SIMD asks for a narrower path: the packets are not 16 wide.
    EXPECT_FALSE(accelerator.packets16());
    return;
  }
  ExpectSixteenRayPacketsAgree(accelerator, scene, {}, 34);
}

// 16-ray packets on the AVX-512 path only, and only when asked for; the AVX2 path walks the
// same 16 rays 8 at a time, with the same hits.
TEST(Accelerator, SixteenRayPacketsRunOnlyOnTheAvx512Path) {
  std::mt19937 rng(35);
  const shapes::ShapeSet scene = MakeScene(rng, 500);
  EXPECT_FALSE(Accelerator(scene, {.simd = SimdPath::kAvx2}).packets16());
  EXPECT_FALSE(Accelerator(scene, {.simd = SimdPath::kSse2}).packets16());
  EXPECT_FALSE(Accelerator(scene, {.simd = SimdPath::kAvx512, .packets = false}).packets16());
  EXPECT_EQ(Accelerator(scene, {.simd = SimdPath::kAvx512}).packets16(),
            DetectedSimd() == SimdPath::kAvx512 && PacketsEnabled());
  const Accelerator eight(scene, {.simd = SimdPath::kAvx2});
  const Accelerator sixteen(scene, {.simd = SimdPath::kAvx512});
  for (int p = 0; p < 200; ++p) {
    SCOPED_TRACE(p);
    const std::vector<Ray> rays = MakePacket(rng, scene, p % 7, Accelerator::kPacket);
    Hit a[Accelerator::kPacket], b[Accelerator::kPacket];
    const unsigned found = eight.IntersectPacket(rays, 0, kNoHit, a);
    ASSERT_EQ(sixteen.IntersectPacket(rays, 0, kNoHit, b), found);
    for (int r = 0; r < Accelerator::kPacket; ++r) {
      if ((found >> r & 1) == 0) continue;
      EXPECT_EQ(a[r].t, b[r].t);
      EXPECT_EQ(a[r].index, b[r].index);
      EXPECT_EQ(a[r].normal, b[r].normal);
    }
  }
}

// DefaultSimd()'s rule: LANCER_SIMD's path where the processor has it, else the widest below it
// (avx512 falls back to avx2, then sse2); unset, the widest the processor has.
TEST(Simd, ForcedPathsFallBackToWhatTheProcessorHas) {
  using enum SimdPath;
  EXPECT_EQ(ChooseSimd(kAvx512, kAvx512), kAvx512);
  EXPECT_EQ(ChooseSimd(kAvx512, kAvx2), kAvx2);
  EXPECT_EQ(ChooseSimd(kAvx512, kSse2), kSse2);
  EXPECT_EQ(ChooseSimd(kAvx2, kAvx512), kAvx2);
  EXPECT_EQ(ChooseSimd(kAvx2, kSse2), kSse2);
  EXPECT_EQ(ChooseSimd(kSse2, kAvx512), kSse2);
  EXPECT_EQ(ChooseSimd(std::nullopt, kAvx512), kAvx512);
  EXPECT_EQ(ChooseSimd(std::nullopt, kAvx2), kAvx2);
  const char* forced = std::getenv("LANCER_SIMD");
  EXPECT_EQ(DefaultSimd(),
            ChooseSimd(forced != nullptr ? ParseSimd(forced) : std::nullopt, DetectedSimd()));
  EXPECT_EQ(SimdForced(), forced != nullptr && ParseSimd(forced).has_value());
}

// kAvx512 exactly where libgcc's own cpuid check (which also asks the system, XGETBV, whether
// it saves the ZMM registers) finds AVX-512 F, BW, DQ and VL; kAvx2 where it finds AVX2 only.
TEST(Simd, AvxFiveTwelveIsDetectedWhereTheProcessorHasIt) {
  const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  const SimdPath expected = avx512                           ? SimdPath::kAvx512
                            : __builtin_cpu_supports("avx2") ? SimdPath::kAvx2
                                                             : SimdPath::kSse2;
  EXPECT_EQ(DetectedSimd(), expected);
}

}  // namespace
}  // namespace lancer::accel
