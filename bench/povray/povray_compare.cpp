// Pixel agreement of Lancer with POV-Ray 3.7 on one scene (two spheres, a rotated box, a
// plane, two parallel lights, Phong highlights and reflection).
//
//   povray_compare [depth] [work_folder]
//
// Renders the scene with Lancer (1 sample per pixel: POV-Ray without antialiasing traces
// through pixel centres), writes the same scene as POV-Ray SDL (finish { ambient A diffuse kd
// phong ks phong_size n reflection r }, parallel lights, max_trace_level depth + 1), runs
// povray with File_Gamma=1.0, reads its PPM and prints how many pixels agree.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>

#include "geometry/rotation.h"
#include "render/image_io.h"
#include "render/renderer.h"

namespace {

using namespace lancer;

scene::Material MakeMaterial(Vec3 colour, double kd, double ks, double phong, double reflect) {
  scene::Material m;
  m.color = colour;
  m.kd = kd;
  m.ks = ks;
  m.phong = phong;
  m.reflect = reflect;
  return m;
}

scene::Scene ComparisonScene() {
  scene::Scene s;
  s.ambient = {0.2, 0.2, 0.2};
  s.camera.angle = 1.0;
  s.materials = {MakeMaterial({1, 0.3, 0.2}, 0.7, 0.5, 20, 0.3),
                 MakeMaterial({0.2, 0.5, 1}, 0.8, 0.2, 50, 0.2),
                 MakeMaterial({0.8, 0.8, 0.8}, 0.8, 0, 1, 0),
                 MakeMaterial({0.3, 0.9, 0.3}, 0.6, 0.3, 10, 0.3)};
  s.spheres = {{{0, 0, 5}, 1.5, 0}, {{2.2, -0.5, 4}, 0.8, 1}};
  s.boxes = {{{-2.3, -0.7, 4.5}, {1, 1.6, 1}, RotationXYZ({0.2, 0.6, 0.1}), 3}};
  s.planes = {{{0, 1, 0}, -1.5, 2}};
  s.lights = {{Normalize({-1, -2, 1}), {0.9, 0.9, 0.9}},
              {Normalize({1, -1, 0.5}), {0.3, 0.3, 0.4}}};
  return s;
}

std::string Format(const char* format, auto... values) {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, format, values...);
  return buffer;
}

std::string Texture(const scene::Scene& s, const scene::Material& m) {
  return Format(
      "texture { pigment { color rgb <%.17g,%.17g,%.17g> } finish { ambient rgb "
      "<%.17g,%.17g,%.17g> diffuse %.17g phong %.17g phong_size %.17g reflection %.17g } }",
      m.color.x, m.color.y, m.color.z, s.ambient.x, s.ambient.y, s.ambient.z, m.kd, m.ks, m.phong,
      m.reflect);
}

void WritePov(const scene::Scene& s, int width, int height, int depth, const std::string& path) {
  std::ofstream pov(path);
  pov << Format(
      "#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light rgb 1 "
      "max_trace_level %d }\n",
      depth + 1);
  pov << Format(
      "camera { perspective location <0,0,0> direction <0,0,1> right x*%d/%d up y "
      "angle %.17g }\n",
      width, height, s.camera.angle * 180 / std::numbers::pi);
  for (const scene::Light& l : s.lights)
    pov << Format(
        "light_source { <%.17g,%.17g,%.17g> color rgb <%.17g,%.17g,%.17g> parallel "
        "point_at <0,0,0> }\n",
        -l.direction.x * 1e4, -l.direction.y * 1e4, -l.direction.z * 1e4, l.intensity.x,
        l.intensity.y, l.intensity.z);
  for (const scene::Sphere& sp : s.spheres)
    pov << Format("sphere { <%.17g,%.17g,%.17g>, %.17g ", sp.center.x, sp.center.y, sp.center.z,
                  sp.radius)
        << Texture(s, s.materials[sp.material]) << " }\n";
  for (const scene::Box& b : s.boxes) {
    // POV-Ray's matrix acts on row vectors: its rows are our columns.
    const Mat3& m = b.orientation;
    pov << Format("box { <%.17g,%.17g,%.17g>, <%.17g,%.17g,%.17g> ", -b.lengths.x / 2,
                  -b.lengths.y / 2, -b.lengths.z / 2, b.lengths.x / 2, b.lengths.y / 2,
                  b.lengths.z / 2)
        << Texture(s, s.materials[b.material])
        << Format(
               " matrix <%.17g,%.17g,%.17g, %.17g,%.17g,%.17g, %.17g,%.17g,%.17g, "
               "%.17g,%.17g,%.17g> }\n",
               m.m[0][0], m.m[1][0], m.m[2][0], m.m[0][1], m.m[1][1], m.m[2][1], m.m[0][2],
               m.m[1][2], m.m[2][2], b.center.x, b.center.y, b.center.z);
  }
  for (const scene::Plane& p : s.planes)
    pov << Format("plane { <%.17g,%.17g,%.17g>, %.17g ", p.normal.x, p.normal.y, p.normal.z,
                  p.shift)
        << Texture(s, s.materials[p.material]) << " }\n";
}

}  // namespace

int main(int argc, char** argv) {
  const int depth = argc > 1 ? std::atoi(argv[1]) : 2;
  const std::string folder = argc > 2 ? argv[2] : "/tmp";
  const int width = 320, height = 240;
  const scene::Scene s = ComparisonScene();
  const render::Image lancer =
      render::Render(s, {.width = width, .height = height, .samples_per_pixel = 1, .depth = depth},
                     nullptr, {}, nullptr);
  render::WriteImage(folder + "/lancer_compare.png", lancer);
  WritePov(s, width, height, depth, folder + "/lancer_compare.pov");
  const std::string command = Format(
      "povray +I%s/lancer_compare.pov +O%s/lancer_compare_pov.ppm +W%d +H%d -A -D +FP "
      "File_Gamma=1.0 >/dev/null 2>&1",
      folder.c_str(), folder.c_str(), width, height);
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "povray failed: %s\n", command.c_str());
    return 1;
  }
  std::string error;
  const std::optional<render::Image> pov =
      render::ReadImage(folder + "/lancer_compare_pov.ppm", &error);
  if (!pov || pov->width != width || pov->height != height) {
    std::fprintf(stderr, "%s\n", pov ? "POV-Ray image has another size" : error.c_str());
    return 1;
  }
  long histogram[4] = {};
  int worst = 0;
  const long pixels = static_cast<long>(width) * height;
  for (long p = 0; p < pixels; ++p) {
    int difference = 0;
    for (int c = 0; c < 3; ++c)
      difference = std::max(difference, std::abs(lancer.rgb[p * 3 + c] - pov->rgb[p * 3 + c]));
    worst = std::max(worst, difference);
    ++histogram[difference == 0 ? 0 : difference == 1 ? 1 : difference <= 8 ? 2 : 3];
  }
  std::printf(
      "depth %d, %ldx%ld: identical %.2f%%, off by 1 %.2f%%, by 2..8 %.2f%%, by more "
      "%.2f%% (largest difference %d/255)\n",
      depth, static_cast<long>(width), static_cast<long>(height), 100.0 * histogram[0] / pixels,
      100.0 * histogram[1] / pixels, 100.0 * histogram[2] / pixels, 100.0 * histogram[3] / pixels,
      worst);
  return 0;
}
