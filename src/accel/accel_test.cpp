#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "accel/accelerator.h"
#include "accel/bvh.h"
#include "geometry/rotation.h"

namespace lancer::accel {
namespace {

using lancer::kNoHit;

using RandomScene = shapes::ShapeSet;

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

Ray RandomRay(std::mt19937& rng, double extent) {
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

BruteHit BruteForce(const RandomScene& scene, const Ray& ray, double t_max) {
  BruteHit best;
  best.t = t_max;
  for (std::uint32_t i = 0; i < scene.spheres.size(); ++i) {
    const double t = shapes::Intersect(scene.spheres[i], ray, 0, best.t);
    if (t < best.t) best = {t, ShapeKind::kSphere, i};
  }
  for (std::uint32_t i = 0; i < scene.boxes.size(); ++i) {
    const double t = shapes::Intersect(scene.boxes[i], ray, 0, best.t);
    if (t < best.t) best = {t, ShapeKind::kBox, i};
  }
  for (std::uint32_t i = 0; i < scene.planes.size(); ++i) {
    const double t = shapes::Intersect(scene.planes[i], ray, 0, best.t);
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
  const Accelerator accelerator(scene, {.max_leaf_size = leaf_size, .threads = threads});
  int hits = 0;
  for (int r = 0; r < 3000; ++r) {
    const Ray ray = RandomRay(rng, extent);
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
  const shapes::ShapeSet nothing;
  const Accelerator empty(nothing, {});
  Hit hit;
  EXPECT_FALSE(empty.Intersect({{0, 0, 0}, {0, 0, 1}}, 0, kNoHit, &hit));
  EXPECT_FALSE(empty.Occluded({{0, 0, 0}, {0, 0, 1}}, 0, kNoHit));
}

TEST(Accelerator, IdenticalSpheresStillBuildAndHit) {
  std::vector<shapes::Sphere> spheres(1000, shapes::Sphere{{0, 0, 5}, 1});
  spheres[500].center = {0, 0, 4.5};
  shapes::ShapeSet shape_set;
  shape_set.spheres = spheres;
  const Accelerator accelerator(shape_set, {});
  Hit hit;
  ASSERT_TRUE(accelerator.Intersect({{0, 0, 0}, {0, 0, 1}}, 0, kNoHit, &hit));
  EXPECT_EQ(hit.index, 500u);
  EXPECT_DOUBLE_EQ(hit.t, 3.5);
}

TEST(Accelerator, ReturnsOutwardNormal) {
  const std::vector<shapes::Sphere> spheres = {{{0, 0, 5}, 1}};
  shapes::ShapeSet shape_set;
  shape_set.spheres = spheres;
  const Accelerator accelerator(shape_set, {});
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

TEST(Accelerator, AgreesWithBruteForceAtHundredThousandSpheres) {
  ExpectAgreesWithBruteForce(4, 2, 100000, 0, 0, 21);
  ExpectAgreesWithBruteForce(3, 1, 100000, 0, 1, 22);
}

// Walks the 4-wide sphere BVH: every sphere is in exactly one leaf, every child box lies
// inside the slot box its parent gives it, leaves' spheres inside their box, unused slots empty.
void ExpectWellFormedBvh4(const std::vector<shapes::Sphere>& spheres, int leaf_size, int threads) {
  shapes::ShapeSet shape_set;
  shape_set.spheres = spheres;
  const Accelerator accelerator(shape_set, {.max_leaf_size = leaf_size, .threads = threads});
  const LargeVector<Bvh4Node>& nodes = accelerator.sphere_nodes();
  const LargeVector<SphereBlock>& blocks = accelerator.sphere_blocks();
  const LargeVector<std::uint32_t>& ids = accelerator.sphere_block_ids();
  ASSERT_FALSE(nodes.empty());
  std::vector<int> seen(spheres.size(), 0);
  std::vector<int> node_visits(nodes.size(), 0);
  std::vector<int> block_visits(blocks.size(), 0);
  struct Item {
    std::uint32_t node;
    int depth;
    Aabb box;  // the slot box the parent gives this node
  };
  Aabb everything;
  for (int k = 0; k < 3; ++k) {
    everything.lo[k] = -std::numeric_limits<float>::infinity();
    everything.hi[k] = std::numeric_limits<float>::infinity();
  }
  std::vector<Item> stack = {{0, 0, everything}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    ASSERT_LT(item.node, nodes.size());
    ASSERT_LT(item.depth, kMaxDepth);
    ++node_visits[item.node];
    const Bvh4Node& node = nodes[item.node];
    ASSERT_GE(node.count, 1u);
    ASSERT_LE(node.count, 4u);
    // An interior node other than a one-leaf root has at least two children.
    if (nodes.size() > 1) {
      EXPECT_GE(node.count, 2u);
    }
    for (std::uint32_t i = 0; i < 4; ++i) {
      Aabb box;
      for (int k = 0; k < 3; ++k) {
        box.lo[k] = node.bounds[k][i];
        box.hi[k] = node.bounds[3 + k][i];
      }
      if (i >= node.count) {
        for (int k = 0; k < 3; ++k) EXPECT_GT(box.lo[k], box.hi[k]);
        continue;
      }
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(item.box.lo[k], box.lo[k]);
        EXPECT_GE(item.box.hi[k], box.hi[k]);
      }
      const std::uint32_t child = node.child[i];
      if ((child & kBvh4Leaf) == 0) {
        stack.push_back({child, item.depth + 1, box});
        continue;
      }
      const std::uint32_t b = child & ~kBvh4Leaf;
      ASSERT_LT(b, blocks.size());
      ++block_visits[b];
      for (int lane = 0; lane < 4; ++lane) {
        if (std::isnan(blocks[b].x[lane])) continue;
        const std::uint32_t id = ids[b * 4 + lane];
        ASSERT_LT(id, spheres.size());
        ++seen[id];
        const PackedSphere s = Pack(spheres[id]);
        const float centre[3] = {s.x, s.y, s.z};
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE(box.lo[k], centre[k] - s.radius);
          EXPECT_GE(box.hi[k], centre[k] + s.radius);
        }
      }
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
  for (int count : node_visits) EXPECT_EQ(count, 1);
  for (int count : block_visits) EXPECT_EQ(count, 1);
}

TEST(Bvh4, EverySphereInExactlyOneLeafAndChildBoxesInsideParents) {
  for (int count : {1, 3, 4, 5, 17, 1000, 100000}) {
    SCOPED_TRACE(count);
    std::mt19937 rng(count);
    std::vector<shapes::Sphere> spheres;
    for (int i = 0; i < count; ++i)
      spheres.push_back(
          {{FloatValue(rng, -50, 50), FloatValue(rng, -50, 50), FloatValue(rng, -50, 50)},
           FloatValue(rng, 0.1, 2)});
    for (int leaf_size : {1, 4}) ExpectWellFormedBvh4(spheres, leaf_size, 2);
  }
}

}  // namespace
}  // namespace lancer::accel
