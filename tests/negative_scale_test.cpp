// A negative `scale` factor is a point reflection through the origin (docs/language.md,
// "Transformations"): scenes built with one render as the scene they describe. The pixel
// values are worked out from the shading formula of section 6, not taken from a render.
#include <gtest/gtest.h>

#include <string>

#include "render_text.h"

namespace lancer {
namespace {

constexpr int kSize = 64;

using testing::RenderText;

int Red(const render::Image& image, int column, int row) {
  return testing::PixelAt(image, column, row).r;
}

TEST(NegativeScale, AReflectedSceneRendersAsTheSceneItDescribes) {
  // Each shape behind the camera, reflected through the origin, lands in front of it.
  const render::Image reflected = RenderText(R"(
    ambient 0.2
    put light rotation 0.3, 0, 0.2 intensity 1 end
    put scale box center 0.5, 0, -6 length 2, 1, 1 rotation 0.3, 0.5, 0.1 color 255, 0, 0 end by -1 end
    put scale sphere center 1.5, 0.5, -7 radius 0.7 ks 0.5 end by -1 end
    put scale plane shift 1.5 end by -1 end
  )");
  const render::Image direct = RenderText(R"(
    ambient 0.2
    put light rotation 0.3, 0, 0.2 intensity 1 end
    put box center -0.5, 0, 6 length 2, 1, 1 rotation 0.3, 0.5, 0.1 color 255, 0, 0 end
    put sphere center -1.5, -0.5, 7 radius 0.7 ks 0.5 end
    put plane shift -1.5 end
  )");
  ASSERT_EQ(reflected.rgb.size(), static_cast<std::size_t>(kSize * kSize * 3));
  EXPECT_EQ(reflected.rgb, direct.rgb);
}

// The box from (0, 0, -6), behind the eye, is at (0, 0, 6) once reflected: the centre pixel
// sees its face toward the camera, lit by the ambient light alone (the light comes from
// above, along that face): colour 0.5 * 1, pixel round(255 * 0.5) = 128 (127 or 128 after
// rounding in float). Unreflected, the box would be behind the eye and the pixel black.
TEST(NegativeScale, ABoxIsMovedThroughTheOrigin) {
  const render::Image image = RenderText(
      "ambient 0.5 put light intensity 1 end "
      "put scale box center 0, 0, -6 length 2, 2, 2 end by -1 end");
  EXPECT_NEAR(Red(image, kSize / 2, kSize / 2), 128, 1);
}

// The plane y = 1 reflected is the floor y = -1. Lit straight from above with no ambient,
// the floor is 1 * kd * (N.L = 1) * colour 1: level 255 at the bottom row; the top row sees
// nothing: 0. Unreflected (a ceiling at y = 1, lit from above on its far side) both rows
// would be 0.
TEST(NegativeScale, APlaneIsReflectedToTheOtherSide) {
  const render::Image image =
      RenderText("ambient 0 put light intensity 1 end put scale plane shift 1 end by -1 end");
  EXPECT_EQ(Red(image, kSize / 2, kSize - 1), 255);
  EXPECT_EQ(Red(image, kSize / 2, 0), 0);
}

// A light reflected through the origin travels up instead of down: the lower half of a
// sphere in front of the camera is lit and the upper half dark (no ambient), the reverse of
// the same light unreflected. The sphere, 5 away with radius 1, covers about 15 pixels each
// side of the centre in a 64-pixel image with the default 0.8 rad field of view.
TEST(NegativeScale, ALightIsReversed) {
  const std::string sphere = " put sphere center 0, 0, 5 radius 1 end";
  const render::Image up =
      RenderText("ambient 0 put scale light intensity 1 end by -1 end" + sphere);
  const render::Image down = RenderText("ambient 0 put light intensity 1 end" + sphere);
  const int upper = kSize / 2 - 10, lower = kSize / 2 + 10;
  EXPECT_EQ(Red(up, kSize / 2, upper), 0);
  EXPECT_GT(Red(up, kSize / 2, lower), 100);
  EXPECT_GT(Red(down, kSize / 2, upper), 100);
  EXPECT_EQ(Red(down, kSize / 2, lower), 0);
}

}  // namespace
}  // namespace lancer
