// Writes one scene twice, as Lancer (.scn) and as POV-Ray 3.7 SDL (.pov): N spheres on a
// regular grid filling the view, a floor plane under them and one parallel light.
//
//   grid_scene N PREFIX        writes PREFIX.scn and PREFIX.pov
//
// The grid is a cube of side s = ceil(cbrt(N)) spheres (radius 0.35, spacing 1), filled x
// first, then y, then z, so a partial last layer is at the back. Its front face is 1.1·s in
// front of the eye, a little wider than the 0.8 rad view; the floor (y = const) shows in the
// bottom ~15 % of the image. Six textures alternate. Both files print the same decimal numbers,
// so the two renderers parse the same doubles.
//
// The translation follows docs/language.md, section 6: finish { ambient A diffuse kd phong ks
// phong_size n reflection ks }, the light as a parallel light_source 10^4 away along the
// opposite of its direction, the camera at the origin looking +z with the horizontal field of
// view as `angle` (degrees). The .pov reads the reflection depth from `Declare=Depth=D` on the
// povray command line (default 5) and sets max_trace_level to Depth + 1, as docs say.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "e2e/grid_layout.h"
#include "geometry/rotation.h"

namespace {

struct Texture {
  int r, g, b;
  double kd, ks, phong;
};

using lancer::bench::kGridAmbient;
using lancer::bench::kGridCameraAngle;
using lancer::bench::kGridLightIntensity;
using lancer::bench::kGridLightRotation;
using lancer::bench::kGridRadius;
constexpr Texture kSphereTextures[] = {{230, 80, 60, 0.8, 0.3, 20},  {240, 200, 60, 0.8, 0.3, 20},
                                       {80, 200, 90, 0.8, 0.3, 20},  {70, 140, 230, 0.8, 0.3, 20},
                                       {180, 90, 220, 0.8, 0.3, 20}, {230, 230, 230, 0.8, 0.3, 20}};
constexpr Texture kFloorTexture = {200, 200, 200, 0.8, 0.2, 5};

std::string ScnTexture(const Texture& t) {
  char text[128];
  std::snprintf(text, sizeof text, "kd %g ks %g phong %g color %d,%d,%d", t.kd, t.ks, t.phong, t.r,
                t.g, t.b);
  return text;
}

std::string PovTexture(const Texture& t) {
  char text[256];
  std::snprintf(text, sizeof text,
                "texture { pigment { color rgb <%d/255,%d/255,%d/255> } finish { ambient %g "
                "diffuse %g phong %g phong_size %g reflection %g } }",
                t.r, t.g, t.b, kGridAmbient, t.kd, t.ks, t.ks > 0 ? t.phong : 1, t.ks);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || std::atol(argv[1]) < 1) {
    std::fprintf(stderr, "usage: grid_scene N PREFIX (writes PREFIX.scn and PREFIX.pov)\n");
    return 2;
  }
  const long count = std::atol(argv[1]);
  const std::string prefix = argv[2];
  const lancer::bench::GridLayout grid(count);
  const int side = grid.side;
  const double floor_y = grid.floor_y;
  const lancer::Vec3 light = grid.LightDirection();

  std::FILE* scn = std::fopen((prefix + ".scn").c_str(), "w");
  std::FILE* pov = std::fopen((prefix + ".pov").c_str(), "w");
  if (!scn || !pov) {
    std::fprintf(stderr, "grid_scene: cannot write %s.scn / %s.pov\n", prefix.c_str(),
                 prefix.c_str());
    return 2;
  }
  static char scn_buffer[1 << 20], pov_buffer[1 << 20];
  std::setvbuf(scn, scn_buffer, _IOFBF, sizeof scn_buffer);
  std::setvbuf(pov, pov_buffer, _IOFBF, sizeof pov_buffer);

  std::fprintf(scn, "# %ld spheres on a %d^3 grid, a floor, one light (bench/e2e/grid_scene)\n",
               count, side);
  std::fprintf(scn, "ambient %g\ncamera angle %g end\n", kGridAmbient, kGridCameraAngle);
  std::fprintf(scn, "put light rotation %g,%g,%g intensity %g end\n", kGridLightRotation.x,
               kGridLightRotation.y, kGridLightRotation.z, kGridLightIntensity);
  std::fprintf(scn, "put plane rotation 0,0,0 shift %g %s end\n", floor_y,
               ScnTexture(kFloorTexture).c_str());

  std::fprintf(pov, "// %ld spheres on a %d^3 grid, a floor, one light (bench/e2e/grid_scene)\n",
               count, side);
  std::fprintf(pov,
               "#version 3.7;\n#ifndef (Depth) #declare Depth = 5; #end\n"
               "global_settings { assumed_gamma 1.0 ambient_light rgb 1 "
               "max_trace_level Depth + 1 }\n");
  std::fprintf(pov,
               "camera { perspective location <0,0,0> direction <0,0,1> "
               "right x*image_width/image_height up y angle %.17g }\n",
               kGridCameraAngle * 180 / std::numbers::pi);
  std::fprintf(pov, "light_source { <%.17g,%.17g,%.17g> color rgb %g parallel point_at <0,0,0> }\n",
               -light.x * 1e4, -light.y * 1e4, -light.z * 1e4, kGridLightIntensity);
  std::fprintf(pov, "plane { <0,1,0>, %g %s }\n", floor_y, PovTexture(kFloorTexture).c_str());
  constexpr int kTextures = sizeof kSphereTextures / sizeof kSphereTextures[0];
  for (int t = 0; t < kTextures; ++t)
    std::fprintf(pov, "#declare T%d = %s\n", t, PovTexture(kSphereTextures[t]).c_str());

  long written = 0;
  for (int k = 0; k < side && written < count; ++k)
    for (int j = 0; j < side && written < count; ++j)
      for (int i = 0; i < side && written < count; ++i, ++written) {
        const lancer::Vec3 c = grid.Center(i, j, k);
        const double x = c.x, y = c.y, z = c.z;
        const int t = (i + 2 * j + 3 * k) % kTextures;
        std::fprintf(scn, "put sphere center %g,%g,%g radius %g %s end\n", x, y, z, kGridRadius,
                     ScnTexture(kSphereTextures[t]).c_str());
        std::fprintf(pov, "sphere { <%g,%g,%g>, %g texture { T%d } }\n", x, y, z, kGridRadius, t);
      }
  const bool ok = std::fclose(scn) == 0 && std::fclose(pov) == 0;
  if (!ok) {
    std::fprintf(stderr, "grid_scene: write error\n");
    return 2;
  }
  return 0;
}
