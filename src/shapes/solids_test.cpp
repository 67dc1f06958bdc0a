// Intersection routines of the quadrics, the disc, the torus and the triangle against a
// brute-force reference: the ray is marched in small steps through an inside test written
// here independently of the shapes' own, and each change from outside to inside (or back) is
// bisected to full precision.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "geometry/rotation.h"
#include "geometry/vec3_testing.h"
#include "shapes/box.h"
#include "shapes/cone.h"
#include "shapes/csg.h"
#include "shapes/cylinder.h"
#include "shapes/disc.h"
#include "shapes/sphere.h"
#include "shapes/torus.h"
#include "shapes/triangle.h"

namespace lancer::shapes {
namespace {

using InsideFunction = std::function<bool(const Vec3&)>;

// The first t in (t_min, t_max) where inside(ray.At(t)) changes, found by marching in steps
// of `step` and bisecting; kNoHit when it never changes.
double MarchedHit(const InsideFunction& inside, const Ray& ray, double t_min, double t_max,
                  double step) {
  double t = t_min;
  bool state = inside(ray.At(t));
  while (t < t_max) {
    const double next = std::min(t + step, t_max);
    if (inside(ray.At(next)) != state) {
      double lo = t, hi = next;
      for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++i) {
        const double mid = 0.5 * (lo + hi);
        (inside(ray.At(mid)) == state ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    t = next;
  }
  return kNoHit;
}

Vec3 RandomPoint(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  return {u(rng), u(rng), u(rng)};
}

Vec3 RandomDirection(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return Normalize({g(rng), g(rng), g(rng)});
}

// Random rays from points around the shape (some inside it) towards points near it, so that
// most of them hit: the analytic t must equal the marched one, and the normal must be unit
// and agree with the inside test (a point just outside along it is outside).
template <class Shape>
void ExpectMatchesReference(const Shape& shape, const InsideFunction& inside, double extent,
                            unsigned seed, int min_hits = 150) {
  std::mt19937 rng(seed);
  const double step = extent * 2e-4;
  int hits = 0, from_inside = 0;
  for (int r = 0; r < 400; ++r) {
    const Vec3 origin = RandomPoint(rng, 1.5 * extent);
    const Vec3 target = RandomPoint(rng, 0.6 * extent);
    const Ray ray{origin, Normalize(target - origin) * (r % 3 == 0 ? 2.5 : 1.0)};
    const double t_max = 6 * extent;
    const double t = Intersect(shape, ray, 0, t_max);
    const double expected = MarchedHit(inside, ray, 0, t_max, step);
    from_inside += inside(origin);
    if (expected == kNoHit) {
      // Only a grazing hit, thinner than a step, may escape the march.
      if (t != kNoHit) {
        const double chord = MarchedHit(inside, ray, t - 2 * step, t + 2 * step, step * 1e-3);
        EXPECT_NE(chord, kNoHit) << "ray " << r << ": a hit at " << t << " where there is nothing";
      }
      continue;
    }
    ++hits;
    ASSERT_NE(t, kNoHit) << "ray " << r << " misses a surface at " << expected;
    EXPECT_NEAR(t, expected, 1e-9 * extent) << "ray " << r;
    const Vec3 point = ray.At(t);
    const Vec3 n = NormalAt(shape, point);
    EXPECT_NEAR(Length(n), 1, 1e-9);
    EXPECT_FALSE(inside(point + n * (1e-6 * extent))) << "ray " << r << ": normal points in";
    EXPECT_TRUE(inside(point - n * (1e-6 * extent))) << "ray " << r << ": normal points out";
  }
  EXPECT_GT(hits, min_hits);
  EXPECT_GT(from_inside, 0);
}

// Inside a capped cylinder, written from its definition.
InsideFunction CylinderInside(Vec3 base, Vec3 apex, double radius) {
  return [=](const Vec3& p) {
    const Vec3 axis = apex - base;
    const double h = Dot(p - base, axis) / Dot(axis, axis);
    const Vec3 across = (p - base) - axis * h;
    return h > 0 && h < 1 && Length(across) < radius;
  };
}

TEST(Cylinder, MatchesMarchedReference) {
  const Cylinder cylinder{{0.3, -1, 0.2}, {-0.4, 1.2, 0.5}, 0.6};
  ExpectMatchesReference(cylinder, CylinderInside(cylinder.base, cylinder.apex, 0.6), 1.5, 1);
}

TEST(Cylinder, AxisAlignedHitsSideAndCaps) {
  const Cylinder cylinder{{0, 0, 0}, {0, 2, 0}, 1};
  EXPECT_DOUBLE_EQ(Intersect(cylinder, {{-5, 1, 0}, {1, 0, 0}}, 0, kNoHit), 4);
  EXPECT_DOUBLE_EQ(Intersect(cylinder, {{0.5, 5, 0}, {0, -1, 0}}, 0, kNoHit), 3);
  ExpectVecNear(NormalAt(cylinder, {0.5, 2, 0}), {0, 1, 0});
  ExpectVecNear(NormalAt(cylinder, {-1, 1, 0}), {-1, 0, 0});
  // From inside: the far side.
  EXPECT_DOUBLE_EQ(Intersect(cylinder, {{0, 1, 0}, {0, 0, 1}}, 0, kNoHit), 1);
  // Open: through the missing cap to the inside of the side.
  const Cylinder open{{0, 0, 0}, {0, 2, 0}, 1, true};
  EXPECT_EQ(Intersect(open, {{0.5, 5, 0}, {0, -1, 0}}, 0, kNoHit), kNoHit);
  EXPECT_DOUBLE_EQ(Intersect(open, {{0, 3, 0}, Normalize({1, -2, 0})}, 0, kNoHit), std::sqrt(5.0));
  EXPECT_FALSE(IsSolid(open));
}

TEST(Cylinder, BoundsHoldRandomSurfacePoints) {
  const Cylinder cylinder{{1, 2, 3}, {-2, 0, 4}, 0.7};
  const Bounds b = BoundsOf(cylinder);
  std::mt19937 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Ray ray{RandomPoint(rng, 6), RandomDirection(rng)};
    const double t = Intersect(cylinder, ray, 0, kNoHit);
    if (t == kNoHit) continue;
    const Vec3 p = ray.At(t);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(p[k], b.lo[k] - 1e-12);
      EXPECT_LE(p[k], b.hi[k] + 1e-12);
    }
  }
}

InsideFunction ConeInside(Vec3 base, double r1, Vec3 apex, double r2) {
  return [=](const Vec3& p) {
    const Vec3 axis = apex - base;
    const double h = Dot(p - base, axis) / Dot(axis, axis);
    const Vec3 across = (p - base) - axis * h;
    return h > 0 && h < 1 && Length(across) < r1 + (r2 - r1) * h;
  };
}

TEST(Cone, TruncatedConeMatchesMarchedReference) {
  const Cone cone{{0, -1, 0.1}, 0.9, {0.3, 1, -0.2}, 0.3};
  ExpectMatchesReference(cone, ConeInside(cone.base, 0.9, cone.apex, 0.3), 1.5, 4);
}

TEST(Cone, PointedConeMatchesMarchedReference) {
  const Cone cone{{0.2, 1, 0}, 1.0, {-0.2, -1, 0.3}, 0};
  ExpectMatchesReference(cone, ConeInside(cone.base, 1.0, cone.apex, 0), 1.5, 5);
}

TEST(Cone, WideningConeMatchesMarchedReference) {
  const Cone cone{{0, -1, 0}, 0.2, {0, 1, 0}, 1.1};
  ExpectMatchesReference(cone, ConeInside(cone.base, 0.2, cone.apex, 1.1), 1.5, 6);
}

TEST(Cone, SideNormalLeansWithTheSlope) {
  // Radius 1 at y = 0 down to 0 at y = 1: the side's normal is (1, 1) / sqrt 2 in x-y.
  const Cone cone{{0, 0, 0}, 1, {0, 1, 0}, 0};
  EXPECT_DOUBLE_EQ(Intersect(cone, {{-5, 0.5, 0}, {1, 0, 0}}, 0, kNoHit), 4.5);
  ExpectVecNear(NormalAt(cone, {0.5, 0.5, 0}), Normalize({1, 1, 0}));
  ExpectVecNear(NormalAt(cone, {0.2, 0, 0.1}), {0, -1, 0});
}

TEST(Disc, HitsBetweenHoleAndRim) {
  const Disc disc{{0, 0, 5}, {0, 0, -1}, 2, 0.5};
  EXPECT_DOUBLE_EQ(Intersect(disc, {{1, 0, 0}, {0, 0, 1}}, 0, kNoHit), 5);
  EXPECT_EQ(Intersect(disc, {{0.2, 0, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);    // the hole
  EXPECT_EQ(Intersect(disc, {{2.1, 0, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);    // beyond the rim
  EXPECT_EQ(Intersect(disc, {{1, 0, 5}, {1, 0, 0}}, 0, kNoHit), kNoHit);      // edge-on
  EXPECT_DOUBLE_EQ(Intersect(disc, {{1, 0, 10}, {0, 0, -1}}, 0, kNoHit), 5);  // from behind
  EXPECT_FALSE(IsSolid(disc));
}

TEST(Disc, RandomRaysAgreeWithThePlaneAndTheAnnulus) {
  const Vec3 normal = Normalize({0.3, 1, -0.4});
  const Disc disc{{0.5, -0.2, 0.1}, normal, 1.2, 0.4};
  std::mt19937 rng(7);
  int hits = 0;
  for (int r = 0; r < 2000; ++r) {
    const Ray ray{RandomPoint(rng, 3), RandomDirection(rng)};
    const double t = Intersect(disc, ray, 0, kNoHit);
    // Reference: the plane crossing, then the distance from the centre.
    const double denominator = Dot(normal, ray.direction);
    const double t_plane = Dot(normal, disc.center - ray.origin) / denominator;
    const double d = t_plane > 0 ? Length(ray.At(t_plane) - disc.center) : -1;
    const bool expected = d >= 0.4 && d <= 1.2;
    ASSERT_EQ(t != kNoHit, expected) << r;
    if (expected) {
      EXPECT_NEAR(t, t_plane, 1e-12 * std::abs(t_plane));
    }
    hits += expected;
  }
  EXPECT_GT(hits, 30);
}

InsideFunction TorusInside(Vec3 center, Mat3 orientation, double major, double minor) {
  return [=](const Vec3& world) {
    const Vec3 p = orientation.Transposed() * (world - center);
    const double ring = std::hypot(p.x, p.z) - major;
    return ring * ring + p.y * p.y < minor * minor;
  };
}

TEST(Torus, MatchesMarchedReference) {
  const Torus torus{{0.2, -0.1, 0.3}, RotationXYZ({0.4, 0.2, -0.7}), 1, 0.35};
  ExpectMatchesReference(torus, TorusInside(torus.center, torus.orientation, 1, 0.35), 1.5, 8);
}

TEST(Torus, ThinTorusMatchesMarchedReference) {
  const Torus torus{{0, 0, 0}, RotationXYZ({1.1, 0, 0.3}), 1.2, 0.08};
  ExpectMatchesReference(torus, TorusInside(torus.center, torus.orientation, 1.2, 0.08), 1.5, 9,
                         40);
}

TEST(Torus, AnalyticHitsAlongItsAxes) {
  const Torus torus{{0, 0, 10}, Mat3::Identity(), 2, 0.5};
  // Along the view axis, through the hole: the near tube at z = 10 - 2.5, then its inside.
  // Each next root is found by starting past the last one.
  const Ray ray{{0, 0, 0}, {0, 0, 1}};
  const double t1 = Intersect(torus, ray, 0, kNoHit);
  const double t2 = Intersect(torus, ray, t1, kNoHit);
  const double t3 = Intersect(torus, ray, t2, kNoHit);
  const double t4 = Intersect(torus, ray, t3, kNoHit);
  EXPECT_NEAR(t1, 7.5, 1e-12);
  EXPECT_NEAR(t2, 8.5, 1e-12);
  EXPECT_NEAR(t3, 11.5, 1e-12);
  EXPECT_NEAR(t4, 12.5, 1e-12);
  EXPECT_EQ(Intersect(torus, ray, t4, kNoHit), kNoHit);
  // Down the hole along y: nothing.
  EXPECT_EQ(Intersect(torus, {{0, 5, 10}, {0, -1, 0}}, 0, kNoHit), kNoHit);
  // Down onto the tube: its top at y = 0.5.
  EXPECT_NEAR(Intersect(torus, {{2, 5, 10}, {0, -1, 0}}, 0, kNoHit), 4.5, 1e-12);
  ExpectVecNear(NormalAt(torus, {2, 0.5, 10}), {0, 1, 0});
  ExpectVecNear(NormalAt(torus, {2.5, 0, 10}), {1, 0, 0});
  ExpectVecNear(NormalAt(torus, {1.5, 0, 10}), {-1, 0, 0});
}

TEST(Torus, GrazingRaysLeaveNoSpeckles) {
  // Rows of rays swept across the silhouette, seen edge-on from far away (over the tube's top,
  // and past its outer rim): the hits must form one unbroken run, and each hit lie on the
  // surface.
  const Torus torus{{0, 0, 1000}, Mat3::Identity(), 30, 5};
  const InsideFunction fatter = TorusInside(torus.center, torus.orientation, 30, 5 + 1e-6);
  const InsideFunction thinner = TorusInside(torus.center, torus.orientation, 30, 5 - 1e-6);
  for (const Vec3 across : {Vec3{0, 1, 0}, Vec3{1, 0, 0}}) {
    const Vec3 start = across == Vec3{0, 1, 0} ? Vec3{0, 4.9, 0} : Vec3{34.9, 0, 0};
    int transitions = 0;
    bool previous = true;
    for (int i = 0; i <= 4000; ++i) {
      const Ray ray{start + across * (i * 0.2 / 4000), {0, 0, 1}};
      const double t = Intersect(torus, ray, 0, kNoHit);
      const bool hit = t != kNoHit;
      if (hit != previous) ++transitions;
      previous = hit;
      if (hit) {
        EXPECT_TRUE(fatter(ray.At(t))) << i;
        EXPECT_FALSE(thinner(ray.At(t))) << i;
      }
    }
    EXPECT_EQ(transitions, 1);
  }
}

TEST(Torus, PolynomialRootsAreIsolatedAndExact) {
  // (x - 1)(x - 2)(x - 3)(x - 4) = x^4 - 10x^3 + 35x^2 - 50x + 24.
  const double c[5] = {24, -50, 35, -10, 1};
  double roots[4];
  ASSERT_EQ(PolynomialRoots(c, 4, 0, 10, roots), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(roots[i], i + 1, 1e-13);
  EXPECT_EQ(PolynomialRoots(c, 4, 1.5, 2.5, roots), 1);
  EXPECT_NEAR(roots[0], 2, 1e-13);
  // Two close roots, 1 and 1 + 1e-6, stay apart.
  const double e = 1e-6;
  const double close[3] = {1 + e, -(2 + e), 1};
  ASSERT_EQ(PolynomialRoots(close, 2, 0, 3, roots), 2);
  // A root's error is f's rounding over its slope there, ~1e-16 / 1e-6.
  EXPECT_NEAR(roots[1] - roots[0], e, 1e-9);
}

TEST(Triangle, HitsInsideAndMissesOutside) {
  const Triangle tri{{0, 0, 5}, {2, 0, 5}, {0, 2, 5}};
  EXPECT_DOUBLE_EQ(Intersect(tri, {{0.5, 0.5, 0}, {0, 0, 1}}, 0, kNoHit), 5);
  EXPECT_EQ(Intersect(tri, {{1.5, 1.5, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);
  EXPECT_EQ(Intersect(tri, {{-0.1, 0.5, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);
  EXPECT_DOUBLE_EQ(Intersect(tri, {{0.5, 0.5, 10}, {0, 0, -1}}, 0, kNoHit), 5);  // back side
  EXPECT_EQ(Intersect(tri, {{0.5, 0.5, 5}, {1, 0, 0}}, 0, kNoHit), kNoHit);      // edge-on
  ExpectVecNear(NormalAt(tri, {0.5, 0.5, 5}), {0, 0, 1});
  const Triangle degenerate{{0, 0, 5}, {1, 1, 5}, {2, 2, 5}};
  EXPECT_EQ(Intersect(degenerate, {{1, 1, 0}, {0, 0, 1}}, 0, kNoHit), kNoHit);
}

TEST(Triangle, RandomRaysAgreeWithBarycentricReference) {
  std::mt19937 rng(10);
  int hits = 0;
  for (int r = 0; r < 3000; ++r) {
    const Triangle tri{RandomPoint(rng, 1), RandomPoint(rng, 1), RandomPoint(rng, 1)};
    // Half the rays aim at a point of the triangle's plane near it.
    const Vec3 origin = RandomPoint(rng, 3);
    std::uniform_real_distribution<double> w(-0.2, 1.2);
    const double wb = w(rng), wc = w(rng);
    const Vec3 aim = tri.a + (tri.b - tri.a) * wb + (tri.c - tri.a) * wc;
    const Ray ray{origin, r % 2 ? RandomDirection(rng) : Normalize(aim - origin)};
    const double t = Intersect(tri, ray, 0, kNoHit);
    // Reference: the plane crossing, then areas of the three sub-triangles.
    const Vec3 n = Cross(tri.b - tri.a, tri.c - tri.a);
    const double t_plane = Dot(n, tri.a - ray.origin) / Dot(n, ray.direction);
    if (!(t_plane > 0)) {
      EXPECT_EQ(t, kNoHit);
      continue;
    }
    const Vec3 p = ray.At(t_plane);
    const double w0 = Dot(Cross(tri.b - p, tri.c - p), n), w1 = Dot(Cross(tri.c - p, tri.a - p), n),
                 w2 = Dot(Cross(tri.a - p, tri.b - p), n);
    const double margin = 1e-9 * Dot(n, n);
    if (w0 > margin && w1 > margin && w2 > margin) {
      ++hits;
      EXPECT_NEAR(t, t_plane, 1e-9 * std::max(1.0, t_plane)) << r;
    } else if (w0 < -margin || w1 < -margin || w2 < -margin) {
      EXPECT_EQ(t, kNoHit) << r;
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(Shapes, TransformsMoveEveryShapeAsAPointMap) {
  // Each shape moved by a similarity is hit where the moved ray meets the original one.
  const Similarity move = Similarity::Translation({1, -2, 3})
                              .After(Similarity::Rotation(RotationXYZ({0.3, -0.5, 1.1})))
                              .After(Similarity::Scaling(1.7));
  std::mt19937 rng(11);
  const Cylinder cylinder{{0, -1, 0}, {0, 1, 0.2}, 0.5};
  const Cone cone{{0, -1, 0}, 0.7, {0.1, 1, 0}, 0.1};
  const Torus torus{{0, 0, 0}, RotationXYZ({0.2, 0, 0}), 1, 0.3};
  const Disc disc{{0, 0, 0}, Normalize({0, 1, 0.3}), 1, 0.2};
  const Triangle tri{{-1, 0, 0}, {1, 0.2, 0}, {0, 1, 0.5}};
  int hits = 0;
  for (int r = 0; r < 500; ++r) {
    const Ray local{RandomPoint(rng, 2.5),
                    Normalize(RandomPoint(rng, 0.5) - RandomPoint(rng, 2.5))};
    const Ray world{move.Point(local.origin), move.Point(local.At(1)) - move.Point(local.origin)};
    const auto check = [&](const auto& shape) {
      const double t_local = Intersect(shape, local, 0, kNoHit);
      const double t_world = Intersect(Transformed(shape, move), world, 0, kNoHit);
      ASSERT_EQ(t_local == kNoHit, t_world == kNoHit) << r;
      if (t_local != kNoHit) {
        ++hits;
        EXPECT_NEAR(t_local, t_world, 1e-9 * std::max(1.0, t_local)) << r;
      }
    };
    check(cylinder);
    check(cone);
    check(torus);
    check(disc);
    check(tri);
  }
  EXPECT_GT(hits, 100);
}

// A box minus a sphere minus a cylinder, and the intersection of the three, with inside
// tests written here from the definitions.
struct CsgFixture {
  CsgParts parts;
  Csg difference, intersection, nested;
  Box box{{0, 0, 0}, {2, 1.6, 1.8}, RotationXYZ({0.2, 0.3, 0}), 0};
  Sphere sphere{{0.6, 0.5, -0.4}, 0.7, 1};
  Cylinder cylinder{{-1.5, -0.1, 0.2}, {1.5, 0.2, 0.1}, 0.35, false, 2};
  Box outer{{0.2, -0.1, 0}, {1.7, 1.9, 1.6}, RotationXYZ({0, -0.2, 0.1}), 4};

  CsgFixture() {
    parts.shapes.boxes = {box};
    parts.shapes.spheres = {sphere};
    parts.shapes.cylinders = {cylinder};
    parts.operands = {{ShapeKind::kBox, 0}, {ShapeKind::kSphere, 0}, {ShapeKind::kCylinder, 0}};
    difference = {CsgOperation::kDifference, 0, 3,
                  CsgBounds(parts, CsgOperation::kDifference, 0, 3)};
    intersection = {CsgOperation::kIntersection, 0, 3,
                    CsgBounds(parts, CsgOperation::kIntersection, 0, 3)};
    // (box - sphere - cylinder) united with a plane's lower half-space, intersected by a
    // second box (no surface shared with the first: coincident surfaces are ambiguous).
    parts.shapes.boxes.push_back(outer);
    parts.shapes.csgs = {difference};
    parts.shapes.planes = {{Normalize({0.2, 1, 0}), -0.5, 3}};
    parts.operands.push_back({ShapeKind::kCsg, 0});
    parts.operands.push_back({ShapeKind::kPlane, 0});
    parts.shapes.csgs.push_back({CsgOperation::kUnion, 3, 2, {}});
    parts.operands.push_back({ShapeKind::kCsg, 1});
    parts.operands.push_back({ShapeKind::kBox, 1});
    nested = {CsgOperation::kIntersection, 5, 2,
              CsgBounds(parts, CsgOperation::kIntersection, 5, 2)};
  }
  bool InBox(const Vec3& p) const {
    const Vec3 l = box.orientation.Transposed() * p;
    return std::abs(l.x) < 1 && std::abs(l.y) < 0.8 && std::abs(l.z) < 0.9;
  }
  bool InOuter(const Vec3& p) const {
    const Vec3 l = outer.orientation.Transposed() * (p - outer.center);
    return std::abs(l.x) < 0.85 && std::abs(l.y) < 0.95 && std::abs(l.z) < 0.8;
  }
  bool InSphere(const Vec3& p) const { return Length(p - sphere.center) < 0.7; }
  bool InCylinder(const Vec3& p) const {
    return CylinderInside(cylinder.base, cylinder.apex, 0.35)(p);
  }
  bool InDifference(const Vec3& p) const { return InBox(p) && !InSphere(p) && !InCylinder(p); }
  bool InIntersection(const Vec3& p) const { return InBox(p) && InSphere(p) && InCylinder(p); }
  bool InNested(const Vec3& p) const {
    return (InDifference(p) || Dot(Normalize({0.2, 1, 0}), p) < -0.5) && InOuter(p);
  }
};

TEST(Csg, InsideAgreesWithTheSetExpressionOnRandomPoints) {
  const CsgFixture f;
  std::mt19937 rng(12);
  int in_difference = 0, in_intersection = 0, in_nested = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p = RandomPoint(rng, 1.6);
    ASSERT_EQ(InsideCsg(f.parts, f.difference, p), f.InDifference(p)) << i;
    ASSERT_EQ(InsideCsg(f.parts, f.intersection, p), f.InIntersection(p)) << i;
    ASSERT_EQ(InsideCsg(f.parts, f.nested, p), f.InNested(p)) << i;
    in_difference += f.InDifference(p);
    in_intersection += f.InIntersection(p);
    in_nested += f.InNested(p);
  }
  EXPECT_GT(in_difference, 500);
  EXPECT_GT(in_intersection, 20);
  EXPECT_GT(in_nested, 500);
}

TEST(Csg, IntersectionsMatchMarchedReference) {
  const CsgFixture f;
  const struct {
    const Csg* node;
    bool (CsgFixture::*inside)(const Vec3&) const;
    int min_hits;
  } cases[] = {{&f.difference, &CsgFixture::InDifference, 150},
               {&f.intersection, &CsgFixture::InIntersection, 10},
               {&f.nested, &CsgFixture::InNested, 150}};
  for (const auto& c : cases) {
    std::mt19937 rng(13);
    const InsideFunction inside = [&](const Vec3& p) { return (f.*c.inside)(p); };
    int hits = 0;
    for (int r = 0; r < 400; ++r) {
      const Vec3 origin = RandomPoint(rng, 2.5);
      const Ray ray{origin, Normalize(RandomPoint(rng, 0.8) - origin)};
      CsgHit hit;
      const bool found = IntersectCsg(f.parts, *c.node, ray, 0, 10, &hit);
      const double expected = MarchedHit(inside, ray, 0, 10, 4e-4);
      if (expected == kNoHit) continue;
      ++hits;
      ASSERT_TRUE(found) << r;
      EXPECT_NEAR(hit.t, expected, 1e-9) << r;
      // The normal points out of the result; the cut faces carry the cutter's material.
      const Vec3 p = ray.At(hit.t), n = CsgNormal(f.parts, hit, p);
      EXPECT_FALSE(inside(p + n * 1e-6)) << r;
      EXPECT_TRUE(inside(p - n * 1e-6)) << r;
      const std::uint32_t material = CsgMaterial(f.parts, hit);
      const bool on_sphere = std::abs(Length(p - f.sphere.center) - 0.7) < 1e-9;
      if (on_sphere) {
        EXPECT_EQ(material, 1u);
      }
    }
    EXPECT_GT(hits, c.min_hits);
  }
}

}  // namespace
}  // namespace lancer::shapes
