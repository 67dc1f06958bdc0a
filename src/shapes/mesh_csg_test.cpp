// Closed meshes as CSG operands: a mesh cube behaves as the box it is made of (the same
// surface points along random rays, the same inside test on random points), and an open mesh
// has no inside.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "geometry/rotation.h"
#include "shapes/csg.h"

namespace lancer::shapes {
namespace {

// The cube [-1, 1]^3 as 12 triangles (winding irrelevant to the tests).
std::shared_ptr<const Mesh> Cube() {
  auto mesh = std::make_shared<Mesh>();
  for (int v = 0; v < 8; ++v)
    mesh->positions.insert(mesh->positions.end(),
                           {v & 1 ? 1.f : -1.f, v & 2 ? 1.f : -1.f, v & 4 ? 1.f : -1.f});
  const std::uint32_t faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    mesh->indices.insert(mesh->indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
  Finish(*mesh);
  return mesh;
}

// `difference cube, sphere end` with the cube as a mesh instance or as a box.
CsgParts Difference(bool as_mesh, const Similarity& place) {
  CsgParts parts;
  if (as_mesh) {
    parts.meshes = {Cube()};
    parts.shapes.instances.push_back({0, place, false, 1});
    parts.operands.push_back({ShapeKind::kInstance, 0});
  } else {
    parts.shapes.boxes.push_back(
        Transformed(Box{{0, 0, 0}, {2, 2, 2}, Mat3::Identity(), 1}, place));
    parts.operands.push_back({ShapeKind::kBox, 0});
  }
  parts.shapes.spheres.push_back({place.Point({0.6, 0.5, 0.4}), 0.9, 2});
  parts.operands.push_back({ShapeKind::kSphere, 0});
  return parts;
}

TEST(MeshCsg, ClosedMeshCubeActsAsTheBox) {
  const Similarity place = Similarity::Translation({0.3, -0.2, 4})
                               .After(Similarity::Rotation(RotationXYZ({0.3, 0.8, -0.2})))
                               .After(Similarity::Scaling(1.5));
  const CsgParts mesh = Difference(true, place), box = Difference(false, place);
  const Csg node{CsgOperation::kDifference, 0, 2, CsgBounds(box, CsgOperation::kDifference, 0, 2)};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-3, 3);
  int hits = 0, insides = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 target = place.Point({u(rng) / 2, u(rng) / 2, u(rng) / 2});
    const Vec3 origin = place.Point({u(rng), u(rng), u(rng)}) + Vec3{0, 0, -6};
    const Ray ray{origin, Normalize(target - origin)};
    CsgHit a, b;
    const bool hit_mesh = IntersectCsg(mesh, node, ray, 1e-9, kNoHit, &a);
    const bool hit_box = IntersectCsg(box, node, ray, 1e-9, kNoHit, &b);
    ASSERT_EQ(hit_mesh, hit_box) << i;
    if (!hit_box) continue;
    ++hits;
    // The mesh's corners are floats: the same point to float precision.
    EXPECT_NEAR(a.t, b.t, 1e-5 * b.t) << i;
    EXPECT_EQ(CsgMaterial(mesh, a), CsgMaterial(box, b)) << i;
    const Vec3 point = ray.At(b.t);
    // A mesh's normal follows its winding (these faces are not all wound alike): the same
    // line, either way along it.
    EXPECT_GT(std::abs(Dot(CsgNormal(mesh, a, point), CsgNormal(box, b, point))), 0.999) << i;
  }
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p = place.Point({u(rng) / 2, u(rng) / 2, u(rng) / 2});
    const bool inside = InsideCsg(box, node, p);
    insides += inside;
    EXPECT_EQ(InsideCsg(mesh, node, p), inside) << i;
  }
  // Neither all misses nor all outside: the comparison means something.
  EXPECT_GT(hits, 500);
  EXPECT_GT(insides, 200);
  EXPECT_LT(insides, 1800);
}

TEST(MeshCsg, OpenMeshHasNoInside) {
  auto open = std::make_shared<Mesh>(*Cube());
  open->indices.resize(open->indices.size() - 6);  // one face off
  Finish(*open);
  ASSERT_FALSE(open->closed);
  CsgParts parts;
  parts.meshes = {open};
  parts.shapes.instances.push_back({0, Similarity{}, false, 0});
  parts.operands.push_back({ShapeKind::kInstance, 0});
  const Csg node{CsgOperation::kIntersection, 0, 1, {}};
  EXPECT_FALSE(InsideCsg(parts, node, {0, 0, 0}));
  EXPECT_TRUE(Cube()->closed);
}

}  // namespace
}  // namespace lancer::shapes
