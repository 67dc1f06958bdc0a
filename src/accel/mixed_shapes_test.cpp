// The accelerator over every kind of shape at once (spheres, planes, boxes, cylinders, cones,
// discs, tori, loose triangles, CSG nodes and mesh instances) against a brute-force loop over
// the shapes' own intersection routines.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include "accel/accelerator.h"
#include "geometry/rotation.h"

namespace lancer::accel {
namespace {

// `v` rounded to float, out of line. Inlined, GCC 12 at -O2 (the tsan preset) left the x and y
// of such round trips in double (observed: z rounded, x and y not), so that the test's "float"
// corners were 1e-8 away from the ones the accelerator stores, and the hits' t differed.
[[gnu::noinline]] double RoundedToFloat(double v) { return static_cast<float>(v); }

// Values exactly representable in float, so that stored triangles equal these.
double FloatValue(std::mt19937& rng, double lo, double hi) {
  return RoundedToFloat(std::uniform_real_distribution<double>(lo, hi)(rng));
}

Vec3 FloatPoint(std::mt19937& rng, double extent) {
  return {FloatValue(rng, -extent, extent), FloatValue(rng, -extent, extent),
          FloatValue(rng, -extent, extent)};
}

// An octahedron of unit "radius" around the origin.
std::shared_ptr<const shapes::Mesh> Octahedron() {
  auto mesh = std::make_shared<shapes::Mesh>();
  mesh->positions = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
  mesh->indices = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  shapes::Finish(*mesh);
  return mesh;
}

struct World {
  shapes::ShapeSet shapes;
  shapes::CsgParts parts;
  std::vector<std::shared_ptr<const shapes::Mesh>> meshes;
};

World MakeWorld(std::mt19937& rng, int each) {
  World w;
  const double e = 10;
  const auto size = [&] { return FloatValue(rng, 0.2, 0.8); };
  const auto angles = [&] { return Vec3{FloatValue(rng, 0, 6), FloatValue(rng, 0, 6), 0}; };
  for (int i = 0; i < each; ++i) {
    w.shapes.spheres.push_back({FloatPoint(rng, e), size()});
    w.shapes.boxes.push_back({FloatPoint(rng, e), {size(), size(), size()}, RotationXYZ(angles())});
    const Vec3 base = FloatPoint(rng, e);
    w.shapes.cylinders.push_back({base, base + FloatPoint(rng, 1), size() * 0.5, i % 2 == 0});
    w.shapes.cones.push_back(
        {base + Vec3{1, 0, 0}, size(), base + FloatPoint(rng, 1), 0, i % 3 == 0});
    w.shapes.discs.push_back({FloatPoint(rng, e), Normalize(FloatPoint(rng, 1)), size(), 0.1});
    w.shapes.tori.push_back({FloatPoint(rng, e), RotationXYZ(angles()), size(), 0.15});
    const Vec3 a = FloatPoint(rng, e);
    // Corners exactly in float, as the accelerator stores them.
    const auto rounded = [](const Vec3& p) {
      return Vec3{RoundedToFloat(p.x), RoundedToFloat(p.y), RoundedToFloat(p.z)};
    };
    w.shapes.triangles.push_back(
        {a, rounded(a + FloatPoint(rng, 1)), rounded(a + FloatPoint(rng, 1))});
  }
  // Two CSG nodes: a box minus a sphere, and a sphere intersected with a plane's half-space
  // (unbounded operand, bounded node).
  w.parts.shapes.boxes = {{{0, 0, 0}, {2, 2, 2}, Mat3::Identity()}};
  w.parts.shapes.spheres = {{{0.5, 0.5, -0.5}, 0.9}, {{3, 0, 0}, 1.2}};
  w.parts.shapes.planes = {{Normalize({0, 1, 0.2}), 0.3}};
  w.parts.operands = {{shapes::ShapeKind::kBox, 0},
                      {shapes::ShapeKind::kSphere, 0},
                      {shapes::ShapeKind::kSphere, 1},
                      {shapes::ShapeKind::kPlane, 0}};
  using shapes::CsgOperation;
  w.shapes.csgs = {
      {CsgOperation::kDifference, 0, 2, CsgBounds(w.parts, CsgOperation::kDifference, 0, 2)},
      {CsgOperation::kIntersection, 2, 2, CsgBounds(w.parts, CsgOperation::kIntersection, 2, 2)}};
  w.meshes = {Octahedron()};
  for (int i = 0; i < each; ++i) {
    shapes::Instance instance;
    instance.to_world = Similarity::Translation(FloatPoint(rng, e))
                            .After(Similarity::Rotation(RotationXYZ(angles())))
                            .After(Similarity::Scaling(size()));
    w.shapes.instances.push_back(instance);
  }
  w.shapes.planes = {{Normalize({0.1, 1, 0}), -2 * e}};
  return w;
}

struct BruteHit {
  double t = kNoHit;
  ShapeKind kind = ShapeKind::kSphere;
  std::uint32_t index = 0;
};

BruteHit BruteForce(const World& w, const Ray& ray) {
  BruteHit best;
  const auto consider = [&](double t, ShapeKind kind, std::size_t i) {
    if (t < best.t) best = {t, kind, static_cast<std::uint32_t>(i)};
  };
  const shapes::ShapeSet& s = w.shapes;
  for (std::size_t i = 0; i < s.spheres.size(); ++i)
    consider(shapes::Intersect(s.spheres[i], ray, 0, best.t), ShapeKind::kSphere, i);
  for (std::size_t i = 0; i < s.planes.size(); ++i)
    consider(shapes::Intersect(s.planes[i], ray, 0, best.t), ShapeKind::kPlane, i);
  for (std::size_t i = 0; i < s.boxes.size(); ++i)
    consider(shapes::Intersect(s.boxes[i], ray, 0, best.t), ShapeKind::kBox, i);
  for (std::size_t i = 0; i < s.cylinders.size(); ++i)
    consider(shapes::Intersect(s.cylinders[i], ray, 0, best.t), ShapeKind::kCylinder, i);
  for (std::size_t i = 0; i < s.cones.size(); ++i)
    consider(shapes::Intersect(s.cones[i], ray, 0, best.t), ShapeKind::kCone, i);
  for (std::size_t i = 0; i < s.discs.size(); ++i)
    consider(shapes::Intersect(s.discs[i], ray, 0, best.t), ShapeKind::kDisc, i);
  for (std::size_t i = 0; i < s.tori.size(); ++i)
    consider(shapes::Intersect(s.tori[i], ray, 0, best.t), ShapeKind::kTorus, i);
  for (std::size_t i = 0; i < s.triangles.size(); ++i)
    consider(shapes::Intersect(s.triangles[i], ray, 0, best.t), ShapeKind::kTriangle, i);
  for (std::size_t i = 0; i < s.csgs.size(); ++i) {
    shapes::CsgHit hit;
    if (shapes::IntersectCsg(w.parts, s.csgs[i], ray, 0, best.t, &hit))
      consider(hit.t, ShapeKind::kCsg, i);
  }
  for (std::size_t i = 0; i < s.instances.size(); ++i) {
    const shapes::Instance& instance = s.instances[i];
    const Ray local{instance.to_world.InversePoint(ray.origin),
                    instance.to_world.InverseVector(ray.direction)};
    const shapes::Mesh& mesh = *w.meshes[instance.mesh];
    for (std::size_t k = 0; k < mesh.TriangleCount(); ++k) {
      Vec3 a, b, c;
      mesh.Corners(k, &a, &b, &c);
      consider(shapes::IntersectTriangle(a, b, c, local, 0, best.t), ShapeKind::kInstance, i);
    }
  }
  return best;
}

// On every walk: the SSE2 4-wide trees and the AVX2 8-wide ones (spheres, triangles, meshes),
// which the AVX-512 path walks too.
TEST(Accelerator, MixedShapesAgreeWithBruteForce) {
  // Without AVX-512 the kAvx512 case runs the AVX2 walks it falls back to.
  ASSERT_GE(DetectedSimd(), SimdPath::kAvx2) << "the 8-wide walks need AVX2";
  for (const int threads : {1, 2})
    for (const SimdPath simd : {SimdPath::kSse2, SimdPath::kAvx2, SimdPath::kAvx512}) {
      SCOPED_TRACE(SimdName(simd));
      std::mt19937 rng(21 + threads);
      const World w = MakeWorld(rng, 150);
      const Accelerator accelerator(w.shapes, w.parts, w.meshes,
                                    {.max_leaf_size = 4, .threads = threads, .simd = simd});
      ASSERT_EQ(accelerator.simd(), std::min(simd, DetectedSimd()));
      int hits_by_kind[10] = {};
      for (int r = 0; r < 4000; ++r) {
        const Vec3 origin = FloatPoint(rng, 12);
        // Rays towards the CSG nodes at the origin now and then.
        const Vec3 target = r % 4 == 0 ? FloatPoint(rng, 1.5) : FloatPoint(rng, 10);
        const Ray ray{origin, Normalize(target - origin)};
        const BruteHit expected = BruteForce(w, ray);
        Hit hit;
        const bool found = accelerator.Intersect(ray, 0, kNoHit, &hit);
        ASSERT_EQ(found, expected.t != kNoHit) << "ray " << r;
        EXPECT_EQ(accelerator.Occluded(ray, 0, kNoHit), found) << "ray " << r;
        if (!found) continue;
        // A shadow ray's bound: nothing lies before the closest hit, which itself lies
        // before a bound just past it (any kind, meshes by their any-hit walk).
        EXPECT_FALSE(accelerator.Occluded(ray, 0, expected.t)) << "ray " << r;
        EXPECT_TRUE(accelerator.Occluded(ray, 0, expected.t * (1 + 1e-9))) << "ray " << r;
        EXPECT_EQ(hit.t, expected.t) << "ray " << r;
        EXPECT_EQ(hit.kind, expected.kind) << "ray " << r;
        EXPECT_EQ(hit.index, expected.index) << "ray " << r;
        EXPECT_NEAR(Length(hit.normal), 1, 1e-9) << "ray " << r;
        ++hits_by_kind[static_cast<int>(hit.kind)];
      }
      // Every kind was seen hit.
      for (int kind = 0; kind < 10; ++kind) EXPECT_GT(hits_by_kind[kind], 3) << "kind " << kind;
    }
}

TEST(Accelerator, InstancesShareOneTreePerMesh) {
  World w;
  w.meshes = {Octahedron()};
  w.shapes.instances.resize(1000);
  for (std::size_t i = 0; i < w.shapes.instances.size(); ++i) {
    w.shapes.instances[i].to_world = Similarity::Translation({3.0 * (i % 40), 3.0 * (i / 40), 10});
  }
  const Accelerator many(w.shapes, w.parts, w.meshes, {});
  World one = w;
  one.shapes.instances.resize(1);
  const Accelerator single(one.shapes, one.parts, one.meshes, {});
  // 999 more instances cost their leaf references and BVH nodes, not a copy of the mesh tree.
  EXPECT_LT(many.MemoryBytes() - single.MemoryBytes(), 999 * 80u);
  Hit hit;
  ASSERT_TRUE(many.Intersect({{3 * 7, 3 * 2, 0}, {0, 0, 1}}, 0, kNoHit, &hit));
  EXPECT_EQ(hit.kind, ShapeKind::kInstance);
  EXPECT_EQ(hit.index, 2u * 40 + 7);
  EXPECT_DOUBLE_EQ(hit.t, 9);
  EXPECT_NEAR(hit.normal.z, -1 / std::sqrt(3.0), 1e-6);
}

}  // namespace
}  // namespace lancer::accel
