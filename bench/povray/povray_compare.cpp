// Pixel agreement of Lancer with POV-Ray 3.7, scene by scene:
//   seed         two spheres, a rotated box, a plane, two parallel lights, Phong, reflection
//   camera       the same seen from a moved camera (location, look_at, sky) over a background
//   point-spot   a point light (with fade) and a spot light (radius, falloff, tightness 0)
//   checker      a checker plane (scale 0.75) and a sphere, a point light
//   refract-1.0  a transparent sphere (rgbf, ior 1.0) in front of a checker wall
//   refract-1.5  the same with ior 1.5
//   shadow       a transparent red sphere casting a tinted shadow on a floor
//
//   povray_compare [depth] [work_folder] [case]
//
// Renders each scene with Lancer (1 sample per pixel: POV-Ray without antialiasing traces
// through pixel centres), writes the same scene as POV-Ray SDL, runs povray with
// File_Gamma=1.0, reads its PPM and prints, per scene, how many pixels agree within 0, 1, 4
// levels and the largest difference. Differences are explained in docs/rendering-notes.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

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

scene::Light Point(const Vec3& position, const Vec3& intensity) {
  scene::Light l;
  l.kind = scene::LightKind::kPoint;
  l.position = position;
  l.intensity = intensity;
  return l;
}

scene::Scene SeedScene() {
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

scene::Scene CameraScene() {
  scene::Scene s = SeedScene();
  s.camera.position = {4, 3, -3};
  s.camera.look_at = {0, -0.5, 5};
  s.camera.up = {0.2, 1, 0};
  s.background = {0.2, 0.3, 0.5};
  return s;
}

scene::Scene PointSpotScene() {
  scene::Scene s = SeedScene();
  s.ambient = {0.1, 0.1, 0.1};
  scene::Light point = Point({-3, 2, 1}, {0.6, 0.6, 0.5});
  point.fade_distance = 6;
  point.fade_power = 2;
  scene::Light spot = Point({1, 4, 3}, {0.9, 0.8, 0.6});
  spot.kind = scene::LightKind::kSpot;
  spot.direction = Normalize(Vec3{0.5, -1.5, 4.5} - spot.position);
  spot.angle = 0.3;
  spot.falloff = 0.5;
  s.lights = {point, spot};
  return s;
}

scene::Material Checker(const Vec3& a, const Vec3& b, double scale) {
  scene::Material m = MakeMaterial(a, 0.8, 0, 1, 0);
  m.pattern.kind = scene::PatternKind::kChecker;
  m.pattern.color2 = b;
  m.pattern.scale = scale;
  return m;
}

scene::Scene CheckerScene() {
  scene::Scene s;
  s.ambient = {0.2, 0.2, 0.2};
  s.camera.position = {0, 1.5, -1};
  s.camera.look_at = {0, 0, 5};
  s.materials = {Checker({0.9, 0.9, 0.8}, {0.2, 0.3, 0.6}, 0.75),
                 MakeMaterial({1, 0.6, 0.2}, 0.7, 0.4, 30, 0)};
  s.planes = {{{0, 1, 0}, -1, 0}};
  s.spheres = {{{0.5, 0, 5}, 1, 1}};
  s.lights = {Point({-4, 5, 1}, {0.9, 0.9, 0.9})};
  return s;
}

scene::Scene RefractScene(double ior) {
  scene::Scene s;
  s.ambient = {0.3, 0.3, 0.3};
  s.background = {0.1, 0.1, 0.15};
  scene::Material glass = MakeMaterial({0.95, 0.95, 1}, 0.1, 0.6, 80, 0);
  glass.transparency = 0.8;
  glass.ior = ior;
  s.materials = {Checker({0.9, 0.2, 0.2}, {0.95, 0.95, 0.9}, 0.5), glass};
  // A wall across z = 8, turned to face the camera (its normal along -z).
  s.planes = {{{0, 0, -1}, -8, 0}};
  s.spheres = {{{0, 0, 4}, 1.2, 1}};
  s.lights = {{Normalize({-0.3, -0.5, 1}), {0.7, 0.7, 0.7}}};
  return s;
}

scene::Scene ShadowScene() {
  scene::Scene s;
  s.ambient = {0.2, 0.2, 0.2};
  s.camera.position = {0, 3, -2};
  s.camera.look_at = {0, 0, 5};
  scene::Material red = MakeMaterial({1, 0.3, 0.3}, 0.6, 0.5, 40, 0);
  red.transparency = 0.6;
  s.materials = {MakeMaterial({0.9, 0.9, 0.9}, 0.9, 0, 1, 0), red};
  s.planes = {{{0, 1, 0}, -1, 0}};
  s.spheres = {{{0, 0.4, 5}, 0.9, 1}};
  s.lights = {Point({2, 6, 3}, {1, 1, 1})};
  return s;
}

std::string Format(const char* format, auto... values) {
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, format, values...);
  return buffer;
}

std::string Rgb(const Vec3& c) { return Format("rgb <%.17g,%.17g,%.17g>", c.x, c.y, c.z); }

std::string Texture(const scene::Scene& s, const scene::Material& m) {
  std::string pigment;
  const std::string filter =
      Format("rgbf <%.17g,%.17g,%.17g,%.17g>", m.color.x, m.color.y, m.color.z, m.transparency);
  if (m.pattern.kind == scene::PatternKind::kChecker) {
    pigment = "checker color " + filter + " color " + Rgb(m.pattern.color2) +
              Format(" scale %.17g", m.pattern.scale);
  } else {
    pigment = "color " + filter;
  }
  std::string out = "texture { pigment { " + pigment + " } finish { ambient " + Rgb(s.ambient) +
                    Format(" diffuse %.17g phong %.17g phong_size %.17g reflection %.17g } }", m.kd,
                           m.ks, m.phong, m.reflect);
  if (m.ior != 1 || m.transparency > 0) out += Format(" interior { ior %.17g }", m.ior);
  return out;
}

void WriteLight(std::ofstream& pov, const scene::Light& l) {
  if (l.kind == scene::LightKind::kDirectional) {
    pov << Format("light_source { <%.17g,%.17g,%.17g> color %s parallel point_at <0,0,0> }\n",
                  -l.direction.x * 1e4, -l.direction.y * 1e4, -l.direction.z * 1e4,
                  Rgb(l.intensity).c_str());
    return;
  }
  pov << Format("light_source { <%.17g,%.17g,%.17g> color %s", l.position.x, l.position.y,
                l.position.z, Rgb(l.intensity).c_str());
  if (l.kind == scene::LightKind::kSpot) {
    const Vec3 at = l.position + l.direction;
    pov << Format(" spotlight point_at <%.17g,%.17g,%.17g> radius %.17g falloff %.17g tightness 0",
                  at.x, at.y, at.z, l.angle * 180 / std::numbers::pi,
                  l.falloff * 180 / std::numbers::pi);
  }
  if (l.fade_distance > 0)
    pov << Format(" fade_distance %.17g fade_power %.17g", l.fade_distance, l.fade_power);
  pov << " }\n";
}

void WritePov(const scene::Scene& s, int width, int height, int depth, const std::string& path) {
  std::ofstream pov(path);
  pov << Format(
      "#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light rgb 1 "
      "max_trace_level %d }\n",
      depth + 1);
  pov << "background { color " << Rgb(s.background) << " }\n";
  const scene::Camera& c = s.camera;
  // look_at last: POV-Ray then turns direction, right and up (from sky) as Lancer does.
  pov << Format(
      "camera { perspective location <%.17g,%.17g,%.17g> direction <0,0,1> right x*%d/%d up y "
      "angle %.17g sky <%.17g,%.17g,%.17g> look_at <%.17g,%.17g,%.17g> }\n",
      c.position.x, c.position.y, c.position.z, width, height, c.angle * 180 / std::numbers::pi,
      c.up.x, c.up.y, c.up.z, c.look_at.x, c.look_at.y, c.look_at.z);
  for (const scene::Light& l : s.lights) WriteLight(pov, l);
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

// Renders one case with both and prints its line; false when POV-Ray fails.
bool Compare(const char* name, const scene::Scene& s, int depth, const std::string& folder) {
  const int width = 320, height = 240;
  const render::Image lancer =
      render::Render(s, {.width = width, .height = height, .samples_per_pixel = 1, .depth = depth},
                     nullptr, {}, nullptr);
  const std::string base = folder + "/lancer_compare_" + name;
  render::WriteImage(base + ".png", lancer);
  WritePov(s, width, height, depth, base + ".pov");
  const std::string command =
      Format("povray +I%s.pov +O%s_pov.ppm +W%d +H%d -A -D +FP File_Gamma=1.0 >/dev/null 2>&1",
             base.c_str(), base.c_str(), width, height);
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "povray failed: %s\n", command.c_str());
    return false;
  }
  std::string error;
  const std::optional<render::Image> pov = render::ReadImage(base + "_pov.ppm", &error);
  if (!pov || pov->width != width || pov->height != height) {
    std::fprintf(stderr, "%s\n", pov ? "POV-Ray image has another size" : error.c_str());
    return false;
  }
  long within[3] = {};  // 0, 1, 4 levels
  int worst = 0;
  const long pixels = static_cast<long>(width) * height;
  for (long p = 0; p < pixels; ++p) {
    int difference = 0;
    for (int c = 0; c < 3; ++c)
      difference = std::max(difference, std::abs(lancer.rgb[p * 3 + c] - pov->rgb[p * 3 + c]));
    worst = std::max(worst, difference);
    within[0] += difference == 0;
    within[1] += difference <= 1;
    within[2] += difference <= 4;
  }
  std::printf(
      "%-12s depth %d: identical %6.2f%%, within 1 %6.2f%%, within 4 %6.2f%% (largest "
      "difference %d/255)\n",
      name, depth, 100.0 * within[0] / pixels, 100.0 * within[1] / pixels,
      100.0 * within[2] / pixels, worst);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const int depth = argc > 1 ? std::atoi(argv[1]) : 2;
  const std::string folder = argc > 2 ? argv[2] : "/tmp";
  const char* only = argc > 3 ? argv[3] : nullptr;
  const std::vector<std::pair<const char*, std::function<scene::Scene()>>> cases = {
      {"seed", SeedScene},
      {"camera", CameraScene},
      {"point-spot", PointSpotScene},
      {"checker", CheckerScene},
      {"refract-1.0", [] { return RefractScene(1.0); }},
      {"refract-1.5", [] { return RefractScene(1.5); }},
      {"shadow", ShadowScene}};
  bool ok = true;
  for (const auto& [name, make] : cases) {
    if (only != nullptr && std::strcmp(only, name) != 0) continue;
    ok = Compare(name, make(), depth, folder) && ok;
  }
  return ok ? 0 : 1;
}
