// ParallelShadows: the spheres seen along a light's direction, in a grid across it; and
// Accelerator::PrepareDirection, which answers Occluded from it for the rays of that direction.
// Every answer is checked against the exact test on every sphere (brute force) and against an
// accelerator that walks its sphere tree.

#include "accel/parallel_shadows.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "accel/accelerator.h"
#include "accel/test_support.h"
#include "shapes/sphere.h"

namespace lancer::accel {
namespace {

using lancer::kNoHit;
using test_support::FloatValue;

// Whether a sphere other than input sphere `skip` is hit with t in (t_min, t_max), by the
// exact test on each.
bool BruteForce(const shapes::ShapeSet& scene, const Ray& ray, double t_min, double t_max,
                std::uint32_t skip = 0xffffffffu) {
  for (std::uint32_t i = 0; i < scene.spheres.size(); ++i)
    if (i != skip && shapes::Intersect(scene.spheres[i], ray, t_min, t_max) != kNoHit) return true;
  return false;
}

// Spheres of mixed sizes (float values, so that the accelerator's spheres are these), some
// packed closely, a few much larger.
shapes::ShapeSet Cloud(std::mt19937& rng, int count, double spread) {
  shapes::ShapeSet scene;
  for (int i = 0; i < count; ++i) {
    const double radius = i % 50 == 7 ? FloatValue(rng, 2, 4) : FloatValue(rng, 0.05, 0.9);
    scene.spheres.push_back({{FloatValue(rng, -spread, spread), FloatValue(rng, -spread, spread),
                              FloatValue(rng, -spread, spread)},
                             radius});
  }
  return scene;
}

// Shadow rays as the tracer makes them: from the points that random rays hit, moved off the
// surface, each with the slot of the sphere it leaves (Leaving) and that sphere's input index.
struct ShadowRay {
  Ray ray;
  Leaving leaving;
  std::uint32_t sphere;
};
// The probes aim at a cube of half-side `spread` around `centre`.
std::vector<ShadowRay> ShadowRays(std::mt19937& rng, const Accelerator& accelerator,
                                  const Vec3& to_light, double spread, int count,
                                  const Vec3& centre = {}) {
  std::vector<ShadowRay> rays;
  for (int tries = 0; tries < 20 * count && static_cast<int>(rays.size()) < count; ++tries) {
    const Vec3 from = centre + Vec3{FloatValue(rng, -3 * spread, 3 * spread),
                                    FloatValue(rng, -3 * spread, 3 * spread), -4 * spread};
    const Vec3 at =
        centre + Vec3{FloatValue(rng, -spread, spread), FloatValue(rng, -spread, spread),
                      FloatValue(rng, -spread, spread)};
    const Ray probe{from, at - from};
    Hit hit;
    if (!accelerator.Intersect(probe, 0, kNoHit, &hit) || hit.kind != ShapeKind::kSphere) continue;
    if (Dot(hit.normal, to_light) <= 0) continue;
    const Vec3 point = probe.At(hit.t);
    const double magnitude =
        std::max({std::abs(point.x), std::abs(point.y), std::abs(point.z), 1.0});
    rays.push_back({{point + hit.normal * (1e-9 * magnitude), to_light},
                    LeavingSurface(hit, /*outer_side=*/true),
                    hit.index});
  }
  return rays;
}

const std::vector<Vec3> kDirections = {
    Normalize({0.45, 0.8, -0.4}), {0, 1, 0}, {1, 0, 0}, {0, 0, -1}, {3, -2, 9}, {-1e-3, 1, 2e-3}};

// Shadow rays from sphere surfaces, with and without the sphere they leave skipped: the
// prepared accelerator, the one that walks its tree and the brute force agree.
TEST(ParallelShadows, ShadowRaysFromSurfacesAnswerAsTheTreeAndTheExactTests) {
  std::mt19937 rng(11);
  const shapes::ShapeSet scene = Cloud(rng, 600, 6);
  for (const Vec3& direction : kDirections) {
    const Accelerator walked(scene, {.threads = 1});
    Accelerator prepared(scene, {.threads = 1});
    prepared.PrepareDirection(direction);
    ASSERT_EQ(prepared.prepared_directions(), 1u);
    int occluded = 0, lit = 0;
    for (const ShadowRay& r : ShadowRays(rng, walked, direction, 6, 400)) {
      const bool expected = BruteForce(scene, r.ray, 0, kNoHit, r.sphere);
      ASSERT_EQ(prepared.Occluded(r.ray, 0, kNoHit, r.leaving), expected)
          << r.ray.origin.x << " " << r.ray.origin.y << " " << r.ray.origin.z;
      ASSERT_EQ(walked.Occluded(r.ray, 0, kNoHit, r.leaving), expected);
      // Not skipping it: the same answer (the ray starts off its surface, outside).
      ASSERT_EQ(prepared.Occluded(r.ray, 0, kNoHit), expected);
      ++(expected ? occluded : lit);
    }
    // Both answers are well represented.
    EXPECT_GT(occluded, 60) << direction.x;
    EXPECT_GT(lit, 60) << direction.x;
  }
}

// Origins anywhere (in the spheres, between them, around them), finite and infinite t_max,
// t_min above 0: the same answers.
TEST(ParallelShadows, AnyOriginAndRangeAnswersAsTheExactTests) {
  std::mt19937 rng(12);
  const shapes::ShapeSet scene = Cloud(rng, 300, 5);
  for (const Vec3& direction : kDirections) {
    Accelerator prepared(scene, {.threads = 1});
    prepared.PrepareDirection(direction);
    ASSERT_EQ(prepared.prepared_directions(), 1u);
    int occluded = 0;
    for (int i = 0; i < 3000; ++i) {
      Vec3 origin{FloatValue(rng, -9, 9), FloatValue(rng, -9, 9), FloatValue(rng, -9, 9)};
      if (i % 5 == 0) {  // inside (or on) a sphere
        const shapes::Sphere& s = scene.spheres[i % scene.spheres.size()];
        origin = s.center + Vec3{0.3, -0.2, 0.1} * (s.radius * FloatValue(rng, 0, 3.5));
      }
      const Ray ray{origin, direction};
      const double t_min = i % 3 == 0 ? FloatValue(rng, 0, 2) : 0;
      const double t_max = i % 4 == 0 ? FloatValue(rng, 0.1, 6) : kNoHit;
      const bool expected = BruteForce(scene, ray, t_min, t_max);
      ASSERT_EQ(prepared.Occluded(ray, t_min, t_max), expected) << i;
      occluded += expected;
    }
    EXPECT_GT(occluded, 300);
    EXPECT_LT(occluded, 2700);
  }
}

// Lines that pass at the radius, a hair inside and a hair outside, from both sides and from
// many points along them: the grid's margins leave the exact test to decide.
TEST(ParallelShadows, GrazingLinesAnswerAsTheExactTest) {
  std::mt19937 rng(13);
  const shapes::ShapeSet scene = Cloud(rng, 200, 8);
  for (const Vec3& direction : kDirections) {
    const Vec3 unit = Normalize(direction);
    const Vec3 axis = std::abs(unit.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 across = Normalize(Cross(unit, axis)), other = Cross(unit, across);
    Accelerator prepared(scene, {.threads = 1});
    prepared.PrepareDirection(direction);
    int checked = 0;
    for (std::size_t k = 0; k < scene.spheres.size(); k += 3) {
      const shapes::Sphere& s = scene.spheres[k];
      for (const double scale : {1 - 1e-7, 1 - 1e-12, 1.0, 1 + 1e-12, 1 + 1e-7})
        for (const double turn : {0.0, 1.1, 2.5, 4.0}) {
          const Vec3 side = across * std::cos(turn) + other * std::sin(turn);
          const Vec3 at = s.center + side * (s.radius * scale);
          for (const double back : {-1.0, 0.0, 0.5, 30.0}) {
            const Ray ray{at - unit * (back * s.radius), direction};
            ASSERT_EQ(prepared.Occluded(ray, 0, kNoHit), BruteForce(scene, ray, 0, kNoHit))
                << k << " " << scale << " " << turn << " " << back;
            ++checked;
          }
        }
    }
    EXPECT_GT(checked, 4000);
  }
}

// The grid answers for the spheres alone: planes and the other shapes are still tested.
TEST(ParallelShadows, OtherShapesStillCastShadows) {
  std::mt19937 rng(14);
  shapes::ShapeSet scene = Cloud(rng, 100, 4);
  const Vec3 direction = Normalize({0.2, 1, 0.3});
  scene.boxes.push_back({{0, 20, 0}, {50, 0.5, 50}, {}});
  const Accelerator walked(scene, {.threads = 1});
  Accelerator prepared(scene, {.threads = 1});
  prepared.PrepareDirection(direction);
  shapes::ShapeSet with_plane = scene;
  with_plane.boxes.clear();
  with_plane.planes.push_back({{0, 1, 0}, 30});  // y = 30, above every sphere
  Accelerator prepared_plane(with_plane, {.threads = 1});
  prepared_plane.PrepareDirection(direction);
  for (int i = 0; i < 200; ++i) {
    const Ray ray{{FloatValue(rng, -4, 4), FloatValue(rng, -8, -6), FloatValue(rng, -4, 4)},
                  direction};
    EXPECT_TRUE(walked.Occluded(ray, 0, kNoHit));
    EXPECT_TRUE(prepared.Occluded(ray, 0, kNoHit));
    EXPECT_TRUE(prepared_plane.Occluded(ray, 0, kNoHit));
  }
}

// Only rays of exactly the prepared direction use the grid; others (and origins too far for
// the margins) go to the tree, with the same answers.
TEST(ParallelShadows, OtherDirectionsAndFarOriginsAreAnsweredByTheTree) {
  std::mt19937 rng(15);
  const shapes::ShapeSet scene = Cloud(rng, 300, 5);
  const Vec3 direction = Normalize({0.45, 0.8, -0.4});
  Accelerator prepared(scene, {.threads = 1});
  prepared.PrepareDirection(direction);
  prepared.PrepareDirection(direction);  // once is enough
  EXPECT_EQ(prepared.prepared_directions(), 1u);
  const Vec3 nearby{direction.x, std::nextafter(direction.y, 1.0), direction.z};
  for (int i = 0; i < 1000; ++i) {
    const Ray ray{{FloatValue(rng, -7, 7), FloatValue(rng, -7, 7), FloatValue(rng, -7, 7)}, nearby};
    ASSERT_EQ(prepared.Occluded(ray, 0, kNoHit), BruteForce(scene, ray, 0, kNoHit));
  }
  const ParallelShadows grid(scene.spheres, direction);
  ASSERT_FALSE(grid.empty());
  const Ray far{{1e9, 0, 0}, direction};
  EXPECT_EQ(grid.Occluded(far, 0, kNoHit, kNoSurface), -1);
  const Ray toward{Vec3{0, 0, 0} - direction * 1e9, direction};  // through the cloud
  EXPECT_EQ(grid.Occluded(toward, 0, kNoHit, kNoSurface), -1);
  EXPECT_EQ(prepared.Occluded(toward, 0, kNoHit), BruteForce(scene, toward, 0, kNoHit));
  EXPECT_TRUE(prepared.Occluded(toward, 0, kNoHit));
  // A negative t_min is left to the tree as well (the grid drops the spheres behind).
  const Ray inside{scene.spheres[3].center, direction};
  EXPECT_EQ(prepared.Occluded(inside, -50, kNoHit), BruteForce(scene, inside, -50, kNoHit));
}

// The grid lists each sphere once where the discs are about one size, and in every cell its
// disc overlaps where it is larger; it is not kept where a few huge spheres would fill it.
TEST(ParallelShadows, ListsSpheresOnceAndGivesUpOnAFewHugeOnes) {
  shapes::ShapeSet lattice;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) lattice.spheres.push_back({{1.0 * i, 1.0 * j, 1.0 * k}, 0.25});
  const ParallelShadows grid(lattice.spheres, Normalize({0.45, 0.8, -0.4}));
  EXPECT_EQ(grid.entries(), 1000u);
  EXPECT_LE(grid.cells(), 2 * 1000u + 64);

  shapes::ShapeSet huge;
  for (int i = 0; i < 2000; ++i)
    huge.spheres.push_back({{0.25 * (i % 40), 0.25 * (i / 40 % 40), 0.5 * (i / 1600)}, 0.01});
  for (int i = 0; i < 40; ++i) huge.spheres.push_back({{0, 0, 100.0 + 3 * i}, 40});
  Accelerator many(huge, {.threads = 1});
  many.PrepareDirection({0, 0, 1});
  EXPECT_EQ(many.prepared_directions(), 0u);
  // Still the right answers, from the tree.
  std::mt19937 rng(16);
  for (int i = 0; i < 300; ++i) {
    const Ray ray{{FloatValue(rng, -50, 50), FloatValue(rng, -50, 50), FloatValue(rng, -5, 5)},
                  {0, 0, 1}};
    ASSERT_EQ(many.Occluded(ray, 0, kNoHit), BruteForce(huge, ray, 0, kNoHit));
  }
  // A direction that is not one (zero, infinite, NaN) prepares nothing.
  Accelerator none(lattice, {.threads = 1});
  none.PrepareDirection({0, 0, 0});
  none.PrepareDirection({INFINITY, 0, 1});
  none.PrepareDirection({NAN, 1, 0});
  EXPECT_EQ(none.prepared_directions(), 0u);
}

// Scenes of other scales: small spheres far from the origin, with one sphere much farther
// (the margin grows with the scene's size, so the cut stays conservative), and a tiny scene.
TEST(ParallelShadows, ScenesFarAndTinyAnswerAsTheExactTests) {
  std::mt19937 rng(18);
  for (const double scale : {1e-4, 1.0, 3e5}) {
    SCOPED_TRACE(scale);
    shapes::ShapeSet scene;
    const Vec3 offset{7e5 * scale, -2e5 * scale, 1e5 * scale};
    for (int i = 0; i < 400; ++i)
      scene.spheres.push_back({{FloatValue(rng, -5 * scale, 5 * scale) + offset.x,
                                FloatValue(rng, -5 * scale, 5 * scale) + offset.y,
                                FloatValue(rng, -5 * scale, 5 * scale) + offset.z},
                               FloatValue(rng, 0.1 * scale, 0.9 * scale)});
    for (shapes::Sphere& s : scene.spheres)
      s.center = {static_cast<float>(s.center.x), static_cast<float>(s.center.y),
                  static_cast<float>(s.center.z)};
    scene.spheres.push_back({{1e9 * scale, 0, 0}, 1e-3 * scale});
    const Vec3 direction = Normalize({0.45, 0.8, -0.4});
    const Accelerator walked(scene, {.threads = 1});
    Accelerator prepared(scene, {.threads = 1});
    prepared.PrepareDirection(direction);
    ASSERT_EQ(prepared.prepared_directions(), 1u);
    int occluded = 0, checked = 0;
    for (const ShadowRay& r : ShadowRays(rng, walked, direction, 5 * scale, 400, offset)) {
      const bool expected = BruteForce(scene, r.ray, 0, kNoHit, r.sphere);
      ASSERT_EQ(prepared.Occluded(r.ray, 0, kNoHit, r.leaving), expected) << checked;
      ASSERT_EQ(walked.Occluded(r.ray, 0, kNoHit, r.leaving), expected) << checked;
      occluded += expected;
      ++checked;
    }
    EXPECT_EQ(checked, 400);
    EXPECT_GT(occluded, 40);
  }
}

// BuildOptions::shadow_directions: the grids made with the accelerator, on a thread of their
// own beside the sphere tree from kGridThreadFrom spheres (and more than one thread), inline
// below; the same answers as preparing them afterwards, duplicates and non-directions left out.
TEST(ParallelShadows, GridsBuiltWithTheTreeAnswerAsTheExactTests) {
  for (const int count : {300, static_cast<int>(Accelerator::kGridThreadFrom) + 900}) {
    SCOPED_TRACE(count);
    std::mt19937 rng(17);
    const shapes::ShapeSet scene = Cloud(rng, count, 12);
    const Vec3 first = Normalize({0.45, 0.8, -0.4}), second{0, 1, 0};
    for (const int threads : {1, 2}) {
      const Accelerator built(
          scene, {.threads = threads,
                  .shadow_directions = {first, second, first, {0, 0, 0}, {NAN, 1, 0}}});
      EXPECT_EQ(built.prepared_directions(), 2u);
      const Accelerator walked(scene, {.threads = threads});
      for (const Vec3& direction : {first, second}) {
        int occluded = 0;
        for (const ShadowRay& r : ShadowRays(rng, walked, direction, 12, 300)) {
          const bool expected = BruteForce(scene, r.ray, 0, kNoHit, r.sphere);
          ASSERT_EQ(built.Occluded(r.ray, 0, kNoHit, r.leaving), expected);
          occluded += expected;
        }
        EXPECT_GT(occluded, 30);
      }
    }
  }
}

}  // namespace
}  // namespace lancer::accel
