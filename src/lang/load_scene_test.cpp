// Tests of the whole front end (parser, checker, interpreter) through LoadScene.
#include "lang/load_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace lancer::lang {
namespace {

LoadResult Load(const std::string& text, const Limits& limits = {}) {
  return LoadScene(SourceFile("test.scn", text), limits);
}

std::vector<DiagnosticKind> Kinds(const LoadResult& result) {
  std::vector<DiagnosticKind> kinds;
  for (const Diagnostic& d : result.diagnostics) kinds.push_back(d.kind);
  return kinds;
}

TEST(LoadScene, AnnexABuildsTheSceneItDescribes) {
  std::ifstream in(std::string(LANCER_SOURCE_DIR) + "/examples/annex-a.scn");
  std::stringstream text;
  text << in.rdbuf();
  const LoadResult result = Load(text.str());
  ASSERT_TRUE(result.scene) << result.diagnostics.size();
  const scene::Scene& scene = *result.scene;
  EXPECT_EQ(scene.ambient, (Vec3{0.4, 0.4, 0.4}));
  EXPECT_EQ(scene.camera.distance, 5000);
  EXPECT_EQ(scene.camera.angle, 0.8);
  ASSERT_EQ(scene.lights.size(), 1u);
  EXPECT_EQ(scene.lights[0].direction, (Vec3{0, -1, 0}));
  EXPECT_EQ(scene.lights[0].intensity, (Vec3{0.3, 0.3, 0.3}));
  // The big sphere first, then the five copies of 'boule', 300 apart along x.
  ASSERT_EQ(scene.spheres.size(), 6u);
  EXPECT_EQ(scene.spheres[0].center, (Vec3{0, -500, 8000}));
  EXPECT_EQ(scene.spheres[0].radius, 2000);
  for (int i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(scene.spheres[1 + i].center.x, -500.0 + 300 * i);
    EXPECT_EQ(scene.spheres[1 + i].center.y, -450);
    EXPECT_EQ(scene.spheres[1 + i].radius, 100);
  }
  const scene::Material& red = scene.materials[scene.spheres[1].material];
  EXPECT_EQ(red.kd, 1);
  EXPECT_EQ(red.ks, 1);
  EXPECT_EQ(red.reflect, 1);  // defaults to ks
  EXPECT_EQ(red.phong, 2);
  EXPECT_DOUBLE_EQ(red.color.x, 1.0);
  EXPECT_DOUBLE_EQ(red.color.y, 20 / 255.0);
  ASSERT_EQ(scene.planes.size(), 1u);
  EXPECT_NEAR(scene.planes[0].normal.y, std::cos(0.08), 1e-12);
  EXPECT_NEAR(scene.planes[0].normal.z, std::sin(0.08), 1e-12);
  EXPECT_EQ(scene.planes[0].shift, -520);
}

TEST(LoadScene, TexturesAreInternedAndDefaulted) {
  const LoadResult result = Load(
      "put sphere center 0,0,0 radius 1 end put sphere center 1,0,0 radius 1 end "
      "put sphere center 2,0,0 radius 1 ks 0.5 end");
  ASSERT_TRUE(result.scene);
  ASSERT_EQ(result.scene->materials.size(), 2u);
  const scene::Material& plain = result.scene->materials[0];
  EXPECT_EQ(plain.kd, 1);
  EXPECT_EQ(plain.ks, 0);
  EXPECT_EQ(plain.phong, 1);
  EXPECT_EQ(plain.color, (Vec3{1, 1, 1}));
  EXPECT_EQ(result.scene->materials[1].reflect, 0.5);
}

TEST(LoadScene, TransformationsComposeOnEveryKind) {
  const LoadResult result = Load(R"(
    let s = sphere center 1, 0, 0 radius 1 end
    put scale translate s by 0, 1, 0 end by 2 end
    put rotate plane shift 1 end by 0, 0, pi / 2 end
    put translate plane shift 1 end by 0, 3, 0 end
    put rotate box center 1, 0, 0 length 1, 2, 3 end by 0, pi / 2, 0 end
    put rotate light intensity 1 end by pi / 2, 0, 0 end
    put translate light intensity 1 end by 5, 5, 5 end
  )");
  ASSERT_TRUE(result.scene);
  const scene::Scene& scene = *result.scene;
  EXPECT_EQ(scene.spheres[0].center, (Vec3{2, 2, 0}));
  EXPECT_EQ(scene.spheres[0].radius, 2);
  EXPECT_NEAR(scene.planes[0].normal.x, -1, 1e-12);  // Rz(pi/2) turns +y to -x
  EXPECT_EQ(scene.planes[1].shift, 4);
  EXPECT_NEAR(scene.boxes[0].center.z, -1, 1e-12);  // Ry(pi/2) turns +x to -z
  EXPECT_NEAR(scene.boxes[0].orientation.Column(0).z, -1, 1e-12);
  EXPECT_NEAR(scene.lights[0].direction.z, -1, 1e-12);  // Rx(pi/2) turns -y to -z
  EXPECT_EQ(scene.lights[1].direction, (Vec3{0, -1, 0}));
}

TEST(LoadScene, ProceduresSeeGlobalsAboveThemAndCallEachOtherInAnyOrder) {
  const LoadResult result = Load(R"(
    let r = 2
    even(4)
    proc even(entier n) if n > 0 then odd(n - 1) else put sphere center 0,0,0 radius r end end end
    proc odd(entier n) if n > 0 then even(n - 1) end end
  )");
  ASSERT_TRUE(result.scene) << (result.diagnostics.empty() ? "" : result.diagnostics[0].message);
  ASSERT_EQ(result.scene->spheres.size(), 1u);
  EXPECT_EQ(result.scene->spheres[0].radius, 2);
}

TEST(LoadScene, StatementsRunInTheOrderWrittenEvenWhenACallWaits) {
  const LoadResult result = Load(R"(
    put sphere center 1, 0, 0 radius 1 end
    p()
    put sphere center 3, 0, 0 radius 1 end
    proc p() put sphere center 2, 0, 0 radius 1 end end
    put sphere center 4, 0, 0 radius 1 end
  )");
  ASSERT_TRUE(result.scene);
  ASSERT_EQ(result.scene->spheres.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(result.scene->spheres[i].center.x, i + 1);
}

TEST(LoadScene, LetInABranchEndsWithTheBranch) {
  const LoadResult result = Load("if true then let x = 1 end put sphere center x,0,0 radius 1 end");
  EXPECT_EQ(Kinds(result), std::vector<DiagnosticKind>{DiagnosticKind::UnknownVariable});
}

TEST(LoadScene, ProceduresDoNotSeeTheirCallersVariables) {
  const LoadResult result = Load("proc p() put sphere center y,0,0 radius 1 end end let y = 1 p()");
  EXPECT_EQ(Kinds(result), std::vector<DiagnosticKind>{DiagnosticKind::UnknownVariable});
}

TEST(LoadScene, DeepRecursionRuns) {
  const LoadResult result = Load(R"(
    proc down(entier n) if n > 0 then down(n - 1) else put sphere center 0,0,0 radius 1 end end end
    down(150000)
  )");
  ASSERT_TRUE(result.scene);
  EXPECT_EQ(result.scene->spheres.size(), 1u);
}

TEST(LoadScene, RuntimeErrorsCarryTheCallsOnTheWay) {
  const LoadResult result = Load(R"(proc p(entier n)
  if n > 0 then p(n - 1) else put sphere center 0,0,0 radius 1 color 510 + n, 0, 0 end end
end
p(10)
)");
  ASSERT_EQ(result.diagnostics.size(), 1u);
  const Diagnostic& d = result.diagnostics[0];
  EXPECT_EQ(d.kind, DiagnosticKind::ColourOutOfRange);
  EXPECT_EQ(d.message, "colour component 510 is outside 0..255");
  ASSERT_EQ(d.notes.size(), 4u);  // three innermost calls and the outermost
  EXPECT_NE(d.notes[3].message.find("7 calls in between"), std::string::npos) << d.notes[3].message;
}

TEST(LoadScene, IntegerArithmeticNeverWraps) {
  const LoadResult result = Load(
      "proc p(entier n) let m = n * n * n put sphere center m,0,0 radius 1 end end p(3000000)");
  EXPECT_EQ(Kinds(result), std::vector<DiagnosticKind>{DiagnosticKind::IntegerOverflow});
}

TEST(LoadScene, DivisionGivesAFloatAndFloorAnInteger) {
  const LoadResult result =
      Load("proc p(entier n) put sphere center 0,0,0 radius n end end p(floor(7 / 2)) p(7 / 2)");
  EXPECT_EQ(Kinds(result), std::vector<DiagnosticKind>{DiagnosticKind::ArgumentType});
}

TEST(LoadScene, LimitsStopRunawayScenes) {
  Limits limits;
  limits.max_recursion_depth = 100;
  EXPECT_EQ(Kinds(Load("proc p() p() end p()", limits)),
            std::vector<DiagnosticKind>{DiagnosticKind::RecursionTooDeep});
  limits = {};
  limits.max_steps = 1000;
  EXPECT_EQ(Kinds(Load("proc p(entier n) if n > 0 then p(n - 1) p(n - 1) end end p(60)", limits)),
            std::vector<DiagnosticKind>{DiagnosticKind::TooManySteps});
  limits = {};
  limits.max_objects = 10;
  EXPECT_EQ(Kinds(Load("proc p(entier n) put light intensity 1 end p(n + 1) end p(0)", limits)),
            std::vector<DiagnosticKind>{DiagnosticKind::TooManyObjects});
  limits = {};
  limits.max_nesting = 50;
  EXPECT_EQ(
      Kinds(Load("let x = " + std::string(200000, '(') + "1" + std::string(200000, ')'), limits)),
      std::vector<DiagnosticKind>{DiagnosticKind::NestingTooDeep});
}

TEST(LoadScene, OneMistakeGivesOneMessageAndTheRestIsChecked) {
  const LoadResult result = Load(R"(
    let a = 1 + * 2
    put sphere center 0,0,0 radius 1 end
    let b = nope
    put sphere center 0,0,0 radius 1 color 256,0,0 end
  )");
  EXPECT_EQ(Kinds(result), (std::vector<DiagnosticKind>{DiagnosticKind::ExpectedExpression,
                                                        DiagnosticKind::UnknownVariable,
                                                        DiagnosticKind::ColourOutOfRange}));
}

TEST(LoadScene, AProcedureCalledAboveAGlobalItUsesSeesItsValue) {
  // Every top-level value is a constant known while checking, so order does not matter.
  const LoadResult result = Load("p() let g = 2 proc p() put sphere center g,0,0 radius g end end");
  ASSERT_TRUE(result.scene);
  EXPECT_EQ(result.scene->spheres[0].radius, 2);
}

}  // namespace
}  // namespace lancer::lang
