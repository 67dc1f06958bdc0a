#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "geometry/rotation.h"
#include "geometry/vec3_testing.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/tracer.h"

namespace lancer::render {
namespace {

scene::Material Matte(const Vec3& colour, double kd = 1.0) {
  scene::Material m;
  m.color = colour;
  m.kd = kd;
  return m;
}

TEST(Camera, CentreOfTheImageLooksAlongZ) {
  const scene::Camera camera;
  const Ray ray = CameraRay(camera, 800, 600, 400, 300, 0.5, 0.5);
  ExpectVecNear(ray.origin, {0, 0, 0});
  ExpectVecNear(ray.direction, {0, 0, 1});
}

TEST(Camera, LeftAndRightEdgesAreAtHalfTheHorizontalAngle) {
  scene::Camera camera;
  camera.angle = 1.2;
  const Ray left = CameraRay(camera, 800, 600, 0, 300, 0.5, 0.5);
  EXPECT_NEAR(std::atan2(left.direction.x, left.direction.z), -0.6, 1e-12);
  EXPECT_NEAR(left.direction.y, 0, 1e-12);
  const Ray right = CameraRay(camera, 800, 600, 800, 300, 0.5, 0.5);
  EXPECT_NEAR(std::atan2(right.direction.x, right.direction.z), 0.6, 1e-12);
}

TEST(Camera, VerticalFieldFollowsTheAspectRatioAndTopRowIsUp) {
  scene::Camera camera;
  camera.angle = std::numbers::pi / 2;  // tan(angle / 2) = 1
  const Ray top = CameraRay(camera, 800, 400, 400, 0, 0.5, 0.5);
  EXPECT_NEAR(top.direction.y / top.direction.z, 0.5, 1e-12);
  const Ray corner = CameraRay(camera, 800, 400, 800, 400, 0.5, 0.5);
  EXPECT_NEAR(corner.direction.x / corner.direction.z, 1, 1e-12);
  EXPECT_NEAR(corner.direction.y / corner.direction.z, -0.5, 1e-12);
}

TEST(Camera, ThinLensRaysOfOnePixelMeetAtTheFocusDistance) {
  scene::Camera camera;
  camera.aperture = 0.5;
  camera.distance = 7;
  const Ray pinhole =
      CameraRay({.distance = 7, .angle = 0.8, .aperture = 0}, 100, 80, 30.5, 20.5, 0, 0);
  const Vec3 focus = pinhole.At(7 / pinhole.direction.z);
  for (double u : {0.1, 0.5, 0.9}) {
    for (double v : {0.2, 0.7}) {
      const Ray ray = CameraRay(camera, 100, 80, 30.5, 20.5, u, v);
      EXPECT_NEAR(ray.origin.z, 0, 1e-12);
      EXPECT_LE(Length(ray.origin), 0.25 + 1e-12);
      ExpectVecNear(ray.At((7 - ray.origin.z) / ray.direction.z), focus, 1e-9);
    }
  }
}

TEST(Camera, PinholeIgnoresTheFocusDistance) {
  const Ray a = CameraRay({.distance = 1, .angle = 0.8, .aperture = 0}, 64, 48, 3, 5, 0.1, 0.9);
  const Ray b = CameraRay({.distance = 9, .angle = 0.8, .aperture = 0}, 64, 48, 3, 5, 0.7, 0.2);
  ExpectVecNear(a.direction, b.direction, 0);
}

TEST(Sampling, SquareCountsUseTheCentresOfAGrid) {
  double u, v;
  SampleOffset(0, 1, &u, &v);
  EXPECT_EQ(u, 0.5);
  EXPECT_EQ(v, 0.5);
  SampleOffset(0, 4, &u, &v);
  EXPECT_EQ(u, 0.25);
  EXPECT_EQ(v, 0.25);
  SampleOffset(3, 4, &u, &v);
  EXPECT_EQ(u, 0.75);
  EXPECT_EQ(v, 0.75);
  SampleOffset(5, 9, &u, &v);
  EXPECT_DOUBLE_EQ(u, 2.5 / 3);
  EXPECT_DOUBLE_EQ(v, 1.5 / 3);
}

TEST(Sampling, OtherCountsStayInsideThePixelAndDiffer) {
  for (int count : {2, 3, 5, 8}) {
    std::vector<std::pair<double, double>> seen;
    for (int i = 0; i < count; ++i) {
      double u, v;
      SampleOffset(i, count, &u, &v);
      EXPECT_GE(u, 0);
      EXPECT_LT(u, 1);
      EXPECT_GE(v, 0);
      EXPECT_LT(v, 1);
      for (const auto& [pu, pv] : seen) EXPECT_TRUE(pu != u || pv != v);
      seen.push_back({u, v});
    }
  }
}

TEST(Shading, LightContributionIsDiffusePlusPhongHighlight) {
  scene::Material material;
  material.kd = 0.6;
  material.ks = 0.5;
  material.phong = 10;
  material.color = {1, 0.5, 0.25};
  const double s = std::sqrt(0.5);
  // N.L = s, R = (-s, 0, -s), R.V = s, so the highlight is 0.5 * s^10 = 0.5 / 32.
  const Vec3 c = LightContribution(material, {0, 0, -1}, {s, 0, -s}, {0, 0, -1}, {1, 1, 0.5});
  ExpectVecNear(c, {0.6 * s + 0.015625, 0.3 * s + 0.015625, (0.15 * s + 0.015625) * 0.5});
}

// A material that only shines: no diffuse term.
scene::Material Shiny(double ks, double phong) {
  scene::Material material;
  material.kd = 0;
  material.ks = ks;
  material.phong = phong;
  return material;
}

TEST(Shading, NoHighlightWhenTheMirrorDirectionFacesAway) {
  const scene::Material material = Shiny(1, 3);
  const double s = std::sqrt(0.5);
  // The mirror of L, R = (s, 0, -s), is perpendicular to V = (-s, 0, -s).
  ExpectVecNear(LightContribution(material, {0, 0, -1}, {-s, 0, -s}, {-s, 0, -s}, {1, 1, 1}),
                {0, 0, 0});
}

// An exponent of 0 makes (R.V)^0 = 1 wherever the point is lit, facing away too: the whole ks
// (the shortcut past pow where R.V is 0 is taken only for positive exponents).
TEST(Shading, PhongExponentZeroIsTheWholeHighlightEverywhere) {
  const scene::Material material = Shiny(0.25, 0);
  const double s = std::sqrt(0.5);
  ExpectVecNear(LightContribution(material, {0, 0, -1}, {-s, 0, -s}, {-s, 0, -s}, {1, 1, 1}),
                {0.25, 0.25, 0.25});
  ExpectVecNear(LightContribution(material, {0, 0, -1}, {s, 0, -s}, {0, 0, -1}, {1, 1, 1}),
                {0.25, 0.25, 0.25});
}

// One sphere straight ahead, lit from behind the camera.
scene::Scene OneSphere(double ks = 0, double reflect = 0) {
  scene::Scene scene;
  scene.ambient = {0.1, 0.2, 0.3};
  scene::Material m = Matte({1, 0.5, 0.25}, 0.6);
  m.ks = ks;
  m.reflect = reflect;
  m.phong = 20;
  scene.materials = {m};
  scene.spheres = {{{0, 0, 5}, 1, 0}};
  scene.lights = {{{0, 0, 1}, {1, 1, 1}}};
  return scene;
}

TEST(Tracer, FacingPointIsAmbientPlusDiffusePlusHighlight) {
  const scene::Scene scene = OneSphere(0.3);
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  const Vec3 c = tracer.Trace({{0, 0, 0}, {0, 0, 1}}, 5, &rays);
  // N = L = V: diffuse 0.6 * C, highlight 0.3 (R.V = 1); 0.1 + 0.6 + 0.3 = 1 saturates red.
  ExpectVecNear(c, {1, 0.2 * 0.5 + 0.3 + 0.3, 0.3 * 0.25 + 0.15 + 0.3});
  EXPECT_EQ(rays, 2u);  // primary and shadow
}

// Without lights (and no mirror, glass or pattern) every surface shows ambient x colour, with
// a colour above 1 clamped: the shortcut that skips the normal and the lighting (issue 14).
TEST(Tracer, WithoutLightsASurfaceIsAmbientTimesItsColour) {
  scene::Scene scene = OneSphere();
  scene.lights.clear();
  scene.ambient = {0.5, 4, 0.2};
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  for (const Vec3 direction : {Vec3{0, 0, 1}, Normalize({0.15, -0.1, 1})}) {
    ExpectVecNear(tracer.Trace({{0, 0, 0}, direction}, 5, &rays), {0.5, 1, 0.2 * 0.25});
  }
  EXPECT_EQ(rays, 2u);
  ExpectVecNear(tracer.Trace({{0, 0, 0}, {0, 1, 0}}, 5, &rays), scene.background);
}

TEST(Tracer, MissIsBlack) {
  const scene::Scene scene = OneSphere();
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  ExpectVecNear(tracer.Trace({{0, 0, 0}, {0, 1, 0}}, 5, &rays), {0, 0, 0});
}

TEST(Tracer, LightBehindTheSurfaceLeavesOnlyAmbient) {
  scene::Scene scene = OneSphere();
  scene.lights[0].direction = {0, 0, -1};
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  ExpectVecNear(tracer.Trace({{0, 0, 0}, {0, 0, 1}}, 5, &rays), {0.1, 0.1, 0.075});
}

TEST(Tracer, ShapeBetweenPointAndLightCastsAShadow) {
  scene::Scene scene = OneSphere();
  // A floor under the sphere, lit from straight above: the point below the sphere is shadowed,
  // a point beside it is lit.
  scene.planes = {{{0, 1, 0}, -2, 0}};
  scene.lights = {{{0, -1, 0}, {1, 1, 1}}};
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  const Vec3 below = tracer.Trace({{0, 0, 0}, Normalize({0, -2, 5})}, 0, &rays);
  ExpectVecNear(below, {0.1, 0.1, 0.075});
  const Vec3 beside = tracer.Trace({{0, 0, 0}, Normalize({3, -2, 5})}, 0, &rays);
  ExpectVecNear(beside, {0.7, 0.4, 0.225});
}

TEST(Tracer, PlaneIsLitFromEitherSide) {
  scene::Scene scene;
  scene.ambient = {0, 0, 0};
  scene.materials = {Matte({1, 1, 1})};
  scene.planes = {{{0, 0, 1}, 10, 0}};  // normal pointing away from the viewer
  scene.lights = {{Normalize({0, 0, 1}), {0.5, 0.5, 0.5}}};
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  ExpectVecNear(tracer.Trace({{0, 0, 0}, {0, 0, 1}}, 0, &rays), {0.5, 0.5, 0.5});
}

TEST(Tracer, ReflectionStopsWhenItCouldNotChangeAPixelLevel) {
  // Two facing mirrors of weight 0.1: the bounces weigh 0.1, 0.01, 0.001... The third is
  // below 1/255 and is not traced, whatever the depth allows.
  scene::Scene scene;
  scene.ambient = {0.5, 0.5, 0.5};
  scene::Material mirror = Matte({1, 1, 1}, 0);
  mirror.reflect = 0.1;
  scene.materials = {mirror};
  scene.planes = {{{0, 0, -1}, -10, 0}, {{0, 0, 1}, -10, 0}};
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  const Vec3 c = tracer.Trace({{0, 0, 0}, {0, 0, 1}}, 10, &rays);
  EXPECT_EQ(rays, 3u);  // the primary ray and two bounces
  ExpectVecNear(c, Vec3(1, 1, 1) * (0.5 + 0.1 * (0.5 + 0.1 * 0.5)));
}

TEST(Tracer, ReflectionDepthZeroShowsNoMirrorImage) {
  // A mirror wall at z = 10 facing the camera and a red sphere behind the camera.
  scene::Scene scene;
  scene.ambient = {0.2, 0.2, 0.2};
  scene::Material mirror = Matte({0, 0, 1}, 0);
  mirror.reflect = 0.5;
  scene.materials = {mirror, Matte({1, 0, 0}, 0)};
  scene.planes = {{{0, 0, -1}, -10, 0}};
  scene.spheres = {{{0, 0, -5}, 1, 1}};
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  const Ray ray{{0, 0, 0}, {0, 0, 1}};
  ExpectVecNear(tracer.Trace(ray, 0, &rays), {0, 0, 0.2});
  EXPECT_EQ(rays, 1u);
  rays = 0;
  ExpectVecNear(tracer.Trace(ray, 1, &rays), {0.5 * 0.2, 0, 0.2});
  EXPECT_EQ(rays, 2u);
}

TEST(Tracer, LargeCoordinatesDoNotSelfShadow) {
  // Annex A magnitudes: every visible point of a sphere 5000 away, lit from the camera, gets
  // exactly its Lambert term (no acne from shadow rays hitting their own surface).
  scene::Scene scene;
  scene.ambient = {0, 0, 0};
  scene.materials = {Matte({1, 1, 1})};
  scene.spheres = {{{0, 0, 5000}, 1000, 0}};
  scene.lights = {{{0, 0, 1}, {1, 1, 1}}};
  const Tracer tracer(scene, 1);
  const accel::Accelerator& accelerator = tracer.accelerator();
  int lit = 0;
  for (int j = 0; j < 60; ++j) {
    for (int i = 0; i < 80; ++i) {
      const Ray ray = CameraRay(scene.camera, 80, 60, i + 0.5, j + 0.5, 0.5, 0.5);
      accel::Hit hit;
      if (!accelerator.Intersect(ray, 0, kNoHit, &hit)) continue;
      std::uint64_t rays = 0;
      const Vec3 c = tracer.Trace(ray, 3, &rays);
      EXPECT_NEAR(c.x, -hit.normal.z, 1e-9) << i << "," << j;
      ++lit;
    }
  }
  EXPECT_GT(lit, 1000);
}

scene::Scene BusyScene() {
  scene::Scene scene;
  scene.ambient = {0.1, 0.1, 0.1};
  scene::Material shiny = Matte({0.9, 0.3, 0.2}, 0.7);
  shiny.ks = 0.4;
  shiny.reflect = 0.4;
  shiny.phong = 30;
  scene.materials = {shiny, Matte({0.3, 0.8, 0.3}, 0.8), Matte({0.8, 0.8, 0.9})};
  for (int i = 0; i < 40; ++i) {
    scene.spheres.push_back({{-4 + (i % 8) * 1.1, -1 + (i / 8) * 0.9, 8.0 + (i % 3)},
                             0.45,
                             static_cast<std::uint32_t>(i % 2)});
  }
  scene.boxes.push_back({{1, -1.5, 7}, {1, 0.5, 2}, RotationXYZ({0.3, 0.5, 0.1}), 0});
  scene.planes = {{{0, 1, 0}, -2, 2}};
  scene.lights = {{Normalize({-1, -2, 1}), {0.8, 0.8, 0.8}},
                  {Normalize({1, -1, 0.5}), {0.3, 0.3, 0.5}}};
  return scene;
}

// ColourByte is std::lround(255 c) of c clamped to [0,1], at every byte's centre, at every
// half-way point and the doubles on either side of it, on a million spread values, and outside
// [0,1]; NaN is 0.
TEST(Renderer, ColourBytesRoundAsLroundDoes) {
  const auto reference = [](double c) {
    return static_cast<std::uint8_t>(std::lround(255 * std::clamp(c, 0.0, 1.0)));
  };
  std::vector<double> values = {0.0,
                                1.0,
                                -0.0,
                                -1e-300,
                                -5.0,
                                1.0000001,
                                7e300,
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::denorm_min()};
  for (int k = 0; k <= 255; ++k) {
    for (const double at : {k / 255.0, (k + 0.5) / 255.0}) {
      values.push_back(at);
      values.push_back(std::nextafter(at, 0.0));
      values.push_back(std::nextafter(at, 2.0));
    }
    // The value whose product with 255 is exactly k + 0.5, where there is one.
    double c = (k + 0.5) / 255;
    for (int step = 0; step < 4 && 255 * c != k + 0.5; ++step)
      c = std::nextafter(c, 255 * c < k + 0.5 ? 2.0 : 0.0);
    values.push_back(c);
  }
  for (int i = 0; i < 1000000; ++i) values.push_back(i / 999999.0);
  for (const double c : values) ASSERT_EQ(ColourByte(c), reference(c)) << c;
  EXPECT_EQ(ColourByte(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(ColourByte(0.5), 128);  // 127.5 rounds up
  EXPECT_EQ(ColourByte(254.4999 / 255), 254);
}

// Each pixel is the mean of the tracer's colours of CameraRay's rays through its samples, one
// ray at a time: whatever way the renderer makes its rays (a pinhole's from per-column and
// per-row terms) and traces them (packets), bit for bit. Sizes that leave partial tiles; a
// square and a non-square sample count; a wide angle.
TEST(Renderer, PixelsAreTheTracersColoursOfCameraRaysOneByOne) {
  scene::Scene scene = BusyScene();
  scene.camera.angle = 1.3;
  const int width = 41, height = 23;
  for (const int samples : {1, 4, 3}) {
    SCOPED_TRACE(samples);
    const RenderOptions options{
        .width = width, .height = height, .samples_per_pixel = samples, .threads = 2, .depth = 3};
    const Image image = Render(scene, options, nullptr, {}, nullptr);
    ASSERT_EQ(image.rgb.size(), static_cast<std::size_t>(width) * height * 3);
    const Tracer tracer(scene, 1, true);
    std::uint64_t rays = 0;
    for (int j = 0; j < height; ++j) {
      for (int i = 0; i < width; ++i) {
        Vec3 sum;
        for (int s = 0; s < samples; ++s) {
          double u, v;
          SampleOffset(s, samples, &u, &v);
          sum += tracer.Trace(CameraRay(scene.camera, width, height, i + u, j + v, 0.5, 0.5), 3,
                              &rays);
        }
        sum = sum * (1.0 / samples);
        const std::uint8_t* pixel = &image.rgb[(static_cast<std::size_t>(j) * width + i) * 3];
        ASSERT_EQ(pixel[0], ColourByte(sum.x)) << i << "," << j;
        ASSERT_EQ(pixel[1], ColourByte(sum.y)) << i << "," << j;
        ASSERT_EQ(pixel[2], ColourByte(sum.z)) << i << "," << j;
      }
    }
  }
}

TEST(Renderer, ImageIsByteIdenticalForOneTwoAndThreeThreads) {
  scene::Scene scene = BusyScene();
  scene.camera.aperture = 0.1;
  scene.camera.distance = 8;
  RenderOptions options{
      .width = 97, .height = 61, .samples_per_pixel = 3, .threads = 1, .depth = 3};
  const Image one = Render(scene, options, nullptr, {}, nullptr);
  ASSERT_EQ(one.rgb.size(), 97u * 61 * 3);
  for (int threads : {2, 3}) {
    options.threads = threads;
    const Image many = Render(scene, options, nullptr, {}, nullptr);
    EXPECT_EQ(many.rgb, one.rgb) << threads << " threads";
  }
}

TEST(Renderer, ImageIsByteIdenticalWhateverTheTileOrder) {
  const scene::Scene scene = BusyScene();
  RenderOptions options{
      .width = 150, .height = 90, .samples_per_pixel = 2, .threads = 2, .depth = 3};
  const Image bands = Render(scene, options, nullptr, {}, nullptr);
  for (int band : {1, 3, 100}) {
    options.tile_band = band;
    EXPECT_EQ(Render(scene, options, nullptr, {}, nullptr).rgb, bands.rgb) << band;
  }
}

// 3 x 5 tiles: a band of four rows taken column by column, then the fifth row alone.
TEST(Renderer, TilesGoInBandsOfFourRowsColumnByColumn) {
  static_assert(kTileBand == 4);
  const std::vector<std::pair<int, int>> expected = {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 0},
                                                     {1, 1}, {1, 2}, {1, 3}, {2, 0}, {2, 1},
                                                     {2, 2}, {2, 3}, {0, 4}, {1, 4}, {2, 4}};
  std::vector<std::pair<int, int>> taken;
  for (int i = 0; i < 15; ++i) taken.emplace_back(TileAt(i, 3, 5).x, TileAt(i, 3, 5).y);
  EXPECT_EQ(taken, expected);
}

TEST(Renderer, EveryTileIsTakenOnceAndTheNextIsANeighbour) {
  for (int tiles_x = 1; tiles_x <= 9; ++tiles_x) {
    for (int tiles_y = 1; tiles_y <= 13; ++tiles_y) {
      SCOPED_TRACE(testing::Message() << tiles_x << " x " << tiles_y);
      std::vector<int> times(static_cast<std::size_t>(tiles_x * tiles_y), 0);
      TilePosition previous{};
      for (int i = 0; i < tiles_x * tiles_y; ++i) {
        // Bands of one row: row after row.
        EXPECT_EQ(TileAt(i, tiles_x, tiles_y, 1).x, i % tiles_x);
        EXPECT_EQ(TileAt(i, tiles_x, tiles_y, 1).y, i / tiles_x);
      }
      for (int i = 0; i < tiles_x * tiles_y; ++i) {
        const TilePosition at = TileAt(i, tiles_x, tiles_y);
        ASSERT_TRUE(at.x >= 0 && at.x < tiles_x && at.y >= 0 && at.y < tiles_y);
        ++times[static_cast<std::size_t>(at.y * tiles_x + at.x)];
        // Down the column, or the top of the band's next column, or the next band's first.
        if (i > 0 && at.y % kTileBand != 0) {
          EXPECT_TRUE(at.x == previous.x && at.y == previous.y + 1);
        } else if (i > 0 && at.x > 0) {
          EXPECT_TRUE(at.x == previous.x + 1 && at.y / kTileBand == previous.y / kTileBand);
        }
        previous = at;
      }
      EXPECT_EQ(times, std::vector<int>(times.size(), 1));
    }
  }
}

// What a distributed render relies on: any cut of the image into rectangles, each rendered
// on its own with any thread count, gives back the whole image's bytes.
TEST(Renderer, RectanglesRenderedApartAssembleIntoTheSameImage) {
  scene::Scene scene = BusyScene();
  scene.camera.aperture = 0.1;
  scene.camera.distance = 8;
  RenderOptions options{
      .width = 97, .height = 61, .samples_per_pixel = 3, .threads = 2, .depth = 3};
  const Image whole = Render(scene, options, nullptr, {}, nullptr);
  for (int side : {13, 40, 97}) {
    SCOPED_TRACE(side);
    options.threads = side == 40 ? 1 : 3;
    const FrameRenderer renderer(scene, options);
    UninitialisedVector<std::uint8_t> assembled(whole.rgb.size(), 7);
    for (int y0 = 0; y0 < 61; y0 += side) {
      for (int x0 = 0; x0 < 97; x0 += side) {
        const PixelRect rect{x0, y0, std::min(x0 + side, 97), std::min(y0 + side, 61)};
        std::vector<std::uint8_t> pixels(rect.bytes());
        EXPECT_GT(renderer.RenderRect(rect, pixels.data(), {}, nullptr), 0u);
        for (int j = 0; j < rect.height(); ++j)
          std::copy_n(&pixels[static_cast<std::size_t>(j) * rect.width() * 3], rect.width() * 3,
                      &assembled[(static_cast<std::size_t>(y0 + j) * 97 + x0) * 3]);
      }
    }
    EXPECT_EQ(assembled, whole.rgb);
  }
}

TEST(Renderer, CountsPrimaryShadowAndReflectionRays) {
  scene::Scene scene = OneSphere();
  RenderStats stats;
  const auto start = std::chrono::steady_clock::now();
  Render(scene, {.width = 40, .height = 30, .samples_per_pixel = 1, .threads = 2, .depth = 0},
         &stats, {}, nullptr);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The phases are timed inside the call: each took some time, together no more than it.
  EXPECT_GT(stats.render_seconds, 0);
  EXPECT_GE(stats.build_seconds, 0);
  EXPECT_LE(stats.build_seconds + stats.render_seconds, elapsed);
  // Every pixel traces a primary ray; each hit on the sphere adds one shadow ray.
  EXPECT_GT(stats.rays, 40u * 30);
  scene.lights.clear();
  Render(scene, {.width = 40, .height = 30, .samples_per_pixel = 4, .threads = 2, .depth = 0},
         &stats, {}, nullptr);
  EXPECT_EQ(stats.rays, 40u * 30 * 4);
}

// A hundred bounces, the most `--depth` allows, between two parallel mirrors: every camera ray
// goes on bouncing (none is parallel to them), each bounce is counted and adds its share, and
// the frame ends (no stack runs out). Spheres off to the side, which no ray meets, make the
// mirror rays walk the sphere tree (the first bounce's rays as groups).
TEST(Renderer, AHundredBouncesBetweenTwoMirrors) {
  scene::Scene scene;
  scene.ambient = {0.001, 0.001, 0.001};
  scene::Material mirror;
  mirror.kd = 0;
  mirror.reflect = 1;
  scene.materials = {mirror};
  scene.planes = {{{0, 1, 0}, -5, 0}, {{0, 1, 0}, 5, 0}};
  for (int i = 0; i < 40; ++i) scene.spheres.push_back({{1000.0 + 2 * i, 0, 10}, 0.5, 0});
  scene.camera.angle = 0.8;
  RenderStats stats;
  const Image image =
      Render(scene, {.width = 40, .height = 30, .samples_per_pixel = 1, .threads = 2, .depth = 100},
             &stats, {}, nullptr);
  // Each pixel's primary ray and its 100 mirror rays; no light, so no shadow ray.
  EXPECT_EQ(stats.rays, 40u * 30 * 101);
  // Each of the 101 surfaces seen adds the ambient 0.001 of its white (the mirror's weight is
  // 1): 0.101, the byte round(25.755) = 26.
  ASSERT_EQ(image.rgb.size(), 40u * 30 * 3);
  for (const std::uint8_t byte : image.rgb) ASSERT_EQ(byte, 26);
}

TEST(Renderer, ProgressRisesToOneAtMostAHundredTimes) {
  std::vector<double> reports;
  Render(
      BusyScene(), {.width = 300, .height = 200, .samples_per_pixel = 1, .threads = 3, .depth = 1},
      nullptr, [&](double f) { reports.push_back(f); }, nullptr);
  ASSERT_FALSE(reports.empty());
  EXPECT_LE(reports.size(), 101u);
  for (std::size_t i = 1; i < reports.size(); ++i) EXPECT_GT(reports[i], reports[i - 1]);
  EXPECT_EQ(reports.back(), 1.0);
}

// The shadow rays toward the lights at infinity go through a grid across each light
// (accel::ParallelShadows) or through the sphere tree: the same images, to the byte, on a
// lattice of mirror spheres that shadow each other, over a floor, with two such lights and a
// point light (whose rays keep the tree).
TEST(Renderer, ShadowGridsGiveTheImagesOfTheTreeWalk) {
  scene::Scene scene = BusyScene();
  scene.spheres.clear();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)
        scene.spheres.push_back(
            {{-2.5 + i, -1 + 0.8 * j, 7.0 + k}, 0.42, static_cast<std::uint32_t>((i + j + k) % 2)});
  scene::Light point;
  point.kind = scene::LightKind::kPoint;
  point.position = {3, 6, 2};
  point.intensity = {0.3, 0.3, 0.3};
  scene.lights.push_back(point);
  const Tracer tracer(scene, 1);
  EXPECT_EQ(tracer.accelerator().prepared_directions(), 2u);
  EXPECT_EQ(Tracer(scene, 1, /*shadow_grid=*/false).accelerator().prepared_directions(), 0u);
  RenderOptions options{
      .width = 160, .height = 120, .samples_per_pixel = 1, .threads = 2, .depth = 3};
  const Image grid = Render(scene, options, nullptr, {}, nullptr);
  options.shadow_grid = false;
  const Image walked = Render(scene, options, nullptr, {}, nullptr);
  ASSERT_EQ(grid.rgb.size(), walked.rgb.size());
  EXPECT_EQ(grid.rgb, walked.rgb);
  // Not a scene without shadows: removing the lights at infinity changes most pixels.
  scene.lights.erase(scene.lights.begin(), scene.lights.begin() + 2);
  const Image unlit = Render(scene, options, nullptr, {}, nullptr);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < unlit.rgb.size(); ++i) differ += unlit.rgb[i] != grid.rgb[i];
  EXPECT_GT(differ, grid.rgb.size() / 4);
}

TEST(Renderer, CancelledRenderReturnsAnEmptyImage) {
  std::atomic<bool> cancel{false};
  const Image image = Render(
      BusyScene(), {.width = 400, .height = 300, .threads = 2}, nullptr,
      [&](double f) {
        if (f >= 0.1) cancel = true;
      },
      &cancel);
  EXPECT_EQ(image.width, 0);
  EXPECT_TRUE(image.rgb.empty());
}

TEST(Renderer, CentrePixelOfAFacingSphereHasTheShadedColour) {
  const Image image = Render(OneSphere(), {.width = 41, .height = 31, .samples_per_pixel = 1},
                             nullptr, {}, nullptr);
  const std::uint8_t* centre = &image.rgb[(15 * 41 + 20) * 3];
  // 0.1 + 0.6, 0.2 * 0.5 + 0.3, 0.3 * 0.25 + 0.15.
  EXPECT_EQ(centre[0], 179);  // round(255 * 0.7) = 178.5 -> 179
  EXPECT_EQ(centre[1], 102);
  EXPECT_EQ(centre[2], 57);
  EXPECT_EQ(image.rgb[0], 0);  // corner: background
}

TEST(Tracer, EyeInsideASphereSeesItsInsideUnlit) {
  // From inside, the normal is flipped toward the eye; the light outside is blocked by the
  // sphere itself, so only ambient remains.
  scene::Scene scene = OneSphere();
  scene.spheres = {{{0, 0, 0}, 10, 0}};
  scene.lights = {{{0, 0, -1}, {1, 1, 1}}};
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  ExpectVecNear(tracer.Trace({{0, 0, 0}, {0, 0, 1}}, 2, &rays), {0.1, 0.1, 0.075});
}

TEST(Tracer, EyeInsideABoxSeesTheFarWall) {
  scene::Scene scene;
  scene.ambient = {0, 0, 0};
  scene.materials = {Matte({1, 1, 1})};
  scene.boxes = {{{0, 0, 0}, {4, 4, 4}, Mat3::Identity(), 0}};
  scene.lights = {{{0, 0, 1}, {1, 1, 1}}};
  const Tracer tracer(scene, 1);
  std::uint64_t rays = 0;
  // The inside of the far wall faces the eye, and the light comes from behind the eye, inside.
  // The shadow ray leaves the wall toward -z and meets the near wall: in shadow.
  ExpectVecNear(tracer.Trace({{0, 0, 0}, {0, 0, 1}}, 0, &rays), {0, 0, 0});
  const accel::Accelerator& accelerator = tracer.accelerator();
  accel::Hit hit;
  ASSERT_TRUE(accelerator.Intersect({{0, 0, 0}, {0, 0, 1}}, 0, kNoHit, &hit));
  EXPECT_DOUBLE_EQ(hit.t, 2);
}

TEST(Tracer, ReflectionsStopAfterDepthBounces) {
  // Two facing mirrors: every extra bounce adds one reflection ray, and no more than depth.
  scene::Scene scene;
  scene.ambient = {0.1, 0.1, 0.1};
  scene::Material mirror = Matte({1, 1, 1}, 0);
  mirror.reflect = 0.5;
  scene.materials = {mirror};
  scene.planes = {{{0, 0, 1}, 10, 0}, {{0, 0, 1}, -10, 0}};
  const Tracer tracer(scene, 1);
  for (int depth : {0, 1, 2, 5}) {
    std::uint64_t rays = 0;
    const Vec3 c = tracer.Trace({{0, 0, 0}, {0, 0, 1}}, depth, &rays);
    EXPECT_EQ(rays, static_cast<std::uint64_t>(depth + 1));
    // 0.1 * (1 + 0.5 + ... + 0.5^depth).
    EXPECT_NEAR(c.x, 0.1 * (2 - std::pow(0.5, depth)), 1e-12);
  }
}

TEST(Renderer, OnePixelImageAndNonSquareSampleCounts) {
  const Image one =
      Render(OneSphere(), {.width = 1, .height = 1, .samples_per_pixel = 5}, nullptr, {}, nullptr);
  ASSERT_EQ(one.rgb.size(), 3u);
  EXPECT_GT(one.rgb[0], 0);
}

TEST(Renderer, ApertureBlursOnlyOutOfFocusDepths) {
  // A sphere exactly at the focus distance looks the same through a small lens at its centre.
  scene::Scene scene = OneSphere();
  RenderOptions options{.width = 41, .height = 31, .samples_per_pixel = 16, .threads = 2};
  const Image pinhole = Render(scene, options, nullptr, {}, nullptr);
  scene.camera.aperture = 0.05;
  scene.camera.distance = 4;
  const Image lens = Render(scene, options, nullptr, {}, nullptr);
  const std::size_t centre = (15 * 41 + 20) * 3;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(lens.rgb[centre + c], pinhole.rgb[centre + c], 1);
  EXPECT_NE(lens.rgb, pinhole.rgb);  // silhouettes are blurred
}

TEST(Renderer, SceneScaledToAnnexAMagnitudesLooksTheSame) {
  // The same picture at coordinates ~5000 (Annex A): relative epsilons keep shadows and
  // reflections from changing; only float rounding of the stored spheres may move an edge.
  const scene::Scene small = BusyScene();
  scene::Scene large = small;
  const double f = 1000;
  for (scene::Sphere& s : large.spheres) s = {s.center * f, s.radius * f, s.material};
  for (scene::Box& b : large.boxes) b = {b.center * f, b.lengths * f, b.orientation, b.material};
  for (scene::Plane& p : large.planes) p.shift *= f;
  const RenderOptions options{.width = 160, .height = 120, .samples_per_pixel = 1, .depth = 3};
  const Image a = Render(small, options, nullptr, {}, nullptr);
  const Image b = Render(large, options, nullptr, {}, nullptr);
  int differing = 0, worst = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a.rgb[i + c] - b.rgb[i + c]));
    differing += d > 1;
    worst = std::max(worst, d);
  }
  EXPECT_LE(differing, 160 * 120 / 1000) << "largest difference " << worst;
}

}  // namespace
}  // namespace lancer::render
