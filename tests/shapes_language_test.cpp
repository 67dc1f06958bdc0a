// The shapes and CSG operations of the language, rendered: what each scene draws is worked
// out from the camera's geometry (docs/language.md, section 6), not taken from a render.
//
// The default camera is at the origin looking along +z with a horizontal field of view of
// 0.8 rad: a point (x, y, z) in front of it lands on the screen at (x / z, y / z), and pixel
// (column, row) of a W x W image looks through screen point
// ((2 (column + 0.5) / W - 1) h, (1 - 2 (row + 0.5) / W) h) with h = tan(0.4).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "render_text.h"

namespace lancer {
namespace {

constexpr int kSize = 64;
const double kHalfWidth = std::tan(0.4);

using testing::PixelAt;
using testing::RenderText;
using testing::Rgb;

// The pixel whose centre looks through screen point (x, y) (the nearest one).
Rgb PixelThrough(const render::Image& image, double x, double y) {
  const int column = static_cast<int>(std::floor((x / kHalfWidth + 1) * kSize / 2));
  const int row = static_cast<int>(std::floor((1 - y / kHalfWidth) * kSize / 2));
  return PixelAt(image, column, row);
}

// For every pixel whose screen point `region` says is inside (1) or outside (-1), the red
// level is 255 or 0; 0 from `region` means too near the edge to say. Returns the number of
// pixels checked inside.
int ExpectRegion(const render::Image& image, const std::function<int(double, double)>& region) {
  int inside = 0;
  for (int row = 0; row < kSize; ++row) {
    for (int column = 0; column < kSize; ++column) {
      const double x = (2 * (column + 0.5) / kSize - 1) * kHalfWidth;
      const double y = (1 - 2 * (row + 0.5) / kSize) * kHalfWidth;
      const int expected = region(x, y);
      if (expected == 0) continue;
      inside += expected > 0;
      EXPECT_EQ(PixelAt(image, column, row).r, expected > 0 ? 255 : 0)
          << "pixel " << column << ", " << row << " (screen " << x << ", " << y << ")";
    }
  }
  return inside;
}

// 1 inside the ring lo < r < hi of the screen, -1 outside, 0 within `margin` of its edges.
std::function<int(double, double)> Ring(double lo, double hi, double margin = 0.004) {
  return [=](double x, double y) {
    const double r = std::hypot(x, y);
    if (r > lo + margin && r < hi - margin) return 1;
    if (r < lo - margin || r > hi + margin) return -1;
    return 0;
  };
}

// Ambient light 1 and no light: every surface shows its colour, the background is black.
const std::string kFlat = "ambient 1 ";

// A cylinder seen along its axis is the disc of its near cap: radius 1 at depth 8 is the
// screen disc of radius 1/8 (the side, parallel to the axis, hides behind the cap).
TEST(ShapesLanguage, ACylinderSeenEndOnIsADisc) {
  const render::Image image =
      RenderText(kFlat + "put cylinder base 0, 0, 8  apex 0, 0, 10  radius 1 end");
  EXPECT_GT(ExpectRegion(image, Ring(-1, 1.0 / 8)), 200);  // about pi (9.46 px)^2 = 281
}

// Open, the same cylinder shows its inside wall between the rims: the rays through screen
// radius r meet the wall at depth 1 / r, which lies between 8 and 10 for 1/10 < r < 1/8.
TEST(ShapesLanguage, AnOpenCylinderSeenEndOnIsARing) {
  const render::Image image =
      RenderText(kFlat + "put cylinder open  radius 1  apex 0, 0, 10  base 0, 0, 8 end");
  EXPECT_GT(ExpectRegion(image, Ring(1.0 / 10, 1.0 / 8)), 50);
}

// A disc facing the camera at depth 5 with radius 1 and hole 0.5: the ring 0.1 < r < 0.2.
TEST(ShapesLanguage, ADiscWithAHoleIsARing) {
  const render::Image image = RenderText(
      kFlat + "let n = [0, 0, -1] put disc center 0, 0, 5  normal n  radius 1  hole 0.5 end");
  EXPECT_GT(ExpectRegion(image, Ring(0.1, 0.2)), 100);
}

// A cone from a base of radius 1 at depth 10 to its point at depth 5, seen from the point:
// its outline is the base's rim, the screen disc of radius 1/10.
TEST(ShapesLanguage, APointedConeSeenFromItsTipIsADisc) {
  const render::Image image =
      RenderText(kFlat + "put cone base 0, 0, 10  base_radius 1  apex 0, 0, 5  apex_radius 0 end");
  EXPECT_GT(ExpectRegion(image, Ring(-1, 0.1)), 100);
}

// A triangle at depth 5 with corners (-1, -1), (1, -1), (0, 1) is the screen triangle
// (-0.2, -0.2), (0.2, -0.2), (0, 0.2): inside when above y = -0.2 and below both slanted
// edges y = 0.2 - 2 |x|.
TEST(ShapesLanguage, ATriangleIsItsProjection) {
  const render::Image image =
      RenderText(kFlat + "put triangle c 0, 1, 5  a -1, -1, 5  b [1, -1, 5] end");
  const double m = 0.01;
  EXPECT_GT(ExpectRegion(image,
                         [&](double x, double y) {
                           const double edge = std::min(y + 0.2, 0.2 - 2 * std::abs(x) - y);
                           return edge > m ? 1 : edge < -2.5 * m ? -1 : 0;
                         }),
            100);
}

// A torus lies in its own x-z plane (POV-Ray's): from the origin, one around (0, 0, 10)
// with major radius 2 and minor 0.5 is seen edge on, its tube crossing the screen's x axis at
// x = +-0.2; turned by pi/2 about x it faces the camera, and its tube rings the screen centre
// (0.2 +- 0.05 from it).
TEST(ShapesLanguage, ATorusLiesInItsXZPlane) {
  const std::string torus = "torus center 0, 0, 10  major 2  minor 0.5";
  const render::Image flat = RenderText(kFlat + "put " + torus + " end");
  EXPECT_EQ(PixelThrough(flat, 0.2, 0).r, 255);
  EXPECT_EQ(PixelThrough(flat, -0.2, 0).r, 255);
  EXPECT_EQ(PixelThrough(flat, 0, 0.2).r, 0);
  EXPECT_EQ(PixelThrough(flat, 0, 0).r, 255);  // the far side of the ring, behind the centre
  const render::Image facing = RenderText(kFlat + "put " + torus + " rotation pi / 2, 0, 0 end");
  EXPECT_GT(ExpectRegion(facing,
                         [](double x, double y) {
                           const double off = std::abs(std::hypot(x, y) - 0.2);
                           return off < 0.03 ? 1 : off > 0.07 ? -1 : 0;
                         }),
            100);
}

// translate, rotate and scale move the new shapes: a disc of radius 1 built at the origin,
// scaled by 2, turned to face the camera and moved to depth 10 is the screen disc of radius
// 2/10.
TEST(ShapesLanguage, TransformsApplyToTheNewShapes) {
  const render::Image image = RenderText(kFlat +
                                         "put translate rotate scale disc center 0, 0, 0 radius 1 "
                                         "end by 2 end by pi / 2, 0, 0 end by 0, 0, 10 end");
  EXPECT_GT(ExpectRegion(image, Ring(-1, 0.2)), 300);
}

// A difference keeps its cutter's texture on the cut faces: a green cube (side 4, front face
// at depth 8) minus a red sphere of radius 1.5 around (0, 0, 8) has a hole of screen radius
// 1.5 / 8 in its front face, through which the red inside of the sphere is seen.
TEST(ShapesLanguage, ADifferenceShowsTheCuttersTextureOnTheCut) {
  const render::Image image =
      RenderText(kFlat +
                 "let cube = box center 0, 0, 10  length 4, 4, 4  color 0, 255, 0 end "
                 "put difference cube, sphere center 0, 0, 8  radius 1.5  color 255, 0, 0 end end");
  const Rgb centre = PixelThrough(image, 0, 0);
  EXPECT_EQ(centre.r, 255);
  EXPECT_EQ(centre.g, 0);
  const Rgb face = PixelThrough(image, 0.21, 0);  // outside the hole (0.1875), on the face
  EXPECT_EQ(face.r, 0);
  EXPECT_EQ(face.g, 255);
}

// An intersection of a green cube of side 2 around (0, 0, 10) and a red sphere of radius 1.2
// there: the front face (depth 9) is kept where it is inside the sphere, x^2 + y^2 < 0.44
// (screen radius below 0.0737); past it, along the screen's x axis, the ray at x = 0.09 meets
// the sphere at depth 9.125, inside the cube: red; at (0.1, 0.1) it meets nothing kept.
TEST(ShapesLanguage, AnIntersectionKeepsWhatIsInsideBoth) {
  const render::Image image =
      RenderText(kFlat +
                 "put intersection box center 0, 0, 10  length 2, 2, 2  color 0, 255, 0 end, "
                 "sphere center 0, 0, 10  radius 1.2  color 255, 0, 0 end end");
  EXPECT_EQ(PixelThrough(image, 0, 0).g, 255);
  EXPECT_EQ(PixelThrough(image, 0, 0).r, 0);
  EXPECT_EQ(PixelThrough(image, 0.09, 0).r, 255);
  EXPECT_EQ(PixelThrough(image, 0.09, 0).g, 0);
  EXPECT_EQ(PixelThrough(image, 0.1, 0.1).r, 0);
  EXPECT_EQ(PixelThrough(image, 0.1, 0.1).g, 0);
}

// A union made by a recursive function, transformed as one: three unit spheres at x = 0, 3,
// 6, moved by (-3, 0, 10), are screen discs of radius ~0.1 around x = -0.3, 0, 0.3.
TEST(ShapesLanguage, AUnionBuiltRecursivelyIsMovedAsOne) {
  const render::Image image = RenderText(kFlat + R"(
    func row(entier n) : objet
      let ball = sphere center 3 * n, 0, 0  radius 1 end
      if n == 0 then
        return ball
      end
      return union row(n - 1), ball end
    end
    put translate row(2) by -3, 0, 10 end)");
  for (double x : {-0.3, 0.0, 0.3}) EXPECT_EQ(PixelThrough(image, x, 0).r, 255) << x;
  for (double x : {-0.15, 0.15}) EXPECT_EQ(PixelThrough(image, x, 0).r, 0) << x;
}

// Shadows pass through a hole cut by a difference. A slab (y from 2.5 to 3.5, 4 wide) with a
// vertical hole of radius 1 above the floor y = 0, lit straight from above, seen from
// (0, 1, -10): the floor at the origin (the centre pixel) is lit through the hole, 0.2 + 1
// (level 255); at x = 1.5 it is in the slab's shadow, 0.2 (level 51). The screen x of the
// floor point (x, 0, 0) is x / 10.05; the screen column of x = 1.5 is 0.149.
TEST(ShapesLanguage, ShadowsPassThroughACut) {
  const std::string scene =
      "ambient 0.2 put light intensity 1 end "
      "camera position 0, 1, -10  look_at 0, 0, 0 end "
      "put plane shift 0 end "
      "let slab = box center 0, 3, 0  length 4, 1, 4 end ";
  const render::Image holed = RenderText(
      scene + "put difference slab, cylinder base 0, 0, 0  apex 0, 5, 0  radius 1 end end");
  EXPECT_EQ(PixelThrough(holed, 0, 0).r, 255);
  EXPECT_NEAR(PixelThrough(holed, 0.149, 0).r, 51, 1);
  const render::Image whole = RenderText(scene + "put slab");
  EXPECT_NEAR(PixelThrough(whole, 0, 0).r, 51, 1);
}

// Refraction and reflection see through and off CSG. A clear (transparency 1, ior 1) white
// difference in front of a red sphere lets the red through unchanged; a mirror made of an
// intersection of two boxes shows what faces it.
TEST(ShapesLanguage, RaysRefractThroughAndReflectOffCsg) {
  const render::Image clear =
      RenderText(kFlat +
                 "put sphere center 0, 0, 20  radius 4  color 255, 0, 0 end "
                 "put difference box center 0, 0, 8  length 2, 2, 2  transparency 1 end, "
                 "sphere center 0, 2, 8  radius 0.5 end end");
  EXPECT_EQ(PixelThrough(clear, 0, 0).r, 255);
  EXPECT_EQ(PixelThrough(clear, 0, 0).g, 0);
  // A black mirror facing the camera at depth 9.5 (kd 0, reflect 1) reflects the green sphere
  // behind the eye at depth -5; without the reflection the pixel would be black.
  const render::Image mirror = RenderText(
      kFlat +
      "put sphere center 0, 0, -5  radius 2  color 0, 255, 0 end "
      "put intersection box center 0, 0, 10  length 8, 8, 1  kd 0  reflect 1  color 0, 0, 0 end, "
      "box center 0, 0, 10  length 6, 6, 2  kd 0  reflect 1  color 0, 0, 0 end end");
  EXPECT_EQ(PixelThrough(mirror, 0, 0).g, 255);
  EXPECT_EQ(PixelThrough(mirror, 0, 0).r, 0);
}

}  // namespace
}  // namespace lancer
