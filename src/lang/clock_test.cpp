// The predefined 'clock' (animation time) through LoadScene.
#include <gtest/gtest.h>

#include "lang/load_scene.h"

namespace lancer::lang {
namespace {

LoadResult Load(const std::string& text, double clock) {
  LoadOptions options;
  options.clock = clock;
  return LoadScene(SourceFile("clock.scn", text), Limits{}, options);
}

TEST(Clock, IsZeroByDefault) {
  const LoadResult result =
      LoadScene(SourceFile("clock.scn", "put sphere center clock, 0, 5 radius 1 end\n"), Limits{});
  ASSERT_TRUE(result.scene);
  ASSERT_EQ(result.scene->spheres.size(), 1u);
  EXPECT_EQ(result.scene->spheres[0].center.x, 0);
}

TEST(Clock, IsAFlottantReadAtTopLevelAndInProcedures) {
  const LoadResult result = Load(
      "let x = 2 * clock\n"
      "proc ball(flottant r)\n"
      "  put sphere center x, clock, 5 radius r end\n"
      "end\n"
      "ball(clock + 1)\n",
      0.25);
  ASSERT_TRUE(result.scene) << result.diagnostics.size();
  ASSERT_EQ(result.scene->spheres.size(), 1u);
  EXPECT_EQ(result.scene->spheres[0].center, (Vec3{0.5, 0.25, 5}));
  EXPECT_EQ(result.scene->spheres[0].radius, 1.25);
}

TEST(Clock, ALetShadowsIt) {
  const LoadResult result =
      Load("let clock = 3\nput sphere center clock, 0, 5 radius 1 end\n", 0.5);
  ASSERT_TRUE(result.scene);
  EXPECT_EQ(result.scene->spheres[0].center.x, 3);
}

TEST(Clock, IsNotAnEntier) {
  // 'entier' parameters do not accept a 'flottant'.
  const LoadResult result = Load("proc p(entier n) end\np(clock)\n", 1);
  EXPECT_FALSE(result.scene);
  ASSERT_FALSE(result.diagnostics.empty());
  EXPECT_EQ(result.diagnostics[0].kind, DiagnosticKind::ArgumentType);
}

TEST(Clock, ValuesThatOnlySomeFramesReachAreErrorsOfThoseFrames) {
  const std::string text = "put sphere center 0, 0, 5 radius 1 / clock end\n";
  EXPECT_TRUE(Load(text, 0.5).scene);
  const LoadResult at_zero = Load(text, 0);
  EXPECT_FALSE(at_zero.scene);
  ASSERT_EQ(at_zero.diagnostics.size(), 1u);
  EXPECT_EQ(at_zero.diagnostics[0].kind, DiagnosticKind::DivisionByZero);
}

TEST(Clock, AMisspeltClockIsSuggested) {
  const LoadResult result = Load("put sphere center clok, 0, 5 radius 1 end\n", 0);
  ASSERT_EQ(result.diagnostics.size(), 1u);
  EXPECT_NE(result.diagnostics[0].message.find("did you mean 'clock'?"), std::string::npos)
      << result.diagnostics[0].message;
}

}  // namespace
}  // namespace lancer::lang
