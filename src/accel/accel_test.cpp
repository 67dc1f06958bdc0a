#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "accel/accelerator.h"
#include "accel/bvh.h"
#include "accel/test_support.h"
#include "geometry/rotation.h"

namespace lancer::accel {
namespace {

using lancer::kNoHit;

using RandomScene = shapes::ShapeSet;

using test_support::AvailablePaths;
using test_support::FloatValue;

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

// Intersect and Occluded of ray number r against its brute-force answer; *found: whether
// Intersect found a hit (in *hit).
void ExpectBruteForceAnswer(const Accelerator& accelerator, const Ray& ray, double t_max,
                            const BruteHit& expected, int r, Hit* hit, bool* found) {
  *found = accelerator.Intersect(ray, 0, t_max, hit);
  ASSERT_EQ(*found, expected.t != kNoHit) << "ray " << r;
  EXPECT_EQ(accelerator.Occluded(ray, 0, t_max), *found) << "ray " << r;
  if (!*found) return;
  EXPECT_EQ(hit->t, expected.t) << "ray " << r;
  EXPECT_EQ(hit->kind, expected.kind) << "ray " << r;
  EXPECT_EQ(hit->index, expected.index) << "ray " << r;
}

// Every third ray of the brute-force comparisons stops at `extent`, the others go on.
double TMax(int ray, double extent) { return ray % 3 == 0 ? 1.0 * extent : kNoHit; }

void ExpectAgreesWithBruteForce(int leaf_size, int threads, int spheres, int boxes, int planes,
                                unsigned seed, int min_hits = 300) {
  std::mt19937 rng(seed);
  const double extent = 100;
  const RandomScene scene = MakeScene(rng, spheres, boxes, planes, extent);
  std::vector<Ray> rays;
  for (int r = 0; r < 3000; ++r) rays.push_back(RandomRay(rng, extent));
  // The brute-force answers once (they are most of the test's time, under the sanitizers too).
  std::vector<BruteHit> answers;
  for (int r = 0; r < 3000; ++r) answers.push_back(BruteForce(scene, rays[r], TMax(r, extent)));
  // Every walk this processor runs: the SSE2 4-wide trees and the AVX2 8-wide ones.
  for (const SimdPath simd : AvailablePaths()) {
    SCOPED_TRACE(SimdName(simd));
    const Accelerator accelerator(scene,
                                  {.max_leaf_size = leaf_size, .threads = threads, .simd = simd});
    ASSERT_EQ(accelerator.simd(), simd);
    int hits = 0;
    for (int r = 0; r < 3000; ++r) {
      const Ray& ray = rays[r];
      const double t_max = TMax(r, extent);
      Hit hit;
      bool found;
      ExpectBruteForceAnswer(accelerator, ray, t_max, answers[r], r, &hit, &found);
      ASSERT_FALSE(testing::Test::HasFatalFailure());
      hits += found;
    }
    // The scene is dense enough for the comparison to mean something.
    EXPECT_GE(hits, min_hits);
  }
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

// Up to kFewSphereBlocks blocks, and no path asked for, single rays test every sphere instead
// of walking the tree (in blocks packed full, not the tree's leaves): the brute-force answers
// still, with boxes and planes beside them, and for rays that leave a sphere (its slot
// skipped) those of the tree's walk, down to the block slot of the sphere hit.
TEST(Accelerator, AFewSpheresAreTestedWithoutAWalk) {
  for (const int spheres : {1, 3, 6, 9, 16}) {
    for (const int others : {0, 1}) {
      SCOPED_TRACE(testing::Message() << spheres << " spheres, others " << others);
      std::mt19937 rng(40 + spheres + others);
      const double extent = 10;
      const RandomScene scene = MakeScene(rng, spheres, 3 * others, others, extent);
      const Accelerator few(scene, {});
      const Accelerator walked(scene, {.simd = SimdPath::kSse2});
      ASSERT_FALSE(walked.few_spheres());
      // Sixteen spheres may need more than four blocks; fewer always fit.
      if (spheres <= 9) {
        ASSERT_TRUE(few.few_spheres());
      }
      int hits = 0;
      for (int r = 0; r < 4000; ++r) {
        // Aimed at a sphere: a random ray of this few shapes would mostly miss.
        const shapes::Sphere& target = scene.spheres[rng() % scene.spheres.size()];
        const Ray wild = RandomRay(rng, extent);
        const Ray ray{wild.origin,
                      Normalize(target.center + wild.direction * target.radius - wild.origin)};
        const double t_max = TMax(r, extent);
        Hit hit;
        bool found;
        ExpectBruteForceAnswer(few, ray, t_max, BruteForce(scene, ray, t_max), r, &hit, &found);
        ASSERT_FALSE(testing::Test::HasFatalFailure());
        if (!found) continue;
        ++hits;
        if (hit.kind != ShapeKind::kSphere) continue;
        // On to the far side of the sphere hit, out of it: the same hit as the walk's.
        const Vec3 out = ray.At(hit.t) + ray.direction * (2 * scene.spheres[hit.index].radius);
        const Ray on{ray.At(hit.t), Normalize(out - scene.spheres[hit.index].center)};
        const Leaving leaving = LeavingSurface(hit, true);
        Hit from_few, from_walk;
        const bool few_found = few.Intersect(on, 0, kNoHit, &from_few, true, leaving);
        ASSERT_EQ(few_found, walked.Intersect(on, 0, kNoHit, &from_walk, true, leaving));
        EXPECT_EQ(few.Occluded(on, 0, kNoHit, leaving), few_found) << "ray " << r;
        if (!few_found) continue;
        EXPECT_EQ(from_few.t, from_walk.t) << "ray " << r;
        EXPECT_EQ(from_few.index, from_walk.index) << "ray " << r;
        EXPECT_EQ(from_few.surface, from_walk.surface) << "ray " << r;  // the same block slot
      }
      EXPECT_GE(hits, 1000);
    }
  }
}

TEST(Accelerator, IdenticalSpheresStillBuildAndHit) {
  std::vector<shapes::Sphere> spheres(1000, shapes::Sphere{{0, 0, 5}, 1});
  spheres[500].center = {0, 0, 4.5};
  shapes::ShapeSet shape_set;
  shape_set.spheres.assign(spheres.begin(), spheres.end());
  const Accelerator accelerator(shape_set, {});
  Hit hit;
  ASSERT_TRUE(accelerator.Intersect({{0, 0, 0}, {0, 0, 1}}, 0, kNoHit, &hit));
  EXPECT_EQ(hit.index, 500u);
  EXPECT_DOUBLE_EQ(hit.t, 3.5);
}

TEST(Accelerator, ReturnsOutwardNormal) {
  const std::vector<shapes::Sphere> spheres = {{{0, 0, 5}, 1}};
  shapes::ShapeSet shape_set;
  shape_set.spheres.assign(spheres.begin(), spheres.end());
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

// Walks the wide sphere BVH (Bvh4Node or Bvh8Node): every sphere is in exactly one leaf, every
// child box lies inside the slot box its parent gives it, leaves' spheres inside their box,
// unused slots empty.
template <class Node>
void ExpectWellFormedWideBvh(const std::vector<shapes::Sphere>& spheres, int leaf_size,
                             int threads) {
  constexpr std::uint32_t kWidth = sizeof(Node::child) / sizeof(Node::child[0]);
  constexpr bool kEight = kWidth == 8;
  shapes::ShapeSet shape_set;
  shape_set.spheres.assign(spheres.begin(), spheres.end());
  const Accelerator accelerator(shape_set, {.max_leaf_size = leaf_size,
                                            .threads = threads,
                                            .simd = kEight ? SimdPath::kAvx2 : SimdPath::kSse2});
  const LargeVector<Node>* nodes_of = nullptr;
  if constexpr (kEight) {
    nodes_of = &accelerator.sphere_nodes8();
  } else {
    nodes_of = &accelerator.sphere_nodes();
  }
  const LargeVector<Node>& nodes = *nodes_of;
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
    const Node& node = nodes[item.node];
    ASSERT_GE(node.count, 1u);
    ASSERT_LE(node.count, kWidth);
    // An interior node other than a one-leaf root has at least two children.
    if (nodes.size() > 1) {
      EXPECT_GE(node.count, 2u);
    }
    for (std::uint32_t i = 0; i < kWidth; ++i) {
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
    for (int leaf_size : {1, 4}) ExpectWellFormedWideBvh<Bvh4Node>(spheres, leaf_size, 2);
  }
}

TEST(Bvh8, EverySphereInExactlyOneLeafAndChildBoxesInsideParents) {
  ASSERT_GE(DetectedSimd(), SimdPath::kAvx2) << "the 8-wide walks need AVX2";
  for (int count : {1, 3, 4, 5, 17, 1000, 100000}) {
    SCOPED_TRACE(count);
    std::mt19937 rng(count);
    std::vector<shapes::Sphere> spheres;
    for (int i = 0; i < count; ++i)
      spheres.push_back(
          {{FloatValue(rng, -50, 50), FloatValue(rng, -50, 50), FloatValue(rng, -50, 50)},
           FloatValue(rng, 0.1, 2)});
    for (int leaf_size : {1, 4}) ExpectWellFormedWideBvh<Bvh8Node>(spheres, leaf_size, 2);
  }
}

// Coincident spheres (the same sphere put twice, in another colour) and coincident triangles
// give exactly equal distances: every walk picks the shape put first, whatever order it
// reaches the leaves in.
TEST(Accelerator, EqualDistancesGiveTheSameShapeOnEveryPath) {
  std::mt19937 rng(5);
  shapes::ShapeSet shape_set;
  for (int i = 0; i < 3000; ++i) {
    const shapes::Sphere s{
        {FloatValue(rng, -20, 20), FloatValue(rng, -20, 20), FloatValue(rng, -20, 20)},
        FloatValue(rng, 0.5, 2)};
    shape_set.spheres.push_back(s);
    shape_set.spheres.push_back(s);
  }
  std::shuffle(shape_set.spheres.begin(), shape_set.spheres.end(), rng);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 a{FloatValue(rng, -20, 20), FloatValue(rng, -20, 20), FloatValue(rng, -20, 20)};
    const shapes::Triangle t{a, a + Vec3{FloatValue(rng, 1, 3), 0, 0},
                             a + Vec3{0, FloatValue(rng, 1, 3), FloatValue(rng, -1, 1)}};
    shape_set.triangles.push_back(t);
    shape_set.triangles.push_back(t);
  }
  const std::vector<SimdPath> paths = AvailablePaths();
  std::vector<std::unique_ptr<Accelerator>> accelerators;
  for (const SimdPath simd : paths)
    accelerators.push_back(std::make_unique<Accelerator>(shape_set, BuildOptions{.simd = simd}));
  int hits = 0;
  for (int r = 0; r < 3000; ++r) {
    const Ray ray = RandomRay(rng, 20);
    Hit first;
    const bool found = accelerators[0]->Intersect(ray, 0, kNoHit, &first);
    hits += found;
    for (std::size_t p = 1; p < paths.size(); ++p) {
      Hit hit;
      ASSERT_EQ(accelerators[p]->Intersect(ray, 0, kNoHit, &hit), found) << "ray " << r;
      if (!found) continue;
      EXPECT_EQ(hit.t, first.t) << "ray " << r;
      EXPECT_EQ(hit.kind, first.kind) << "ray " << r;
      EXPECT_EQ(hit.index, first.index) << "ray " << r;
      EXPECT_EQ(hit.normal, first.normal) << "ray " << r;
    }
    // Each sphere hit is a tie with the sphere's twin; the one put first is the answer.
    if (found && first.kind == ShapeKind::kSphere) {
      int twins = 0;
      std::uint32_t lowest = ~0u;
      for (std::uint32_t i = 0; i < shape_set.spheres.size(); ++i) {
        if (shapes::Intersect(shape_set.spheres[i], ray, 0, kNoHit) != first.t) continue;
        ++twins;
        lowest = std::min(lowest, i);
      }
      EXPECT_GE(twins, 2) << "ray " << r;
      EXPECT_EQ(first.index, lowest) << "ray " << r;
    }
  }
  EXPECT_GE(hits, 300);
}

// Each thread's last occluding leaf is tested first by its next any-hit query on the same tree
// (a hint for coherent shadow rays). Coherent rays, interleaved with queries on another
// accelerator and with rays that miss, get the brute-force answers on every path.
TEST(Accelerator, LastLeafHintChangesNoAnswer) {
  std::mt19937 rng(9);
  const RandomScene a = MakeScene(rng, 3000, 0, 1, 50), b = MakeScene(rng, 500, 0, 0, 50);
  for (const SimdPath simd : AvailablePaths()) {
    SCOPED_TRACE(SimdName(simd));
    const Accelerator first(a, {.simd = simd}), second(b, {.simd = simd});
    int hits = 0;
    for (int r = 0; r < 4000; ++r) {
      // A fan of rays from one point, row by row: neighbours mostly meet the same sphere.
      const Ray ray{{0, 0, -90}, Normalize({(r % 64 - 32) / 80.0, (r / 64 - 32) / 80.0, 1})};
      const double t_max = r % 5 == 0 ? 120 : kNoHit;
      const BruteHit expected = BruteForce(a, ray, t_max);
      Hit hit;
      const bool found = first.Intersect(ray, 0, t_max, &hit);
      ASSERT_EQ(found, expected.t != kNoHit) << "ray " << r;
      EXPECT_EQ(first.Occluded(ray, 0, t_max), found) << "ray " << r;
      if (found) {
        ++hits;
        EXPECT_EQ(hit.t, expected.t) << "ray " << r;
        EXPECT_EQ(hit.index, expected.index) << "ray " << r;
        EXPECT_EQ(hit.kind, expected.kind) << "ray " << r;
      }
      if (r % 7 == 0) {
        // Another tree's query in between, and a query that misses everything.
        Hit other;
        second.Intersect(ray, 0, kNoHit, &other);
        second.Occluded(ray, 0, kNoHit);
        first.Intersect({{0, 0, -90}, {0, 0, -1}}, 0, kNoHit, &other);
      }
    }
    EXPECT_GE(hits, 1000);
  }
}

TEST(Simd, NamesRoundTrip) {
  for (const SimdPath path : {SimdPath::kSse2, SimdPath::kAvx2, SimdPath::kAvx512})
    EXPECT_EQ(ParseSimd(SimdName(path)), path);
  EXPECT_EQ(ParseSimd("avx512f"), std::nullopt);
  EXPECT_EQ(ParseSimd("AVX2"), std::nullopt);
  EXPECT_EQ(ParseSimd(""), std::nullopt);
  EXPECT_EQ(std::string(SimdName(SimdPath::kSse2)), "sse2");
  EXPECT_EQ(std::string(SimdName(SimdPath::kAvx2)), "avx2");
  EXPECT_EQ(std::string(SimdName(SimdPath::kAvx512)), "avx512");
}

// An accelerator asked for a path the processor has runs it; BuildOptions' default is the
// process's choice (LANCER_SIMD or the widest the processor has), but 4 wide for a sphere
// tree of at most 16 spheres unless LANCER_SIMD forces a path.
TEST(Simd, AcceleratorsRunTheRequestedPath) {
  shapes::ShapeSet shape_set;
  shape_set.spheres = {{{0, 0, 5}, 1}};
  EXPECT_EQ(Accelerator(shape_set, {.simd = SimdPath::kSse2}).simd(), SimdPath::kSse2);
  EXPECT_EQ(Accelerator(shape_set, {}).simd(), SimdForced() ? DefaultSimd() : SimdPath::kSse2);
  shapes::ShapeSet many;
  for (int i = 0; i < 17; ++i) many.spheres.push_back({{3.0 * i, 0, 5}, 1});
  EXPECT_EQ(Accelerator(many, {}).simd(), DefaultSimd());
  shape_set.spheres.resize(16, shape_set.spheres[0]);
  EXPECT_EQ(Accelerator(shape_set, {}).simd(), SimdForced() ? DefaultSimd() : SimdPath::kSse2);
  EXPECT_LE(DefaultSimd(), DetectedSimd());
  for (const SimdPath asked : {SimdPath::kAvx2, SimdPath::kAvx512}) {
    SCOPED_TRACE(SimdName(asked));
    const Accelerator wide(shape_set, {.simd = asked});
    EXPECT_EQ(wide.simd(), std::min(asked, DetectedSimd()));
    // The AVX-512 path walks the AVX2 path's 8-wide tree.
    EXPECT_EQ(wide.sphere_nodes().empty(), wide.simd() >= SimdPath::kAvx2);
    EXPECT_EQ(wide.sphere_nodes8().empty(), wide.simd() == SimdPath::kSse2);
  }
}

}  // namespace
}  // namespace lancer::accel
