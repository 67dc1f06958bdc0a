// Camera placement, lights with a position, transparency, refraction and patterns: each
// checked against values worked out by hand from the formulas in docs/language.md.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/noise.h"
#include "geometry/rotation.h"
#include "geometry/vec3_testing.h"
#include "render/camera.h"
#include "render/lights.h"
#include "render/materials.h"
#include "render/patterns.h"
#include "render/renderer.h"
#include "render/textures.h"
#include "render/tracer.h"
#include "scene/transform.h"

namespace lancer::render {
namespace {

constexpr double kPi = std::numbers::pi;

scene::Material Matte(const Vec3& colour) {
  scene::Material m;
  m.color = colour;
  return m;
}

// A floor y = 0 (white, kd 1, no ambient) seen from straight above its origin.
scene::Scene FloorScene() {
  scene::Scene s;
  s.ambient = {0, 0, 0};
  s.materials = {Matte({1, 1, 1})};
  s.planes = {{{0, 1, 0}, 0, 0}};
  return s;
}

Vec3 LookDownAtOrigin(const scene::Scene& s, int depth = 0) {
  const Tracer tracer(s, 1);
  std::uint64_t rays = 0;
  return tracer.Trace({{0, 5, 0}, {0, -1, 0}}, depth, &rays);
}

scene::Light PointLight(const Vec3& position) {
  scene::Light l;
  l.kind = scene::LightKind::kPoint;
  l.position = position;
  return l;
}

TEST(Camera, DefaultsGiveTheSeedsFrameExactly) {
  const CameraFrame frame = MakeCameraFrame(scene::Camera{}, 800, 600);
  EXPECT_EQ(frame.right, (Vec3{1, 0, 0}));
  EXPECT_EQ(frame.up, (Vec3{0, 1, 0}));
  EXPECT_EQ(frame.forward, (Vec3{0, 0, 1}));
}

TEST(Camera, LookAtTurnsTheViewAndRightIsUpCrossForward) {
  scene::Camera camera;
  camera.position = {0, 2, -10};
  camera.look_at = {10, 2, -10};  // looking along +x
  camera.angle = kPi / 2;
  const Ray centre = CameraRay(camera, 100, 100, 50, 50, 0.5, 0.5);
  ExpectVecNear(centre.origin, {0, 2, -10});
  ExpectVecNear(centre.direction, {1, 0, 0});
  // up x forward = (0,1,0) x (1,0,0) = (0,0,-1); the right edge is 45 degrees toward it.
  const Ray right = CameraRay(camera, 100, 100, 100, 50, 0.5, 0.5);
  ExpectVecNear(right.direction, Normalize({1, 0, -1}));
}

TEST(Camera, UpTiltsTheImage) {
  scene::Camera camera;
  camera.up = {1, 1, 0};
  camera.angle = kPi / 2;
  // Top centre of a square image: forward + tan(pi/4) * image up, image up = (1, 1, 0)/sqrt 2.
  const Ray top = CameraRay(camera, 100, 100, 50, 0, 0.5, 0.5);
  ExpectVecNear(top.direction, Normalize(Vec3{0, 0, 1} + Vec3{1, 1, 0} / std::sqrt(2.0)));
}

TEST(Camera, FisheyeAngleGrowsLinearlyFromTheCentre) {
  scene::Camera camera;
  camera.angle = kPi;  // 90 degrees from the axis at the left and right edges
  const Ray edge = CameraRay(camera, 100, 100, 100, 50, 0.5, 0.5);
  ExpectVecNear(edge.direction, {1, 0, 0});
  const Ray half = CameraRay(camera, 100, 100, 75, 50, 0.5, 0.5);
  ExpectVecNear(half.direction, {std::sin(kPi / 4), 0, std::cos(kPi / 4)});
  const Ray top = CameraRay(camera, 100, 100, 50, 0, 0.5, 0.5);
  ExpectVecNear(top.direction, {0, 1, 0});
}

TEST(Camera, FullFisheyeSeesBehindAndNothingPastItsCircle) {
  scene::Camera camera;
  camera.angle = 2 * kPi;
  const CameraFrame frame = MakeCameraFrame(camera, 100, 100);
  Ray ray;
  ASSERT_TRUE(CameraRay(frame, 100, 100, 100, 50, 0.5, 0.5, &ray));
  ExpectVecNear(ray.direction, {0, 0, -1});
  // The corner is at r = sqrt 2: theta = sqrt(2) pi > pi.
  EXPECT_FALSE(CameraRay(frame, 100, 100, 100, 0, 0.5, 0.5, &ray));
}

TEST(Camera, FisheyePixelsOutsideTheCircleShowTheBackground) {
  scene::Scene s;
  s.background = {0.2, 0.4, 0.6};
  s.camera.angle = 2 * kPi;
  const Image image =
      Render(s, {.width = 20, .height = 20, .samples_per_pixel = 1}, nullptr, {}, nullptr);
  EXPECT_EQ(image.rgb[0], 51);  // round(255 * 0.2)
  EXPECT_EQ(image.rgb[1], 102);
  EXPECT_EQ(image.rgb[2], 153);
}

TEST(Tracer, RaysThatMissSeeTheBackground) {
  scene::Scene s;
  s.background = {0.25, 0.5, 1};
  const Tracer tracer(s, 1);
  std::uint64_t rays = 0;
  ExpectVecNear(tracer.Trace({{0, 0, 0}, {0, 0, 1}}, 0, &rays), {0.25, 0.5, 1});
}

TEST(Lights, PointLightHasNoDistanceAttenuationByDefault) {
  scene::Scene s = FloorScene();
  s.lights = {PointLight({3, 4, 0})};  // 5 away, N.L = 4/5
  ExpectVecNear(LookDownAtOrigin(s), {0.8, 0.8, 0.8}, 1e-8);
  s.lights = {PointLight({30, 40, 0})};
  ExpectVecNear(LookDownAtOrigin(s), {0.8, 0.8, 0.8}, 1e-8);
}

TEST(Lights, FadeFollowsPovRaysFormula) {
  scene::Scene s = FloorScene();
  scene::Light light = PointLight({3, 4, 0});
  light.fade_distance = 2.5;
  light.fade_power = 2;
  s.lights = {light};
  // 2 / (1 + (5 / 2.5)^2) = 0.4 of the light, times N.L = 0.8.
  ExpectVecNear(LookDownAtOrigin(s), {0.32, 0.32, 0.32}, 1e-8);
  EXPECT_DOUBLE_EQ(FadeFactor(light, 2.5), 1.0);
}

TEST(Lights, ShadowOfAPointLightStopsAtTheLight) {
  scene::Scene s = FloorScene();
  s.lights = {PointLight({0, 2, 0})};
  // The floor's origin seen from the side, low, so that the ray passes under the spheres.
  const Ray look{{0, 0.5, -5}, Normalize({0, -0.5, 5})};
  std::uint64_t rays = 0;
  s.spheres = {{{0, 4, 0}, 0.5, 0}};  // beyond the light: no shadow
  ExpectVecNear(Tracer(s, 1).Trace(look, 0, &rays), {1, 1, 1}, 1e-8);
  s.spheres = {{{0, 1, 0}, 0.5, 0}};  // between the floor and the light: shadow
  ExpectVecNear(Tracer(s, 1).Trace(look, 0, &rays), {0, 0, 0});
}

TEST(Lights, SpotConeIsFullInsideZeroOutsideAndSmoothBetween) {
  scene::Light spot = PointLight({0, 0, 0});
  spot.kind = scene::LightKind::kSpot;
  spot.direction = {0, -1, 0};
  spot.angle = 0.2;
  spot.falloff = 0.4;
  const auto from_angle = [](double a) { return -Vec3{std::sin(a), -std::cos(a), 0}; };
  EXPECT_EQ(SpotFactor(spot, from_angle(0.1)), 1);
  EXPECT_EQ(SpotFactor(spot, from_angle(0.5)), 0);
  // Where cos a is halfway between cos 0.2 and cos 0.4, s = 1/2 and (3 - 2s) s^2 = 1/2.
  const double halfway = std::acos((std::cos(0.2) + std::cos(0.4)) / 2);
  EXPECT_NEAR(SpotFactor(spot, from_angle(halfway)), 0.5, 1e-12);
}

// LightSampler, checked against the geometry it stands for: each sample of an area light
// is a point of the disc of its radius around its position, across the direction to the lit
// point; the samples differ and spread over the disc; each carries 1/n of the intensity
// times the spot's cone and the fade at its own distance; a light without a radius is one
// sample at its position.
TEST(Lights, SamplerPutsTheSamplesOnTheDiscFacingThePoint) {
  scene::Light light = PointLight({1, 4, -0.5});
  light.kind = scene::LightKind::kSpot;
  light.direction = Normalize(Vec3{-0.2, -1, 0.1});
  light.angle = 0.3;
  light.falloff = 0.6;
  light.fade_distance = 3;
  light.fade_power = 2;
  light.intensity = {0.9, 0.6, 0.3};
  light.radius = 0.8;
  light.samples = 16;
  const Vec3 point{0.3, 0, 0.2};
  const SpotCone cone(light);
  EXPECT_EQ(cone.cos_full, std::cos(0.3));
  EXPECT_EQ(cone.cos_zero, std::cos(0.6));
  const LightSampler sampler(light, cone, point, PointSpin(point));
  ASSERT_EQ(sampler.count(), 16);
  const Vec3 axis = Normalize(point - light.position);
  std::vector<Vec3> offsets;
  int quadrants = 0;
  for (int k = 0; k < sampler.count(); ++k) {
    const LightSample sample = sampler.Sample(k);
    EXPECT_NEAR(Length(sample.to_light), 1, 1e-12);
    const Vec3 target = point + sample.to_light * sample.distance;
    const Vec3 offset = target - light.position;
    EXPECT_LE(Length(offset), 0.8 + 1e-9) << k;
    EXPECT_NEAR(Dot(offset, axis), 0, 1e-9) << k;
    for (const Vec3& other : offsets) EXPECT_GT(Length(offset - other), 1e-3) << k;
    offsets.push_back(offset);
    const Vec3 side = Normalize(Cross(axis, Vec3{1, 0, 0}));
    quadrants |= 1 << ((Dot(offset, side) > 0) * 2 + (Dot(offset, Cross(axis, side)) > 0));
    const double expected =
        SpotFactor(light, sample.to_light) * 2 / (1 + std::pow(sample.distance / 3, 2)) / 16;
    ExpectVecNear(sample.intensity, light.intensity * expected, 1e-12);
  }
  EXPECT_EQ(quadrants, 0xf);  // every quarter of the disc has samples
  light.radius = 0;
  const LightSampler one(light, cone, point, 0);
  ASSERT_EQ(one.count(), 1);
  const LightSample sample = one.Sample(0);
  ExpectVecNear(point + sample.to_light * sample.distance, light.position, 1e-12);
}

TEST(Lights, RotatingASpotTurnsItsPositionAndAxis) {
  scene::Light spot = PointLight({0, 5, 0});
  spot.kind = scene::LightKind::kSpot;
  spot.direction = {0, -1, 0};
  const scene::Light turned = scene::Rotated(spot, RotationXYZ({0, 0, kPi / 2}));
  ExpectVecNear(turned.position, {-5, 0, 0});
  ExpectVecNear(turned.direction, {1, 0, 0});
  const scene::Light moved = scene::Translated(spot, {1, 2, 3});
  ExpectVecNear(moved.position, {1, 7, 3});
}

TEST(Lights, AreaLightCastsAPenumbraAndIsTheSameOnAnyThreadCount) {
  scene::Scene s = FloorScene();
  scene::Light light = PointLight({0, 4, 0});
  light.radius = 1;
  light.samples = 16;
  s.lights = {light};
  // An occluder whose edge runs under the light: half the disc is hidden from the origin.
  s.boxes = {{{-5, 2, 0}, {10, 0.1, 10}, Mat3::Identity(), 0}};
  const Tracer tracer(s, 1);
  std::uint64_t rays = 0;
  const Vec3 lit = tracer.Trace({{0.001, 1, 0}, {0, -1, 0}}, 0, &rays);
  EXPECT_GT(lit.x, 0.2);
  EXPECT_LT(lit.x, 0.8);
  s.camera.position = {0, 8, 0};
  s.camera.look_at = {0, 0, 0};
  s.camera.up = {0, 0, 1};
  RenderOptions options{.width = 24, .height = 16, .samples_per_pixel = 1, .threads = 1};
  const Image one = Render(s, options, nullptr, {}, nullptr);
  options.threads = 3;
  EXPECT_EQ(one.rgb, Render(s, options, nullptr, {}, nullptr).rgb);
}

TEST(Shading, ShadowThroughATransparentSphereIsTintedAndWeakened) {
  scene::Scene s = FloorScene();
  scene::Material glass = Matte({1, 0.5, 0.5});
  glass.transparency = 0.5;
  s.materials.push_back(glass);
  s.spheres = {{{0, 2, 0}, 0.5, 1}};
  s.lights = {scene::Light({0, -1, 0}, {1, 1, 1})};
  // Look at the floor's origin from the side, under the sphere: the shadow ray crosses the
  // sphere twice, each time times t * C = (0.5, 0.25, 0.25).
  const Tracer tracer(s, 1);
  std::uint64_t rays = 0;
  const Vec3 seen = tracer.Trace({{0, 1, -5}, Normalize({0, -1, 5})}, 0, &rays);
  ExpectVecNear(seen, {0.25, 0.0625, 0.0625});
}

TEST(Shading, TransparentSurfaceWithIorOneShowsWhatIsBehindFiltered) {
  scene::Scene s;
  s.ambient = {0, 0, 0};
  s.background = {0.8, 0.8, 0.8};
  scene::Material glass = Matte({1, 0.5, 1});
  glass.transparency = 1;
  glass.kd = 0;
  s.materials = {glass};
  s.spheres = {{{0, 0, 5}, 1, 0}};
  const Tracer tracer(s, 1);
  std::uint64_t rays = 0;
  // Through both surfaces: background times C twice.
  ExpectVecNear(tracer.Trace({{0, 0, 0}, {0, 0, 1}}, 5, &rays), {0.8, 0.2, 0.8});
  // Depth 0: no refracted ray, nothing of the background.
  ExpectVecNear(tracer.Trace({{0, 0, 0}, {0, 0, 1}}, 0, &rays), {0, 0, 0});
}

TEST(Shading, SnellsLawBendsTowardTheNormalAndTotalInternalReflectionRefuses) {
  const Vec3 normal{0, 1, 0};
  const Vec3 in = Normalize({1, -1, 0});  // 45 degrees
  Vec3 out;
  ASSERT_TRUE(Refract(in, normal, 1 / 1.5, &out));
  EXPECT_NEAR(out.x, std::sin(kPi / 4) / 1.5, 1e-12);  // sin t = sin i / n
  EXPECT_LT(out.y, 0);
  EXPECT_NEAR(Length(out), 1, 1e-12);
  // From glass into air at 60 degrees: 1.5 sin 60 > 1.
  EXPECT_FALSE(Refract(Normalize({std::sin(kPi / 3), -std::cos(kPi / 3), 0}), normal, 1.5, &out));
}

TEST(Shading, FresnelReflectanceAtNormalAndGrazingIncidence) {
  EXPECT_NEAR(FresnelReflectance(1, 1.5), 0.04, 1e-12);  // ((n - 1) / (n + 1))^2
  EXPECT_NEAR(FresnelReflectance(1e-9, 1.5), 1, 1e-6);
  EXPECT_EQ(FresnelReflectance(0.1, 1 / 1.5), 1);  // past the critical angle
}

TEST(Shading, RefractingSphereFlipsTheImageBehindIt) {
  // A glass ball (ior 1.5) in front of a wall half red (x < 0), half green: like a lens, it
  // shows the left side on the right.
  scene::Scene s;
  s.ambient = {1, 1, 1};
  scene::Material red = Matte({1, 0, 0}), green = Matte({0, 1, 0});
  scene::Material glass = Matte({1, 1, 1});
  glass.transparency = 1;
  glass.kd = 0;
  glass.ior = 1.5;
  s.materials = {red, green, glass};
  s.boxes = {{{-5, 0, 20}, {10, 20, 1}, Mat3::Identity(), 0},
             {{5, 0, 20}, {10, 20, 1}, Mat3::Identity(), 1}};
  s.spheres = {{{0, 0, 5}, 1, 2}};
  const Tracer tracer(s, 1);
  std::uint64_t rays = 0;
  const Vec3 right_of_centre = tracer.Trace({{0, 0, 0}, Normalize({0.1, 0, 5})}, 5, &rays);
  EXPECT_GT(right_of_centre.x, 0.9);
  EXPECT_LT(right_of_centre.y, 0.1);
}

TEST(Patterns, CheckerParityOfTheCells) {
  scene::Pattern checker;
  checker.kind = scene::PatternKind::kChecker;
  EXPECT_EQ(PatternValue(checker, {0.5, 0.5, 0.5}), 0);
  EXPECT_EQ(PatternValue(checker, {1.5, 0.5, 0.5}), 1);
  EXPECT_EQ(PatternValue(checker, {-0.5, 0.5, 0.5}), 1);  // floor(-0.5) = -1
  EXPECT_EQ(PatternValue(checker, {1.5, 1.5, 0.5}), 0);
  // A plane on a cell boundary (y = 0, or a hair below) is one colour.
  EXPECT_EQ(PatternValue(checker, {0.5, -1e-12, 0.5}), 0);
}

TEST(Patterns, StripesRingsAndGradient) {
  scene::Pattern p;
  p.kind = scene::PatternKind::kStripes;
  EXPECT_EQ(PatternValue(p, {1.5, 7, 7}), 1);
  EXPECT_EQ(PatternValue(p, {2.5, 7, 7}), 0);
  p.kind = scene::PatternKind::kRings;
  EXPECT_EQ(PatternValue(p, {0.6, 9, 0.8}), 1);  // radius 1
  EXPECT_EQ(PatternValue(p, {0.3, 9, 0.4}), 0);  // radius 0.5
  p.kind = scene::PatternKind::kGradient;
  EXPECT_NEAR(PatternValue(p, {0, 2.25, 0}), 0.25, 1e-12);
  EXPECT_NEAR(PatternValue(p, {0, -0.25, 0}), 0.75, 1e-12);
}

TEST(Patterns, ColourBlendsColorAndColor2AndFollowsTheScale) {
  scene::Material m = Matte({1, 0, 0});
  m.pattern.kind = scene::PatternKind::kChecker;
  m.pattern.color2 = {0, 0, 1};
  m.pattern.scale = 2;
  const scene::Scene s;
  ExpectVecNear(SurfaceColour(m, {1.5, 0.5, 0.5}, s), {1, 0, 0});  // 0.75: cell 0
  ExpectVecNear(SurfaceColour(m, {2.5, 0.5, 0.5}, s), {0, 0, 1});  // 1.25: cell 1
}

TEST(Patterns, PatternMovesTurnsAndScalesWithTheObject) {
  scene::Material m = Matte({1, 0, 0});
  m.pattern.kind = scene::PatternKind::kStripes;
  m.pattern.color2 = {0, 0, 1};
  const scene::Scene s;
  const scene::Material moved = scene::Translated(m, {1, 0, 0});
  ExpectVecNear(SurfaceColour(moved, {1.5, 0, 0}, s), {1, 0, 0});  // was x = 0.5
  const scene::Material scaled = scene::Scaled(m, 4);
  ExpectVecNear(SurfaceColour(scaled, {5, 0, 0}, s), {0, 0, 1});  // was x = 1.25
  const scene::Material turned = scene::Rotated(m, RotationXYZ({0, 0, kPi / 2}));
  // Turned a quarter about z, the stripes across x now run across y: (0, 1.5) was (1.5, 0).
  ExpectVecNear(SurfaceColour(turned, {0, 1.5, 0}, s), {0, 0, 1});
  // An unpatterned material is untouched by transformations (interning stays as it was).
  EXPECT_EQ(scene::Translated(Matte({1, 0, 0}), {1, 2, 3}), Matte({1, 0, 0}));
}

TEST(Patterns, NoiseIsZeroOnTheLatticeBoundedAndDeterministic) {
  EXPECT_EQ(PerlinNoise({3, -2, 7}), 0);
  double low = 0, high = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p{i * 0.137, i * 0.071 - 3, i * 0.0193};
    const double n = PerlinNoise(p);
    low = std::min(low, n);
    high = std::max(high, n);
    EXPECT_EQ(n, PerlinNoise(p));
    EXPECT_GE(Turbulence(p), 0);
  }
  EXPECT_GE(low, -1.1);
  EXPECT_LE(high, 1.1);
  EXPECT_LT(low, -0.3);  // it does vary
  EXPECT_GT(high, 0.3);
}

TEST(Patterns, MarbleAndWoodAreTriangleWaves) {
  scene::Pattern p;
  p.kind = scene::PatternKind::kMarble;
  EXPECT_NEAR(PatternValue(p, {0.5, 3, 3}), 0.5, 1e-12);
  EXPECT_NEAR(PatternValue(p, {1, 3, 3}), 1, 1e-12);
  EXPECT_NEAR(PatternValue(p, {2, 3, 3}), 0, 1e-12);
  p.kind = scene::PatternKind::kWood;
  EXPECT_NEAR(PatternValue(p, {0.6, 0.8, 5}), 1, 1e-12);  // radius 1 about z
}

TEST(Textures, PlanarImageCoversTheUnitSquareOfXyWithTheTopRowUp) {
  scene::Scene s;
  s.images = {{"quad.png", 2, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255}}};
  scene::Material m;
  m.pattern.kind = scene::PatternKind::kImage;
  ExpectVecNear(SurfaceColour(m, {0.25, 0.75, 0}, s), {1, 0, 0});   // top left
  ExpectVecNear(SurfaceColour(m, {0.75, 0.75, 0}, s), {0, 1, 0});   // top right
  ExpectVecNear(SurfaceColour(m, {0.25, 0.25, 9}, s), {0, 0, 1});   // bottom left, any z
  ExpectVecNear(SurfaceColour(m, {1.75, -0.75, 0}, s), {1, 1, 1});  // repeated
}

TEST(Textures, SphericalAndCylindricalMappings) {
  double u, v;
  ImageCoordinates(scene::Mapping::kSpherical, {0, 1, 0}, &u, &v);
  EXPECT_NEAR(v, 1, 1e-12);  // the north pole is the top row
  ImageCoordinates(scene::Mapping::kSpherical, {0, 0, -1}, &u, &v);
  EXPECT_NEAR(u, 0.5, 1e-12);  // longitude 0 toward -z, the image's middle
  EXPECT_NEAR(v, 0.5, 1e-12);  // the equator
  ImageCoordinates(scene::Mapping::kSpherical, {1, 0, 0}, &u, &v);
  EXPECT_NEAR(u, 0.75, 1e-12);
  ImageCoordinates(scene::Mapping::kCylindrical, {-1, 2.25, 0}, &u, &v);
  EXPECT_NEAR(u, 0.25, 1e-12);
  EXPECT_NEAR(v, 0.25, 1e-12);
}

}  // namespace
}  // namespace lancer::render
