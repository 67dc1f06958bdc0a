// Rays walked as a group (Accelerator::IntersectGroup, avx2::ClosestSpheres): rays that share
// nothing, such as the mirror rays of neighbouring points, get each ray's own answer.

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
        int hits = 0, groups = 0, leaving = 0;
        for (const Vec3& eye : {Vec3{0.5, 0.25, -30}, Vec3{0.3, -0.7, -2}}) {
          const std::vector<Secondary> rays = MirrorRays(accelerator, rng, eye);
          ASSERT_GE(rays.size(), 1000u);
          for (std::size_t first = 0; first < rays.size(); ++groups) {
            const std::size_t count =
                std::min<std::size_t>(1 + groups % Accelerator::kPacket, rays.size() - first);
            Ray group[Accelerator::kPacket];
            Leaving leavings[Accelerator::kPacket];
            for (std::size_t r = 0; r < count; ++r) {
              group[r] = rays[first + r].ray;
              leavings[r] = rays[first + r].leaving;
              leaving += leavings[r].surface != kNoSurface;
            }
            const bool normal = groups % 3 != 0;
            Hit found[Accelerator::kPacket];
            const unsigned bits = accelerator.IntersectGroup(std::span<const Ray>(group, count),
                                                             leavings, found, normal);
            for (std::size_t r = 0; r < count; ++r) {
              SCOPED_TRACE(first + r);
              Hit single;
              const bool hit =
                  accelerator.Intersect(group[r], 0, kNoHit, &single, normal, leavings[r]);
              ASSERT_EQ((bits >> r & 1) != 0, hit);
              if (!hit) continue;
              ++hits;
              ExpectSameHit(found[r], single, normal);
            }
            EXPECT_EQ(bits >> count, 0u);
            first += count;
          }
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

}  // namespace
}  // namespace lancer::accel
