#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "accel/accelerator.h"
#include "accel/bvh.h"
#include "geometry/rotation.h"

namespace lancer::accel {
namespace {

using shapes::kNoHit;

struct RandomScene {
  std::vector<shapes::Sphere> spheres;
  std::vector<shapes::Box> boxes;
  std::vector<shapes::Plane> planes;
};

// Values exactly representable in float, so that the accelerator's stored spheres equal these.
double FloatValue(std::mt19937& rng, double lo, double hi) {
  return static_cast<float>(std::uniform_real_distribution<double>(lo, hi)(rng));
}

RandomScene MakeScene(std::mt19937& rng, int spheres, int boxes, int planes, double extent) {
  RandomScene scene;
  for (int i = 0; i < spheres; ++i) {
    scene.spheres.push_back({{FloatValue(rng, -extent, extent), FloatValue(rng, -extent, extent),
                              FloatValue(rng, -extent, extent)},
                             FloatValue(rng, 0.01 * extent, 0.05 * extent)});
  }
  for (int i = 0; i < boxes; ++i) {
    const Vec3 angles{FloatValue(rng, 0, 6), FloatValue(rng, 0, 6), FloatValue(rng, 0, 6)};
    scene.boxes.push_back({{FloatValue(rng, -extent, extent), FloatValue(rng, -extent, extent),
                            FloatValue(rng, -extent, extent)},
                           Vec3{FloatValue(rng, 0.01, 0.05), FloatValue(rng, 0.01, 0.05),
                                FloatValue(rng, 0.01, 0.05)} *
                               extent,
                           RotationXYZ(angles)});
  }
  for (int i = 0; i < planes; ++i)
    scene.planes.push_back(
        {Normalize({FloatValue(rng, -1, 1), 1, FloatValue(rng, -1, 1)}), -1.5 * extent});
  return scene;
}

shapes::Ray RandomRay(std::mt19937& rng, double extent) {
  std::normal_distribution<double> gaussian;
  const Vec3 origin{FloatValue(rng, -1.5 * extent, 1.5 * extent),
                    FloatValue(rng, -1.5 * extent, 1.5 * extent),
                    FloatValue(rng, -1.5 * extent, 1.5 * extent)};
  Vec3 direction{gaussian(rng), gaussian(rng), gaussian(rng)};
  // Some rays run exactly along an axis, to exercise zero direction components.
  if (rng() % 8 == 0) direction = Vec3{0, 0, direction.z < 0 ? -1.0 : 1.0};
  return {origin, Normalize(direction)};
}

struct BruteHit {
  double t = kNoHit;
  ShapeKind kind = ShapeKind::kSphere;
  std::uint32_t index = 0;
};

BruteHit BruteForce(const RandomScene& scene, const shapes::Ray& ray, double t_max) {
  BruteHit best;
  best.t = t_max;
  for (std::uint32_t i = 0; i < scene.spheres.size(); ++i) {
    const double t = shapes::IntersectSphere(scene.spheres[i], ray, 0, best.t);
    if (t < best.t) best = {t, ShapeKind::kSphere, i};
  }
  for (std::uint32_t i = 0; i < scene.boxes.size(); ++i) {
    const double t = shapes::IntersectBox(scene.boxes[i], ray, 0, best.t);
    if (t < best.t) best = {t, ShapeKind::kBox, i};
  }
  for (std::uint32_t i = 0; i < scene.planes.size(); ++i) {
    const double t = shapes::IntersectPlane(scene.planes[i], ray, 0, best.t);
    if (t < best.t) best = {t, ShapeKind::kPlane, i};
  }
  if (best.t == t_max) best.t = kNoHit;
  return best;
}

void ExpectAgreesWithBruteForce(int leaf_size, int threads, int spheres, int boxes, int planes,
                                unsigned seed, int min_hits = 300) {
  std::mt19937 rng(seed);
  const double extent = 100;
  const RandomScene scene = MakeScene(rng, spheres, boxes, planes, extent);
  const Accelerator accelerator(scene.spheres, scene.boxes, scene.planes,
                                {.max_leaf_size = leaf_size, .threads = threads});
  int hits = 0;
  for (int r = 0; r < 3000; ++r) {
    const shapes::Ray ray = RandomRay(rng, extent);
    const double t_max = r % 3 == 0 ? 1.0 * extent : kNoHit;
    const BruteHit expected = BruteForce(scene, ray, t_max);
    Hit hit;
    const bool found = accelerator.Intersect(ray, 0, t_max, &hit);
    ASSERT_EQ(found, expected.t != kNoHit) << "ray " << r;
    EXPECT_EQ(accelerator.Occluded(ray, 0, t_max), found) << "ray " << r;
    if (!found) continue;
    ++hits;
    EXPECT_EQ(hit.t, expected.t) << "ray " << r;
    EXPECT_EQ(hit.kind, expected.kind) << "ray " << r;
    EXPECT_EQ(hit.index, expected.index) << "ray " << r;
  }
  // The scene is dense enough for the comparison to mean something.
  EXPECT_GE(hits, min_hits);
}

TEST(Accelerator, ClosestAndAnyHitAgreeWithBruteForceForEveryLeafSize) {
  for (int leaf_size : {1, 2, 4, 8, 16}) {
    SCOPED_TRACE(leaf_size);
    ExpectAgreesWithBruteForce(leaf_size, 1, 2000, 300, 0, 7 + leaf_size);
  }
}

TEST(Accelerator, ParallelBuildAgreesWithBruteForce) {
  ExpectAgreesWithBruteForce(4, 2, 30000, 5000, 0, 11);
  ExpectAgreesWithBruteForce(2, 3, 30000, 0, 0, 12);
}

TEST(Accelerator, PlanesAreTestedBesideTheBvh) { ExpectAgreesWithBruteForce(4, 1, 500, 50, 2, 13); }

TEST(Accelerator, FewShapesAndEmptyScenes) {
  ExpectAgreesWithBruteForce(4, 1, 1, 0, 0, 14, 0);
  ExpectAgreesWithBruteForce(4, 1, 0, 1, 0, 15, 0);
  const Accelerator empty({}, {}, {}, {});
  Hit hit;
  EXPECT_FALSE(empty.Intersect({{0, 0, 0}, {0, 0, 1}}, 0, kNoHit, &hit));
  EXPECT_FALSE(empty.Occluded({{0, 0, 0}, {0, 0, 1}}, 0, kNoHit));
}

TEST(Accelerator, IdenticalSpheresStillBuildAndHit) {
  std::vector<shapes::Sphere> spheres(1000, shapes::Sphere{{0, 0, 5}, 1});
  spheres[500].center = {0, 0, 4.5};
  const Accelerator accelerator(spheres, {}, {}, {});
  Hit hit;
  ASSERT_TRUE(accelerator.Intersect({{0, 0, 0}, {0, 0, 1}}, 0, kNoHit, &hit));
  EXPECT_EQ(hit.index, 500u);
  EXPECT_DOUBLE_EQ(hit.t, 3.5);
}

TEST(Accelerator, ReturnsOutwardNormal) {
  const std::vector<shapes::Sphere> spheres = {{{0, 0, 5}, 1}};
  const Accelerator accelerator(spheres, {}, {}, {});
  Hit hit;
  ASSERT_TRUE(accelerator.Intersect({{0, 0, 0}, {0, 0, 1}}, 0, kNoHit, &hit));
  EXPECT_DOUBLE_EQ(hit.normal.z, -1);
}

TEST(Bvh, EveryPrimitiveIsInExactlyOneLeafInsideItsAncestors) {
  std::mt19937 rng(3);
  std::vector<Aabb> boxes(5000);
  for (Aabb& box : boxes) {
    for (int k = 0; k < 3; ++k) {
      box.lo[k] = std::uniform_real_distribution<float>(-10, 10)(rng);
      box.hi[k] = box.lo[k] + std::uniform_real_distribution<float>(0, 1)(rng);
    }
  }
  const Bvh bvh = Bvh::Build(boxes, {.max_leaf_size = 4, .threads = 2});
  std::vector<int> seen(boxes.size(), 0);
  // Walk with the bounds of the parent, checking containment and leaf sizes.
  struct Item {
    std::uint32_t node;
    int depth;
  };
  std::vector<Item> stack = {{0, 0}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const BvhNode& node = bvh.nodes[item.node];
    ASSERT_LT(item.depth, kMaxDepth);
    if (node.count > 0) {
      EXPECT_LE(node.count, 4);
      for (std::uint32_t i = node.index; i < node.index + node.count; ++i) {
        const Aabb& box = boxes[bvh.order[i]];
        ++seen[bvh.order[i]];
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE(node.lo[k], box.lo[k]);
          EXPECT_GE(node.hi[k], box.hi[k]);
        }
      }
      continue;
    }
    for (std::uint32_t child : {item.node + 1, node.index}) {
      const BvhNode& c = bvh.nodes[child];
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(node.lo[k], c.lo[k]);
        EXPECT_GE(node.hi[k], c.hi[k]);
      }
      stack.push_back({child, item.depth + 1});
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
}

}  // namespace
}  // namespace lancer::accel
