// The scene language's camera, background, light, transparency and pattern properties,
// through LoadScene: each property lands where docs/language.md says.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "geometry/vec3_testing.h"
#include "lang/load_scene.h"

namespace lancer::lang {
namespace {

scene::Scene Load(const std::string& text) {
  const LoadResult result = LoadScene(SourceFile("test.scn", text), {});
  EXPECT_TRUE(result.scene) << (result.diagnostics.empty() ? "" : result.diagnostics[0].message);
  return result.scene ? *result.scene : scene::Scene{};
}

TEST(Extensions, CameraPlacementAndBackground) {
  const scene::Scene s = Load(
      "camera position 0, 2, -10 look_at 0, 0, 5 up 1, 1, 0 angle 0.9 distance 0 end\n"
      "background 51, 102, 255\n");
  EXPECT_EQ(s.camera.position, (Vec3{0, 2, -10}));
  EXPECT_EQ(s.camera.look_at, (Vec3{0, 0, 5}));
  EXPECT_EQ(s.camera.up, (Vec3{1, 1, 0}));
  EXPECT_EQ(s.camera.distance, 0);
  ExpectVecNear(s.background, {0.2, 0.4, 1});
}

TEST(Extensions, LookAtDefaultsToOneStepForwardFromThePosition) {
  const scene::Scene s = Load("camera position 1, 2, 3 end\n");
  EXPECT_EQ(s.camera.look_at, (Vec3{1, 2, 4}));
}

TEST(Extensions, WideAngleCameraIsAccepted) {
  EXPECT_EQ(Load("camera angle 6.283185307179586 end\n").camera.angle, 6.283185307179586);
}

TEST(Extensions, LightKindsFromTheirProperties) {
  const scene::Scene s = Load(
      "put light intensity 1 end\n"
      "put light position 1, 2, 3 intensity 0.5 fade_distance 4 end\n"
      "put light position 0, 5, 0 look_at 0, 0, 0 intensity 1 angle 0.3 falloff 0.5 "
      "radius 0.2 end\n");
  ASSERT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.lights[0].kind, scene::LightKind::kDirectional);
  EXPECT_EQ(s.lights[1].kind, scene::LightKind::kPoint);
  EXPECT_EQ(s.lights[1].position, (Vec3{1, 2, 3}));
  EXPECT_EQ(s.lights[1].fade_distance, 4);
  EXPECT_EQ(s.lights[1].fade_power, 2);
  EXPECT_EQ(s.lights[2].kind, scene::LightKind::kSpot);
  ExpectVecNear(s.lights[2].direction, {0, -1, 0});
  EXPECT_EQ(s.lights[2].angle, 0.3);
  EXPECT_EQ(s.lights[2].falloff, 0.5);
  EXPECT_EQ(s.lights[2].radius, 0.2);
  EXPECT_EQ(s.lights[2].samples, 16);
}

TEST(Extensions, SpotDefaultsAreThoseOfPovRay) {
  const scene::Scene s = Load("put light position 0, 5, 0 look_at 0, 0, 0 intensity 1 end\n");
  EXPECT_NEAR(s.lights[0].angle, std::acos(-1.0) / 6, 1e-15);    // 30 degrees
  EXPECT_NEAR(s.lights[0].falloff, std::acos(-1.0) / 4, 1e-15);  // 45 degrees
}

TEST(Extensions, TransformsMoveALightsPosition) {
  const scene::Scene s = Load(
      "put scale translate light position 1, 0, 0 intensity 1 radius 1 end by 0, 1, 0 end "
      "by 2 end\n");
  EXPECT_EQ(s.lights[0].position, (Vec3{2, 2, 0}));
  EXPECT_EQ(s.lights[0].radius, 2);
}

TEST(Extensions, MaterialProperties) {
  const scene::Scene s = Load(
      "put sphere center 0, 0, 5 radius 1 transparency 0.75 ior 1.5 fresnel reflect 1 "
      "pattern marble color2 0, 0, 255 pattern_scale 2 turbulence 0.5 end\n");
  const scene::Material& m = s.materials[s.spheres[0].material];
  EXPECT_EQ(m.transparency, 0.75);
  EXPECT_EQ(m.ior, 1.5);
  EXPECT_TRUE(m.fresnel);
  EXPECT_EQ(m.reflect, 1);
  EXPECT_EQ(m.pattern.kind, scene::PatternKind::kMarble);
  EXPECT_EQ(m.pattern.color2, (Vec3{0, 0, 1}));
  EXPECT_EQ(m.pattern.scale, 2);
  EXPECT_EQ(m.pattern.turbulence, 0.5);
}

TEST(Extensions, PatternFollowsTransformsOfItsShape) {
  const scene::Scene s =
      Load("put translate sphere center 0, 0, 0 radius 1 pattern checker end by 3, 0, 0 end\n");
  const scene::Material& m = s.materials[s.spheres[0].material];
  EXPECT_EQ(s.spheres[0].center, (Vec3{3, 0, 0}));
  EXPECT_EQ(m.pattern.to_object.Apply({3.5, 0.5, 0.5}), (Vec3{0.5, 0.5, 0.5}));
}

TEST(Extensions, BackgroundIsNotAReservedWord) {
  const scene::Scene s =
      Load("let background = 2\nput sphere center 0,0,5 radius background end\n");
  EXPECT_EQ(s.spheres[0].radius, 2);
  EXPECT_EQ(s.background, (Vec3{0, 0, 0}));
}

// The x of each sphere a scene puts, in order.
std::vector<double> Xs(const std::string& text) {
  std::vector<double> xs;
  for (const scene::Sphere& sphere : Load(text).spheres) xs.push_back(sphere.center.x);
  return xs;
}

// A loop over 'entier's ends at the last value it reaches without overflowing, up or down,
// and a 'flottant' loop at the last k with first + k * step within the bound (with its slack).
TEST(Extensions, LoopsEndAtTheLastValueWithinTheBound) {
  EXPECT_EQ(Xs("for i = 9223372036854775805 to 9223372036854775807\n"
               "  put sphere center i - 9223372036854775800, 0, 5 radius 0.1 end\nend\n"),
            (std::vector<double>{5, 6, 7}));
  EXPECT_EQ(Xs("for i = 9223372036854775800 to 9223372036854775807 step 5\n"
               "  put sphere center i - 9223372036854775800, 0, 5 radius 0.1 end\nend\n"),
            (std::vector<double>{0, 5}));
  EXPECT_EQ(Xs("for i = -9223372036854775806 to -9223372036854775807 - 1 step -1\n"
               "  put sphere center i + 9223372036854775800, 0, 5 radius 0.1 end\nend\n"),
            (std::vector<double>{-6, -7, -8}));
  EXPECT_EQ(Xs("for i = 7 to 0 step -3\n  put sphere center i, 0, 5 radius 0.1 end\nend\n"),
            (std::vector<double>{7, 4, 1}));
  EXPECT_EQ(Xs("for i = 1 to 0\n  put sphere center i, 0, 5 radius 0.1 end\nend\n"
               "put sphere center 9, 0, 5 radius 0.1 end\n"),
            (std::vector<double>{9}));
  EXPECT_EQ(Xs("for x = 0 to 1 step 0.25\n  put sphere center x, 0, 5 radius 0.1 end\nend\n"),
            (std::vector<double>{0, 0.25, 0.5, 0.75, 1}));
  EXPECT_EQ(Xs("for x = 1 to 0.3 step -0.35\n  put sphere center x, 0, 5 radius 0.1 end\nend\n"),
            (std::vector<double>{1, 1 - 0.35, 1 + 2 * -0.35}));
}

}  // namespace
}  // namespace lancer::lang
