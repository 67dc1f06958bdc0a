// TriangleBvh on each of its layouts (SSE2: 4-wide tree, 4-triangle leaves; AVX2: 8-wide tree
// with 8-triangle leaves, or with 4-triangle ones) against a brute-force loop over the
// triangles: random rays that hit and miss, rays through shared edges and corners, rays
// grazing a flat patch in its plane, rays leaving the surface.
#include "accel/triangles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "shapes/triangle.h"

namespace lancer::accel {
namespace {

// `v` rounded to float, out of line (see mixed_shapes_test.cpp: inlined, GCC at -O2 kept some
// such round trips in double).
[[gnu::noinline]] float ToFloat(double v) { return static_cast<float>(v); }

// Nine float coordinates per triangle (a, b, c).
struct Soup {
  std::vector<float> xyz;
  std::size_t size() const { return xyz.size() / 9; }
  Vec3 Corner(std::size_t i, int k) const {
    const float* p = &xyz[9 * i + 3 * k];
    return {p[0], p[1], p[2]};
  }
};

// A height field over [0, n]^2 (two triangles per cell, so every inner edge is shared), with a
// flat patch at height 0 in the cells x < n / 3, and random heights elsewhere; then `loose`
// random triangles above it.
Soup MakeSoup(int n, int loose, std::mt19937& rng) {
  std::uniform_real_distribution<double> height(-0.5, 0.5), unit(0, 1);
  std::vector<float> z((n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) z[j * (n + 1) + i] = i <= n / 3 ? 0 : ToFloat(height(rng));
  Soup soup;
  const auto corner = [&](int i, int j) {
    soup.xyz.insert(soup.xyz.end(), {ToFloat(i), ToFloat(j), z[j * (n + 1) + i]});
  };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      corner(i, j), corner(i + 1, j), corner(i + 1, j + 1);
      corner(i, j), corner(i + 1, j + 1), corner(i, j + 1);
    }
  }
  for (int t = 0; t < loose; ++t) {
    const double x = unit(rng) * n, y = unit(rng) * n, h = 1 + 2 * unit(rng);
    for (int k = 0; k < 3; ++k)
      soup.xyz.insert(soup.xyz.end(), {ToFloat(x + unit(rng)), ToFloat(y + unit(rng)),
                                       ToFloat(h + 0.3 * unit(rng))});
  }
  return soup;
}

struct Expected {
  double t = kNoHit;
  std::uint32_t id = 0;
  double u = 0, v = 0;
};

// The closest triangle, the lowest index of those at exactly the same distance.
Expected BruteForce(const Soup& soup, const Ray& ray, double t_min, double t_max) {
  Expected best;
  for (std::size_t i = 0; i < soup.size(); ++i) {
    double u = 0, v = 0;
    const double t = shapes::IntersectTriangle(soup.Corner(i, 0), soup.Corner(i, 1),
                                               soup.Corner(i, 2), ray, t_min, t_max, &u, &v);
    if (t < best.t) best = {t, static_cast<std::uint32_t>(i), u, v};
  }
  return best;
}

struct Layout {
  std::string name;
  BuildOptions options;
  int leaf_width;
};

std::vector<Layout> Layouts() {
  std::vector<Layout> layouts = {{"sse2", {.simd = SimdPath::kSse2}, 4}};
  if (DetectedSimd() >= SimdPath::kAvx2) {
    layouts.push_back({"avx2, 8-triangle leaves", {.simd = SimdPath::kAvx2}, 8});
    layouts.push_back(
        {"avx2, 4-triangle leaves", {.simd = SimdPath::kAvx2, .avx2_triangle_leaf = 4}, 4});
  }
  return layouts;
}

// The rays of the test, over the height field of side n: random ones from above and from the
// sides, ones aimed at random points of shared edges and at corners, grazing ones in the flat
// patch's plane (z = 0), and ones leaving the surface from a point on it.
std::vector<Ray> MakeRays(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  const auto above = [&] { return Vec3{unit(rng) * n, unit(rng) * n, 4 + unit(rng)}; };
  std::vector<Ray> rays;
  for (int r = 0; r < 300; ++r) {
    const Vec3 from = above();
    const Vec3 to{(unit(rng) * 1.4 - 0.2) * n, (unit(rng) * 1.4 - 0.2) * n, -1};
    rays.push_back({from, to - from});
    const Vec3 side{-1, unit(rng) * n, unit(rng) - 0.5};
    rays.push_back({side, Vec3{1, unit(rng) - 0.5, 0.2 * (unit(rng) - 0.5)}});
  }
  for (int r = 0; r < 300; ++r) {
    // A point on an inner edge of the flat patch (x = i, y = j + s: shared by two cells' four
    // triangles, or on a diagonal), exactly at z = 0, or a corner of the patch.
    const int i = 1 + static_cast<int>(unit(rng) * (n / 3 - 1));
    const int j = 1 + static_cast<int>(unit(rng) * (n - 2));
    const double s = r % 3 == 2 ? 0 : unit(rng);
    const Vec3 target = r % 3 == 0 ? Vec3{i + s, j + s, 0} : Vec3{double(i), j + s, 0};
    rays.push_back({above(), {}});
    rays.back().direction = target - rays.back().origin;
    // Grazing: from the patch's plane, at 1e-7 rad or less to it. (No direction component is
    // zero: a ray on a box's face with a zero component can miss the box, bvh.h's slab test,
    // so that of two triangles at the same distance the walk may find the second.)
    rays.push_back({{-0.5, j + s, 0}, {1, 1e-6 + unit(rng) * 0.1, 1e-7 * unit(rng) + 1e-12}});
  }
  return rays;
}

TEST(TriangleBvh, EveryLayoutAgreesWithBruteForce) {
  std::mt19937 rng(91);
  const int n = 24;
  const Soup soup = MakeSoup(n, 60, rng);
  const std::vector<Ray> rays = MakeRays(n, rng);
  const auto corners = [&soup](std::size_t i, float* xyz) {
    std::copy(&soup.xyz[9 * i], &soup.xyz[9 * i + 9], xyz);
  };
  for (const Layout& layout : Layouts()) {
    SCOPED_TRACE(layout.name);
    const TriangleBvh bvh(soup.size(), corners, layout.options);
    ASSERT_EQ(bvh.leaf_width(), layout.leaf_width);
    int hits = 0;
    for (std::size_t r = 0; r < rays.size(); ++r) {
      const Ray& ray = rays[r];
      const Expected want = BruteForce(soup, ray, 0, kNoHit);
      TriangleHit got;
      const bool hit = bvh.Intersect(ray, 0, kNoHit, &got);
      ASSERT_EQ(hit, want.t != kNoHit) << "ray " << r;
      EXPECT_EQ(bvh.Occluded(ray, 0, kNoHit), hit) << "ray " << r;
      if (!hit) continue;
      ++hits;
      ASSERT_EQ(got.id, want.id) << "ray " << r;
      EXPECT_EQ(got.t, want.t);
      EXPECT_EQ(got.u, want.u);
      EXPECT_EQ(got.v, want.v);
      const Vec3 a = soup.Corner(want.id, 0);
      const Vec3 normal = Cross(soup.Corner(want.id, 1) - a, soup.Corner(want.id, 2) - a);
      EXPECT_EQ(got.normal.x, normal.x);
      EXPECT_EQ(got.normal.y, normal.y);
      EXPECT_EQ(got.normal.z, normal.z);
      // From the hit point on: the brute force's next surface, with the hit excluded by t_min.
      const double t_min = got.t * (1 + 1e-9);
      const Expected next = BruteForce(soup, ray, t_min, kNoHit);
      TriangleHit beyond;
      ASSERT_EQ(bvh.Intersect(ray, t_min, kNoHit, &beyond), next.t != kNoHit) << "ray " << r;
      if (next.t != kNoHit) {
        EXPECT_EQ(beyond.id, next.id) << "ray " << r;
      }
      EXPECT_EQ(bvh.Occluded(ray, 0, got.t), false) << "nothing nearer than the closest";
    }
    EXPECT_GT(hits, static_cast<int>(rays.size()) / 2);
  }
}

// A ray from above through any point of the height field's shared edges meets a triangle
// there: no cracks between neighbours, on any layout. (The point is at z = 0 on the flat
// patch; the ray falls from z = 2, tilted a little: see MakeRays.) Not through corners: there
// the double Moller-Trumbore test itself (shapes::IntersectTriangle) lets about 1 tilted ray
// in 200 aimed exactly at a corner of six triangles through, brute force as well; the test
// above checks that the walks agree with it there.
TEST(TriangleBvh, RaysThroughSharedEdgesLeaveNoCracks) {
  std::mt19937 rng(7);
  const int n = 18;
  const Soup soup = MakeSoup(n, 0, rng);
  const auto corners = [&soup](std::size_t i, float* xyz) {
    std::copy(&soup.xyz[9 * i], &soup.xyz[9 * i + 9], xyz);
  };
  std::uniform_real_distribution<double> unit(0, 1);
  for (const Layout& layout : Layouts()) {
    SCOPED_TRACE(layout.name);
    const TriangleBvh bvh(soup.size(), corners, layout.options);
    for (int r = 0; r < 2000; ++r) {
      const int i = 1 + r % (n / 3 - 1), j = 1 + (r / 7) % (n - 2);
      const double s = unit(rng);
      const Vec3 on_edge = r % 2 == 0 ? Vec3{i + s, j + s, 0} : Vec3{double(i), j + s, 0};
      const Vec3 tilt{1e-3 * (unit(rng) - 0.5) + 1e-9, 1e-3 * (unit(rng) - 0.5) + 1e-9, 0};
      const Ray ray{on_edge + Vec3{0, 0, 2} - tilt * 2, tilt + Vec3{0, 0, -1}};
      TriangleHit hit;
      ASSERT_TRUE(bvh.Intersect(ray, 0, kNoHit, &hit)) << on_edge.x << ", " << on_edge.y;
      EXPECT_NEAR(hit.t, 2, 1e-12);
      EXPECT_EQ(hit.id, BruteForce(soup, ray, 0, kNoHit).id);
      EXPECT_TRUE(bvh.Occluded(ray, 0, kNoHit));
    }
  }
}

}  // namespace
}  // namespace lancer::accel
