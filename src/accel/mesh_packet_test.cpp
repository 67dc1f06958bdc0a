// Triangle packets (mesh_packet_avx2.cpp) against the single-ray walks: through mesh
// instances moved, turned and scaled, and through the accelerator's loose triangles; packets
// of coherent rays, rays through shared edges and corners, grazing rays, misses, bounded t,
// and packets the walk must refuse. Every hit must be the single-ray hit to the last bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "accel/accelerator.h"
#include "accel/triangles.h"
#include "geometry/rotation.h"
#include "geometry/similarity.h"
#include "shapes/csg.h"
#include "shapes/mesh.h"

namespace lancer::accel {
namespace {

// `v` rounded to float, out of line (see triangles_test.cpp).
[[gnu::noinline]] float ToFloat(double v) { return static_cast<float>(v); }

// A height field over [0, n]^2 in the xy plane (two triangles per cell: every inner edge is
// shared), flat (z = 0) for x <= n / 3, random heights elsewhere.
std::shared_ptr<const shapes::Mesh> HeightField(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> height(-0.5, 0.5);
  auto mesh = std::make_shared<shapes::Mesh>();
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      mesh->positions.insert(mesh->positions.end(),
                             {ToFloat(i), ToFloat(j), i <= n / 3 ? 0.0f : ToFloat(height(rng))});
  const auto vertex = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh->indices.insert(mesh->indices.end(),
                           {vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1)});
      mesh->indices.insert(mesh->indices.end(),
                           {vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1)});
    }
  }
  shapes::Finish(*mesh);
  return mesh;
}

Vec3 Jitter(std::mt19937& rng, const Vec3& direction, double amount) {
  std::normal_distribution<double> gaussian;
  return Normalize(direction + Vec3{gaussian(rng), gaussian(rng), gaussian(rng)} * amount);
}

// Eight rays from one point of kind `kind`, in the height field's frame (side n; the caller
// maps them to the world): 0 coherent, aimed at a random point; 1 aimed at shared edges and
// corners of the flat patch; 2 grazing the flat patch from its plane; 3 a wide cone (some
// refused: mixed signs); 4 missing (aimed away); 5 from several origins (refused).
std::vector<Ray> LocalPacket(std::mt19937& rng, int n, int kind) {
  std::uniform_real_distribution<double> unit(0, 1);
  const Vec3 above{unit(rng) * n, unit(rng) * n, 3 + 3 * unit(rng)};
  const Vec3 aim = Vec3{unit(rng) * n, unit(rng) * n, 0} - above;
  std::vector<Ray> rays;
  const int i = 1 + static_cast<int>(unit(rng) * (n / 3 - 2));
  const int j = 1 + static_cast<int>(unit(rng) * (n - 3));
  const double y = j + unit(rng);
  for (int r = 0; r < 8; ++r) {
    switch (kind) {
      case 0:
        rays.push_back({above, Jitter(rng, aim, 0.01)});
        break;
      case 1: {
        // Corners (i + r % 2, j + r / 4), points of vertical edges and of diagonals.
        const double s = unit(rng);
        const Vec3 target = r < 3   ? Vec3{i + r % 2 * 1.0, j + r / 2 * 1.0, 0}
                            : r < 6 ? Vec3{i + 1.0, j + s, 0}
                                    : Vec3{i + s, j + s, 0};
        rays.push_back({above, target - above});
        break;
      }
      case 2:
        rays.push_back({{-0.5, y, 0}, {1, 1e-6 + unit(rng) * 0.1, 1e-7 * unit(rng) + 1e-12}});
        break;
      case 3:
        rays.push_back({above, Jitter(rng, aim, 0.5)});
        break;
      case 4:
        rays.push_back({above, Jitter(rng, Vec3{0.1, 0.2, 1}, 0.05)});
        break;
      default:
        rays.push_back({above + Vec3{0, 1e-3 * r, 0}, Jitter(rng, aim, 0.01)});
    }
  }
  return rays;
}

std::vector<Ray> ToWorld(const Similarity& to_world, const std::vector<Ray>& local) {
  std::vector<Ray> world;
  for (const Ray& ray : local)
    world.push_back(
        {to_world.Point(ray.origin), to_world.Direction(ray.direction) * to_world.Magnitude()});
  return world;
}

// IntersectPacket against Intersect ray by ray: the same hits (distance, shape, normal,
// material), the same misses. Returns the number of hits.
int ExpectSameHits(const Accelerator& accelerator, std::span<const Ray> rays, double t_min,
                   double t_max) {
  Hit hits[Accelerator::kPacket];
  const unsigned found = accelerator.IntersectPacket(rays, t_min, t_max, hits);
  for (std::size_t r = 0; r < rays.size(); ++r) {
    SCOPED_TRACE(r);
    Hit expected;
    const bool expected_found = accelerator.Intersect(rays[r], t_min, t_max, &expected);
    EXPECT_EQ((found >> r & 1) != 0, expected_found);
    if (!expected_found || (found >> r & 1) == 0) continue;
    EXPECT_EQ(hits[r].t, expected.t);
    EXPECT_EQ(hits[r].kind, expected.kind);
    EXPECT_EQ(hits[r].index, expected.index);
    EXPECT_EQ(hits[r].material, expected.material);
    EXPECT_EQ(hits[r].normal.x, expected.normal.x);
    EXPECT_EQ(hits[r].normal.y, expected.normal.y);
    EXPECT_EQ(hits[r].normal.z, expected.normal.z);
  }
  EXPECT_EQ(found >> rays.size(), 0u);
  return std::popcount(found);
}

// t bounds of packet p: open, from 0.5 on, up to a distance that cuts some hits off.
void Bounds(int p, double* t_min, double* t_max) {
  *t_min = p % 3 == 1 ? 0.5 : 0;
  *t_max = p % 4 == 3 ? 4.5 : kNoHit;
}

struct Frame {
  std::string name;
  Similarity to_world;
};

std::vector<Frame> Frames() {
  const Similarity turn = Similarity::Rotation(RotationXYZ({0.4, -0.3, 1.1}));
  return {{"translated", Similarity::Translation({-3, 2.5, 7})},
          {"rotated", turn},
          {"scaled", Similarity::Scaling(0.37)},
          {"reflected", Similarity::Scaling(-1.6)},
          {"all three",
           Similarity::Translation({1, -2, 5}).After(Similarity::Scaling(1.9)).After(turn)}};
}

void RequireAvx2() {
  if (DetectedSimd() < SimdPath::kAvx2) GTEST_FAIL() << "this processor has no AVX2";
}

TEST(TriangleBvh, PacketHitsAreTheSingleRayHits) {
  RequireAvx2();
  std::mt19937 rng(41);
  const int n = 24;
  const std::shared_ptr<const shapes::Mesh> mesh = HeightField(n, rng);
  const TriangleBvh bvh(mesh->TriangleCount(),
                        [&mesh](std::size_t i, float* xyz) {
                          for (int k = 0; k < 9; ++k)
                            xyz[k] = mesh->positions[3 * mesh->indices[3 * i + k / 3] + k % 3];
                        },
                        {.simd = SimdPath::kAvx2});
  ASSERT_EQ(bvh.leaf_width(), 8);
  int walked = 0, refused = 0, hits = 0;
  for (int p = 0; p < 1200; ++p) {
    const int kind = p % 6;
    SCOPED_TRACE(::testing::Message() << "packet " << p << ", kind " << kind);
    const std::vector<Ray> all = LocalPacket(rng, n, kind);
    const std::span<const Ray> rays = std::span(all).first(p % 5 == 0 ? 1 + p % 8 : 8);
    double t_min, t_max;
    Bounds(p, &t_min, &t_max);
    const unsigned active = p % 7 == 6 ? 0b10110101u : ~0u;
    double limits[8];
    std::fill(limits, limits + 8, t_max);
    TriangleHit got[8];
    unsigned found = 0;
    if (!bvh.IntersectPacket(rays, active, t_min, limits, got, &found)) {
      ++refused;
      continue;
    }
    ++walked;
    for (std::size_t r = 0; r < rays.size(); ++r) {
      SCOPED_TRACE(r);
      TriangleHit want;
      const bool hit = (active >> r & 1) != 0 && bvh.Intersect(rays[r], t_min, t_max, &want);
      ASSERT_EQ((found >> r & 1) != 0, hit);
      if (!hit) continue;
      ++hits;
      EXPECT_EQ(got[r].id, want.id);
      EXPECT_EQ(got[r].t, want.t);
      EXPECT_EQ(got[r].u, want.u);
      EXPECT_EQ(got[r].v, want.v);
      EXPECT_EQ(got[r].normal.x, want.normal.x);
      EXPECT_EQ(got[r].normal.y, want.normal.y);
      EXPECT_EQ(got[r].normal.z, want.normal.z);
    }
    EXPECT_EQ(found >> rays.size(), 0u);
  }
  EXPECT_GE(walked, 900);
  EXPECT_GE(refused, 200);
  EXPECT_GE(hits, 3000);
}

// Not on the SSE2 layout, nor on the AVX2 one with 4-triangle leaves: those go ray by ray.
TEST(TriangleBvh, PacketsOnlyOnTheEightTriangleLeaves) {
  std::mt19937 rng(43);
  const std::shared_ptr<const shapes::Mesh> mesh = HeightField(4, rng);
  const auto corners = [&mesh](std::size_t i, float* xyz) {
    for (int k = 0; k < 9; ++k) xyz[k] = mesh->positions[3 * mesh->indices[3 * i + k / 3] + k % 3];
  };
  const Ray rays[2] = {{{1, 1, 2}, {0.01, 0.02, -1}}, {{1, 1, 2}, {0.02, 0.01, -1}}};
  const double limits[2] = {kNoHit, kNoHit};
  TriangleHit hits[2];
  unsigned found = 0;
  EXPECT_FALSE(TriangleBvh(mesh->TriangleCount(), corners, {.simd = SimdPath::kSse2})
                   .IntersectPacket(rays, ~0u, 0, limits, hits, &found));
  EXPECT_FALSE(TriangleBvh(mesh->TriangleCount(), corners,
                           {.simd = SimdPath::kAvx2, .avx2_triangle_leaf = 4})
                   .IntersectPacket(rays, ~0u, 0, limits, hits, &found));
  EXPECT_EQ(found, 0u);
}

// One mesh instance per frame (with a floor, which IntersectPacket tests ray by ray before
// the packet), the packets made in the mesh's frame and mapped to the world's.
TEST(Accelerator, PacketHitsAreTheSingleRayHitsThroughMeshInstances) {
  RequireAvx2();
  std::mt19937 rng(45);
  const int n = 20;
  const std::vector<std::shared_ptr<const shapes::Mesh>> meshes = {HeightField(n, rng)};
  for (const Frame& frame : Frames()) {
    SCOPED_TRACE(frame.name);
    shapes::ShapeSet scene;
    scene.instances.push_back({0, frame.to_world, false, 2});
    if (frame.name == "translated") scene.planes.push_back({Normalize({0.1, 0.2, 1}), -1, 1});
    const shapes::CsgParts parts;
    const Accelerator accelerator(scene, parts, meshes, {.simd = SimdPath::kAvx2});
    ASSERT_TRUE(accelerator.packets());
    int hits = 0;
    for (int p = 0; p < 300; ++p) {
      SCOPED_TRACE(::testing::Message() << "packet " << p);
      const std::vector<Ray> all = ToWorld(frame.to_world, LocalPacket(rng, n, p % 6));
      const std::span<const Ray> rays = std::span(all).first(p % 5 == 0 ? 1 + p % 8 : 8);
      double t_min, t_max;
      Bounds(p, &t_min, &t_max);
      hits += ExpectSameHits(accelerator, rays, t_min * frame.to_world.Magnitude(),
                             t_max * frame.to_world.Magnitude());
    }
    EXPECT_GE(hits, 800);
  }
}

// The same through the accelerator's own (loose) triangles, with a mesh instance over them and
// spheres in front: the parts walked in Intersect's order.
TEST(Accelerator, PacketHitsAreTheSingleRayHitsThroughLooseTriangles) {
  RequireAvx2();
  std::mt19937 rng(47);
  const int n = 20;
  const std::shared_ptr<const shapes::Mesh> field = HeightField(n, rng);
  const std::vector<std::shared_ptr<const shapes::Mesh>> meshes = {field};
  for (int variant = 0; variant < 3; ++variant) {
    SCOPED_TRACE(variant);
    shapes::ShapeSet scene;
    for (std::size_t t = 0; t < field->TriangleCount(); ++t) {
      Vec3 a, b, c;
      field->Corners(t, &a, &b, &c);
      scene.triangles.push_back({a, b, c, static_cast<std::uint32_t>(t % 3)});
    }
    // The same field moved up by 0.25 as a mesh instance; spheres over it.
    if (variant >= 1)
      scene.instances.push_back({0, Similarity::Translation({0, 0, 0.25}), false, 3});
    if (variant >= 2)
      for (int s = 0; s < 40; ++s)
        scene.spheres.push_back({{(s % 8 + 0.5) * n / 8.0, (s / 8 + 0.5) * n / 5.0, 1.5}, 0.6, 4});
    const shapes::CsgParts parts;
    const Accelerator accelerator(scene, parts, meshes, {.simd = SimdPath::kAvx2});
    int hits = 0;
    for (int p = 0; p < 300; ++p) {
      SCOPED_TRACE(::testing::Message() << "packet " << p);
      const std::vector<Ray> all = LocalPacket(rng, n, p % 6);
      const std::span<const Ray> rays = std::span(all).first(p % 5 == 0 ? 1 + p % 8 : 8);
      double t_min, t_max;
      Bounds(p, &t_min, &t_max);
      hits += ExpectSameHits(accelerator, rays, t_min, t_max);
    }
    EXPECT_GE(hits, 800);
  }
}

}  // namespace
}  // namespace lancer::accel
