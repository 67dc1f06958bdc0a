// Rays walked as a group (Accelerator::IntersectGroup, avx2::ClosestSpheres), or one by one
// but for the planes (IntersectEach, OccludedEach): rays that share nothing, such as the
// mirror rays of neighbouring points, get each ray's own answer.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "accel/accelerator.h"
#include "accel/test_support.h"
#include "accel/wide_avx2.h"

namespace lancer::accel {
namespace {

using lancer::kNoHit;

using test_support::AvailablePaths;
using test_support::DenseScene;
using test_support::FloatValue;
using test_support::OffSurface;

// The mirror rays of the hits of a camera's 4 x 2 pixel blocks, in the blocks' order, as the
// tracer makes them (the origin moved off the surface, the Leaving of the surface), with a
// ray of a random direction and one nearly along the surface now and then.
struct Secondary {
  Ray ray;
  Leaving leaving;
};
std::vector<Secondary> MirrorRays(const Accelerator& accelerator, std::mt19937& rng,
                                  const Vec3& eye) {
  std::normal_distribution<double> gaussian;
  std::vector<Secondary> rays;
  constexpr int kWidth = 64, kHeight = 48;
  for (int by = 0; by < kHeight; by += 2)
    for (int bx = 0; bx < kWidth; bx += 4)
      for (int j = by; j < by + 2; ++j)
        for (int i = bx; i < bx + 4; ++i) {
          const Vec3 direction =
              Normalize({(i - kWidth / 2.0) / kWidth, (j - kHeight / 2.0) / kWidth, 1});
          Hit hit;
          if (!accelerator.Intersect({eye, direction}, 0, kNoHit, &hit)) continue;
          const Vec3 point = eye + direction * hit.t;
          const bool inner = Dot(hit.normal, direction) > 0;
          const Vec3 side = inner ? -hit.normal : hit.normal;
          const Vec3 origin = OffSurface(eye, point, side);
          const Leaving leaving = LeavingSurface(hit, !inner);
          Vec3 out = direction - side * (2 * Dot(direction, side));
          const int kind = (i + 3 * j) % 11;
          if (kind == 0) {
            out = Normalize({gaussian(rng), gaussian(rng), gaussian(rng)});
            if (Dot(out, side) < 0) out = -out;
          } else if (kind == 1) {
            const Vec3 along = out - side * Dot(out, side);
            out = Normalize(along + side * (1e-6 * Length(along)));
          }
          rays.push_back({{origin, out}, kind == 2 ? Leaving{} : leaving});
        }
  return rays;
}

void ExpectSameHit(const Hit& group, const Hit& single, bool normal) {
  EXPECT_EQ(group.t, single.t);
  EXPECT_EQ(group.kind, single.kind);
  EXPECT_EQ(group.index, single.index);
  EXPECT_EQ(group.surface, single.surface);
  EXPECT_EQ(group.material, single.material);
  if (!normal) return;
  EXPECT_EQ(group.normal.x, single.normal.x);
  EXPECT_EQ(group.normal.y, single.normal.y);
  EXPECT_EQ(group.normal.z, single.normal.z);
}

// The rays in groups of 1, 2, ... kPacket, 1, 2, ... rays (the counts a packet's scattered rays
// come in): visit(group, its Leavings, the group's number, the index of its first ray); stops
// at a fatal failure.
template <class Visit>
void InGroups(const std::vector<Secondary>& rays, Visit visit) {
  for (std::size_t first = 0, groups = 0; first < rays.size(); ++groups) {
    const std::size_t count =
        std::min<std::size_t>(1 + groups % Accelerator::kPacket, rays.size() - first);
    Ray group[Accelerator::kPacket];
    Leaving leavings[Accelerator::kPacket];
    for (std::size_t r = 0; r < count; ++r) {
      group[r] = rays[first + r].ray;
      leavings[r] = rays[first + r].leaving;
    }
    visit(std::span<const Ray>(group, count), leavings, groups, first);
    if (testing::Test::HasFatalFailure()) return;
    first += count;
  }
}

// Groups of 1 to 16 mirror rays, from outside the spheres and from among them, get Intersect's
// hits to the last bit, with and without normals, on every path, with and without packets
// (the group walk runs on the AVX paths with packets; the others answer ray by ray).
TEST(Group, MirrorRaysGetTheirOwnHits) {
  std::mt19937 rng(47);
  for (const bool triangles : {false, true}) {
    const shapes::ShapeSet scene = DenseScene(rng, 1200, triangles ? 30 : 0);
    for (const SimdPath simd : AvailablePaths()) {
      for (const bool packets : {true, false}) {
        SCOPED_TRACE(std::string(SimdName(simd)) + (packets ? " packets" : " ray by ray") +
                     (triangles ? " triangles" : ""));
        const Accelerator accelerator(scene,
                                      {.max_leaf_size = 4, .simd = simd, .packets = packets});
        int hits = 0, leaving = 0;
        for (const Vec3& eye : {Vec3{0.5, 0.25, -30}, Vec3{0.3, -0.7, -2}}) {
          const std::vector<Secondary> rays = MirrorRays(accelerator, rng, eye);
          ASSERT_GE(rays.size(), 1000u);
          InGroups(rays, [&](std::span<const Ray> group, const Leaving* leavings,
                             std::size_t groups, std::size_t first) {
            const bool normal = groups % 3 != 0;
            Hit found[Accelerator::kPacket];
            const unsigned bits = accelerator.IntersectGroup(group, leavings, found, normal);
            for (std::size_t r = 0; r < group.size(); ++r) {
              SCOPED_TRACE(first + r);
              leaving += leavings[r].surface != kNoSurface;
              Hit single;
              const bool hit =
                  accelerator.Intersect(group[r], 0, kNoHit, &single, normal, leavings[r]);
              ASSERT_EQ((bits >> r & 1) != 0, hit);
              if (!hit) continue;
              ++hits;
              ExpectSameHit(found[r], single, normal);
            }
            EXPECT_EQ(bits >> group.size(), 0u);
          });
        }
        EXPECT_GE(hits, 1000);
        EXPECT_GE(leaving, 1000);
      }
    }
  }
}

// The group walk itself, on the 8-wide tree: each ray with its own bound (some below the
// nearest sphere, some between two) and its own skipped slot gets ClosestSphere's answer, for
// every group size.
TEST(Group, TheGroupWalkGivesEachRayItsOwnWalksAnswer) {
  if (DetectedSimd() < SimdPath::kAvx2) {
    ADD_FAILURE() << "this processor has no AVX2: the group walk is not tested";
    return;
  }
  std::mt19937 rng(5);
  const shapes::ShapeSet scene = DenseScene(rng, 3000);
  const Accelerator accelerator(scene, {.max_leaf_size = 4, .simd = SimdPath::kAvx2});
  ASSERT_EQ(accelerator.simd(), SimdPath::kAvx2);
  std::normal_distribution<double> gaussian;
  int hits = 0, bounded = 0, skipped = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int count = 1 + trial % 8;
    // Rays from points near one another, in directions spread over a cone or over the sphere.
    const Vec3 base{FloatValue(rng, -9, 9), FloatValue(rng, -9, 9), FloatValue(rng, -9, 9)};
    const double spread = trial % 2 ? 0.2 : 3;
    Ray rays[8];
    double t_max[8];
    std::uint32_t skip[8];
    const Vec3 axis = Normalize({gaussian(rng), gaussian(rng), gaussian(rng)});
    for (int r = 0; r < count; ++r) {
      rays[r] = {base + Vec3{gaussian(rng), gaussian(rng), gaussian(rng)} * 0.3,
                 Normalize(axis + Vec3{gaussian(rng), gaussian(rng), gaussian(rng)} * spread)};
      t_max[r] = r % 3 == 0 ? FloatValue(rng, 0.5, 6) : kNoHit;
      bounded += t_max[r] != kNoHit;
      skip[r] = r % 4 == 1
                    ? static_cast<std::uint32_t>(rng() % (accelerator.sphere_blocks().size() * 4))
                    : kNoSurface;
      skipped += skip[r] != kNoSurface;
    }
    avx2::SphereSlotHit group[8];
    unsigned found = 0;
    avx2::ClosestSpheres(accelerator.sphere_nodes8().data(), accelerator.sphere_blocks().data(),
                         accelerator.sphere_block_ids().data(), rays, count, 0, t_max, skip, group,
                         &found);
    EXPECT_EQ(found >> count, 0u);
    for (int r = 0; r < count; ++r) {
      avx2::SphereSlotHit single;
      const bool hit = avx2::ClosestSphere(accelerator.sphere_nodes8().data(),
                                           accelerator.sphere_blocks().data(),
                                           accelerator.sphere_block_ids().data(), rays[r],
                                           TraversalRay(rays[r]), 0, t_max[r], skip[r], &single);
      ASSERT_EQ((found >> r & 1) != 0, hit) << trial << " " << r;
      if (!hit) continue;
      ++hits;
      EXPECT_EQ(group[r].t, single.t);
      EXPECT_EQ(group[r].slot, single.slot);
    }
  }
  EXPECT_GE(hits, 3000);
  EXPECT_GE(bounded, 3000);
  EXPECT_GE(skipped, 2000);
}

// Rays that share nothing, answered one by one but for the planes, tested two rays at a time
// (IntersectEach, OccludedEach): Intersect's and Occluded's answers to the last bit, for every
// count from 1 to 16 (an odd count leaves a lane of the last pair empty), each ray with its
// Leaving (many start on a plane), among five planes, on every path.
TEST(Each, RaysOneByOneButForThePlanesGetTheirOwnAnswers) {
  std::mt19937 rng(11);
  shapes::ShapeSet scene = DenseScene(rng, 600);
  scene.planes.push_back({Normalize({1, 0.3, -0.2}), 9});
  scene.planes.push_back({{0, 0, 1}, 10.5});
  scene.planes.push_back({Normalize({-0.4, 0.1, 1}), -11});
  std::normal_distribution<double> gaussian;
  for (const SimdPath simd : AvailablePaths()) {
    for (const bool packets : {true, false}) {
      SCOPED_TRACE(std::string(SimdName(simd)) + (packets ? " packets" : " ray by ray"));
      const Accelerator accelerator(scene, {.max_leaf_size = 4, .simd = simd, .packets = packets});
      int plane_hits = 0, sphere_hits = 0, from_planes = 0, blocked = 0, open = 0;
      for (const Vec3& eye : {Vec3{0.5, 0.25, -30}, Vec3{0.3, -0.7, -2}}) {
        std::vector<Secondary> rays = MirrorRays(accelerator, rng, eye);
        ASSERT_GE(rays.size(), 1000u);
        InGroups(rays, [&](std::span<const Ray> group, const Leaving* leavings, std::size_t groups,
                           std::size_t first) {
          const bool normal = groups % 3 != 0;
          Hit found[Accelerator::kPacket];
          const unsigned bits = accelerator.IntersectEach(group, leavings, found, normal);
          EXPECT_EQ(bits >> group.size(), 0u);
          const double t_max = groups % 2 ? kNoHit : FloatValue(rng, 0.5, 20);
          const unsigned shadowed = accelerator.OccludedEach(group, 0, t_max, leavings);
          EXPECT_EQ(shadowed >> group.size(), 0u);
          for (std::size_t r = 0; r < group.size(); ++r) {
            SCOPED_TRACE(first + r);
            from_planes += leavings[r].Plane() != kNoSurface;
            Hit single;
            const bool hit =
                accelerator.Intersect(group[r], 0, kNoHit, &single, normal, leavings[r]);
            ASSERT_EQ((bits >> r & 1) != 0, hit);
            if (hit) {
              (single.kind == ShapeKind::kPlane ? plane_hits : sphere_hits) += 1;
              ExpectSameHit(found[r], single, normal);
            }
            const bool occluded = accelerator.Occluded(group[r], 0, t_max, leavings[r]);
            EXPECT_EQ((shadowed >> r & 1) != 0, occluded);
            (occluded ? blocked : open) += 1;
          }
        });
      }
      EXPECT_GE(plane_hits, 300);
      EXPECT_GE(sphere_hits, 1000);
      EXPECT_GE(from_planes, 100);
      EXPECT_GE(blocked, 1000);
      EXPECT_GE(open, 300);
    }
  }
}

// With a few spheres, every one is tested for eight rays at a time (avx2::ClosestFewSpheres,
// in IntersectEach and IntersectGroup): the mirror rays of an Annex A-like scene (a big sphere,
// small ones before it, a floor; with and without boxes beside them) get Intersect's hits to
// the last bit, for every count from 1 to 16.
TEST(Each, AFewSpheresTestedForEightRaysAtOnceGiveEachRayItsOwnHit) {
  std::mt19937 rng(21);
  for (const int boxes : {0, 1, 2, -1}) {
    // -1: no boxes and no floor either (no plane: the unbounded part ray by ray).
    SCOPED_TRACE(testing::Message() << boxes << " boxes");
    // Annex A's six spheres, which the tree puts in three leaves: the test packs them in two.
    shapes::ShapeSet scene;
    scene.spheres.push_back({{0, 0.5, 12}, 4});
    for (int i = 0; i < 5; ++i) scene.spheres.push_back({{-2.0 + i, -2.4, 7}, 0.4});
    if (boxes >= 0) scene.planes.push_back({Normalize({0, 1, 0.08}), -3});
    for (int i = 0; i < boxes; ++i)
      scene.boxes.push_back({{-3.0 + 6 * i, -1, 6}, {0.6, 0.8, 0.5}, {}});
    const Accelerator accelerator(scene, {});
    ASSERT_TRUE(accelerator.few_spheres());
    EXPECT_EQ(accelerator.sphere_blocks().size(), 3u);
    if (!accelerator.packets()) {
      ADD_FAILURE() << "no AVX2 packets on this processor: the eight-ray test is not tested";
      return;
    }
    std::vector<Secondary> rays;
    for (const Vec3& eye : {Vec3{0.2, 0.4, -6}, Vec3{1, -1, -4}, Vec3{-1, 1.5, -8}, Vec3{0, -2, 0},
                            Vec3{3, 0.2, 2}}) {
      const std::vector<Secondary> more = MirrorRays(accelerator, rng, eye);
      rays.insert(rays.end(), more.begin(), more.end());
    }
    ASSERT_GE(rays.size(), 5000u);
    int sphere_hits = 0, leaving = 0;
    InGroups(rays, [&](std::span<const Ray> group, const Leaving* leavings, std::size_t groups,
                       std::size_t first) {
      const bool normal = groups % 3 != 0;
      Hit each[Accelerator::kPacket], grouped[Accelerator::kPacket];
      const unsigned bits = accelerator.IntersectEach(group, leavings, each, normal);
      EXPECT_EQ(accelerator.IntersectGroup(group, leavings, grouped, normal), bits);
      EXPECT_EQ(bits >> group.size(), 0u);
      for (std::size_t r = 0; r < group.size(); ++r) {
        SCOPED_TRACE(first + r);
        leaving += leavings[r].SphereSlot() != kNoSurface;
        Hit single;
        const bool hit = accelerator.Intersect(group[r], 0, kNoHit, &single, normal, leavings[r]);
        ASSERT_EQ((bits >> r & 1) != 0, hit);
        if (!hit) continue;
        sphere_hits += single.kind == ShapeKind::kSphere;
        ExpectSameHit(each[r], single, normal);
        ExpectSameHit(grouped[r], single, normal);
      }
    });
    // Without the floor, fewer mirror rays come back to a sphere.
    EXPECT_GE(sphere_hits, boxes >= 0 ? 500 : 100);
    EXPECT_GE(leaving, 500);
  }
}

// Rays nearly along a plane, |n.d| on either side of the parallel bound 1e-12 |d|, meet it
// 10^12 away or not at all, one by one or two at a time; a lane past the count is not
// answered for.
TEST(Each, RaysAlongAPlaneMeetItAsOneByOne) {
  std::mt19937 rng(3);
  shapes::ShapeSet scene;
  scene.spheres.push_back({{0, 0, 0}, 1});
  scene.planes.push_back({{0, 0, 1}, 10.5});
  std::normal_distribution<double> gaussian;
  for (const SimdPath simd : AvailablePaths()) {
    SCOPED_TRACE(SimdName(simd));
    const Accelerator accelerator(scene, {.simd = simd});
    int hits = 0, misses = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const int count = 1 + trial % Accelerator::kPacket;
      Ray rays[Accelerator::kPacket];
      bool meets[Accelerator::kPacket];
      for (int r = 0; r < count; ++r) {
        // From z = 9 going up or from z = 12 going down, 1.5 from the plane.
        const double scale[] = {0.5, 0.9, 1.1, 3, 7};
        const double s = scale[(trial + r) % 5];
        Vec3 d{gaussian(rng) * 3, gaussian(rng) * 3, 0};
        const bool below = (trial + r) % 2 == 0;
        d.z = (below ? 1 : -1) * 1e-12 * s * Length(d);
        rays[r] = {{FloatValue(rng, -8, 8), FloatValue(rng, -8, 8), below ? 9.0 : 12.0}, d};
        meets[r] = s > 1;
      }
      Hit found[Accelerator::kPacket];
      Leaving none[Accelerator::kPacket];
      const std::span<const Ray> span(rays, count);
      const unsigned bits = accelerator.IntersectEach(span, none, found);
      const unsigned shadowed = accelerator.OccludedEach(span, 0, kNoHit);
      EXPECT_EQ(bits >> count, 0u);
      EXPECT_EQ(shadowed >> count, 0u);
      for (int r = 0; r < count; ++r) {
        SCOPED_TRACE(r);
        EXPECT_EQ((bits >> r & 1) != 0, meets[r]);
        EXPECT_EQ((shadowed >> r & 1) != 0, meets[r]);
        if (!meets[r]) {
          ++misses;
          continue;
        }
        ++hits;
        EXPECT_EQ(found[r].kind, ShapeKind::kPlane);
        EXPECT_EQ(found[r].t, (rays[r].direction.z > 0 ? 1.5 : -1.5) / rays[r].direction.z);
      }
    }
    EXPECT_GE(hits, 500);
    EXPECT_GE(misses, 500);
  }
}

}  // namespace
}  // namespace lancer::accel
