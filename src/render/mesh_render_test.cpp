// Meshes in rendered images: a mesh cube looks like the box it is made of, and a smooth mesh
// sphere looks more like the true sphere than the same mesh shaded flat.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>

#include "geometry/rotation.h"
#include "render/renderer.h"

namespace lancer::render {
namespace {

constexpr int kWidth = 96, kHeight = 72;

scene::Scene LitStage() {
  scene::Scene s;
  s.ambient = {0.15, 0.15, 0.15};
  scene::Material m;
  m.color = {0.9, 0.5, 0.2};
  m.kd = 0.8;
  m.ks = 0.4;
  m.phong = 20;
  m.reflect = 0;
  s.materials = {m};
  s.lights = {{Normalize({-1, -2, 1.5}), {0.9, 0.9, 0.9}}};
  s.camera.angle = 0.6;
  return s;
}

Image Draw(const scene::Scene& s) {
  return Render(s, {.width = kWidth, .height = kHeight, .samples_per_pixel = 1, .depth = 0},
                nullptr, {}, nullptr);
}

// The 12 triangles of the cube [-1, 1]^3, each wound so that Cross(b - a, c - a) points out.
std::shared_ptr<const shapes::Mesh> CubeMesh() {
  auto mesh = std::make_shared<shapes::Mesh>();
  for (int v = 0; v < 8; ++v)
    mesh->positions.insert(mesh->positions.end(),
                           {v & 1 ? 1.f : -1.f, v & 2 ? 1.f : -1.f, v & 4 ? 1.f : -1.f});
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      // The four corners on this face, in order around it.
      const int u = 1 << ((axis + 1) % 3), w = 1 << ((axis + 2) % 3), fixed = side << axis;
      const std::uint32_t quad[4] = {
          static_cast<std::uint32_t>(fixed), static_cast<std::uint32_t>(fixed | u),
          static_cast<std::uint32_t>(fixed | u | w), static_cast<std::uint32_t>(fixed | w)};
      for (const auto& t : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
        std::uint32_t a = quad[t[0]], b = quad[t[1]], c = quad[t[2]];
        const double sign = side ? 1 : -1;
        const Vec3 outward{axis == 0 ? sign : 0, axis == 1 ? sign : 0, axis == 2 ? sign : 0};
        if (Dot(Cross(mesh->Vertex(b) - mesh->Vertex(a), mesh->Vertex(c) - mesh->Vertex(a)),
                outward) < 0)
          std::swap(b, c);
        mesh->indices.insert(mesh->indices.end(), {a, b, c});
      }
    }
  }
  shapes::Finish(*mesh);
  return mesh;
}

// A latitude-longitude sphere of radius 1 (rings x segments quads, fans at the poles).
std::shared_ptr<shapes::Mesh> SphereMesh(int rings, int segments) {
  auto mesh = std::make_shared<shapes::Mesh>();
  for (int i = 0; i <= rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      mesh->positions.insert(
          mesh->positions.end(),
          {static_cast<float>(std::sin(theta) * std::cos(phi)), static_cast<float>(std::cos(theta)),
           static_cast<float>(std::sin(theta) * std::sin(phi))});
    }
  }
  const auto at = [&](int i, int j) {
    return static_cast<std::uint32_t>(i * segments + j % segments);
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      if (i > 0) mesh->indices.insert(mesh->indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j)});
      if (i + 1 < rings)
        mesh->indices.insert(mesh->indices.end(), {at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
  shapes::Finish(*mesh);
  return mesh;
}

// The share of pixels whose channels all differ by at most `tolerance`, and the mean
// absolute difference per channel.
struct Difference {
  double within = 0, mean = 0;
};
Difference Compare(const Image& x, const Image& y, int tolerance) {
  Difference d;
  const std::size_t pixels = x.rgb.size() / 3;
  for (std::size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int delta = std::abs(x.rgb[3 * p + c] - y.rgb[3 * p + c]);
      worst = std::max(worst, delta);
      d.mean += delta;
    }
    d.within += worst <= tolerance;
  }
  d.within /= pixels;
  d.mean /= 3.0 * pixels;
  return d;
}

TEST(MeshRender, CubeMeshLooksLikeTheBoxTurnedAndMoved) {
  const Mat3 turn = RotationXYZ({0.4, 0.7, 0.2});
  scene::Scene box = LitStage();
  box.boxes = {{{0.3, -0.2, 6}, {3, 3, 3}, turn, 0}};
  scene::Scene mesh = LitStage();
  mesh.meshes = {CubeMesh()};
  // Scaled by 1.5 (the cube's side 2 to 3), turned, moved: the box's own placement.
  const Similarity to_world = Similarity::Translation({0.3, -0.2, 6})
                                  .After(Similarity::Rotation(turn))
                                  .After(Similarity::Scaling(1.5));
  mesh.instances = {{0, to_world, false, 0}};
  const Image a = Draw(box), b = Draw(mesh);
  // The box fills a good part of the view (not a test of two empty images).
  const Difference empty = Compare(a, Draw(LitStage()), 0);
  EXPECT_LT(empty.within, 0.8);
  const Difference d = Compare(a, b, 2);
  // Only pixels on the silhouette and the edges may differ (float corners vs double box).
  EXPECT_GE(d.within, 0.99);
}

TEST(MeshRender, SmoothSphereMeshIsCloserToTheSphereThanFlat) {
  scene::Scene sphere = LitStage();
  sphere.spheres = {{{0, 0, 5}, 1.5, 0}};
  std::shared_ptr<shapes::Mesh> flat_mesh = SphereMesh(12, 24);
  auto smooth_mesh = std::make_shared<shapes::Mesh>(*flat_mesh);
  shapes::ComputeVertexNormals(*smooth_mesh);
  const Similarity to_world = Similarity::Translation({0, 0, 5}).After(Similarity::Scaling(1.5));
  scene::Scene flat = LitStage();
  flat.meshes = {flat_mesh};
  flat.instances = {{0, to_world, false, 0}};
  scene::Scene smooth = LitStage();
  smooth.meshes = {smooth_mesh};
  smooth.instances = {{0, to_world, true, 0}};
  const Image truth = Draw(sphere);
  const Difference flat_error = Compare(truth, Draw(flat), 2);
  const Difference smooth_error = Compare(truth, Draw(smooth), 2);
  // Facets show flat (flat shading differs across each facet); smooth shading follows the
  // true normal closely, so most of the disc matches the sphere.
  EXPECT_LT(smooth_error.mean, flat_error.mean / 2);
  EXPECT_GT(smooth_error.within, flat_error.within);
  EXPECT_GT(smooth_error.within, 0.9);
}

TEST(MeshRender, InstancesOfOneMeshAreDrawnAtEachPlacement) {
  scene::Scene s = LitStage();
  s.background = {0, 0, 0};
  s.meshes = {CubeMesh()};
  s.instances = {{0, Similarity::Translation({-2, 0, 8}), false, 0},
                 {0, Similarity::Translation({2, 0, 8}), false, 0}};
  const Image image = Draw(s);
  const auto lit = [&](int x, int y) {
    const std::uint8_t* p = &image.rgb[3 * (y * kWidth + x)];
    return p[0] + p[1] + p[2] > 0;
  };
  // The camera looks along +z with a 0.6 rad field: x = +-2 at z = 8 (the near faces at z = 7)
  // is at +-2 / 7 / tan(0.3) of the half width, about 0.92 of it: both sides lit, the middle not.
  const int left = static_cast<int>(kWidth / 2 * (1 - 2 / 7.0 / std::tan(0.3)));
  const int right = kWidth - 1 - left;
  EXPECT_TRUE(lit(left + 1, kHeight / 2));
  EXPECT_TRUE(lit(right - 1, kHeight / 2));
  EXPECT_FALSE(lit(kWidth / 2, kHeight / 2));
}

}  // namespace
}  // namespace lancer::render
