// Pixel agreement of Lancer with POV-Ray 3.7, scene by scene:
//   seed         two spheres, a rotated box, a plane, two parallel lights, Phong, reflection
//   camera       the same seen from a moved camera (location, look_at, sky) over a background
//   point-spot   a point light (with fade) and a spot light (radius, falloff, tightness 0)
//   checker      a checker plane (scale 0.75) and a sphere, a point light
//   refract-1.0  a transparent sphere (rgbf, ior 1.0) in front of a checker wall
//   refract-1.5  the same with ior 1.5
//   shadow       a transparent red sphere casting a tinted shadow on a floor
//   cylinder, cone, disc, torus, triangle
//                two of each (capped and open, with and without a hole), turned and scaled
//   csg-difference, csg-intersection
//                a box, a sphere and a cylinder, turned and scaled, as one CSG node
//   mesh         a geodesic sphere of 2880 flat triangles (an OBJ file written here and read
//                by Lancer's OBJ reader), turned, scaled and moved, on a floor; POV-Ray gets
//                the same float corners, moved into place, as a mesh { triangle … }
//   mesh-smooth  the same with vertex normals (computed by Lancer): smooth_triangle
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
#include <memory>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include "geometry/rotation.h"
#include "geometry/similarity.h"
#include "lang/obj_file.h"
#include "mesh/icosphere.h"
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

// Turned by `angles`, scaled by `factor` about the origin, then moved to `to` (the language's
// rotate, scale and translate, in that order).
template <class Shape>
Shape Turned(const Shape& shape, const Vec3& angles, double factor, const Vec3& to) {
  using shapes::Transformed;
  const Similarity by = Similarity::Translation(to).After(
      Similarity::Scaling(factor).After(Similarity::Rotation(RotationXYZ(angles))));
  return Transformed(shape, by);
}

// A floor, a grey ambient, a light from the upper left and materials 0 (floor), 1, 2, 3.
scene::Scene ShapesBase() {
  scene::Scene s;
  s.ambient = {0.2, 0.2, 0.2};
  s.camera.position = {0, 2, -4};
  s.camera.look_at = {0, 0, 5};
  s.materials = {
      MakeMaterial({0.8, 0.8, 0.8}, 0.8, 0, 1, 0), MakeMaterial({1, 0.4, 0.2}, 0.7, 0.5, 30, 0),
      MakeMaterial({0.2, 0.6, 1}, 0.8, 0.3, 10, 0), MakeMaterial({0.4, 0.9, 0.3}, 0.7, 0.4, 20, 0)};
  s.planes = {{{0, 1, 0}, -1.5, 0}};
  s.lights = {{Normalize({-1, -2, 1}), {0.9, 0.9, 0.9}}};
  return s;
}

scene::Scene CylinderScene() {
  scene::Scene s = ShapesBase();
  s.cylinders = {Turned(shapes::Cylinder{{0, -0.5, 0}, {0, 0.5, 0}, 0.6, false, 1}, {0.4, 0.3, 0.5},
                        1.5, {-1.4, 0, 5}),
                 Turned(shapes::Cylinder{{0, -0.5, 0}, {0, 0.5, 0}, 0.5, true, 2}, {-0.9, 0.2, 0},
                        1.2, {1.4, 0, 5})};
  return s;
}

scene::Scene ConeScene() {
  scene::Scene s = ShapesBase();
  s.cones = {Turned(shapes::Cone{{0, -0.5, 0}, 0.7, {0, 0.6, 0}, 0.3, false, 1}, {0.3, 0.2, -0.6},
                    1.4, {-1.4, 0, 5}),
             Turned(shapes::Cone{{0, -0.6, 0}, 0.6, {0, 0.7, 0}, 0, true, 2}, {-0.5, 0.4, 0.2}, 1.3,
                    {1.4, 0, 5})};
  return s;
}

scene::Scene DiscScene() {
  scene::Scene s = ShapesBase();
  s.discs = {
      Turned(shapes::Disc{{0, 0, 0}, {0, 1, 0}, 1, 0.4, 1}, {-1.1, 0.3, 0.2}, 1.5, {-1.2, 0, 5}),
      Turned(shapes::Disc{{0, 0, 0}, {0, 0, -1}, 0.8, 0, 2}, {0.2, -0.5, 0}, 1.2, {1.5, 0.2, 6})};
  return s;
}

scene::Scene TorusScene() {
  scene::Scene s = ShapesBase();
  s.tori = {Turned(shapes::Torus{{0, 0, 0}, Mat3::Identity(), 1, 0.3, 1}, {-0.9, 0.3, 0.2}, 1.3,
                   {-1.2, 0, 5}),
            Turned(shapes::Torus{{0, 0, 0}, RotationXYZ({0.3, 0, 0}), 0.6, 0.25, 2},
                   {0.2, 0.5, 1.2}, 1.5, {1.5, 0, 5.5})};
  return s;
}

scene::Scene TriangleScene() {
  scene::Scene s = ShapesBase();
  s.triangles = {Turned(shapes::Triangle{{-1, -0.8, 0}, {1, -0.6, 0.2}, {0, 1, -0.1}, 1},
                        {0.2, 0.6, 0.1}, 1.4, {-1.2, 0, 5}),
                 Turned(shapes::Triangle{{-0.5, 0, 0}, {0.8, 0.1, 0.3}, {0.1, 0.1, 1}, 2},
                        {-0.3, 0.2, 0.9}, 1.6, {1.3, -0.3, 5})};
  return s;
}

// A box, a sphere and a cylinder (materials 1, 2, 3), turned and scaled, as the operands of
// one CSG node.
scene::Scene CsgScene(shapes::CsgOperation operation) {
  scene::Scene s = ShapesBase();
  const Vec3 turn{0.4, 0.6, 0.1}, at{0, 0, 5};
  shapes::ShapeSet& parts = s.csg_parts.shapes;
  parts.boxes = {
      Turned(shapes::Box{{0, 0, 0}, {1.6, 1.6, 1.6}, Mat3::Identity(), 1}, turn, 1.2, at)};
  parts.spheres = {Turned(shapes::Sphere{{0.3, 0.3, -0.3}, 1.05, 2}, turn, 1.2, at)};
  parts.cylinders = {
      Turned(shapes::Cylinder{{-1.2, 0, 0}, {1.2, 0, 0}, 0.45, false, 3}, turn, 1.2, at)};
  s.csg_parts.operands = {{shapes::ShapeKind::kBox, 0},
                          {shapes::ShapeKind::kSphere, 0},
                          {shapes::ShapeKind::kCylinder, 0}};
  s.csgs = {{operation, 0, 3, shapes::CsgBounds(s.csg_parts, operation, 0, 3)}};
  return s;
}

// The icosphere of 20 * 12^2 triangles, written as OBJ into `folder` and read back.
scene::Scene MeshScene(const std::string& folder, bool smooth) {
  scene::Scene s;
  s.ambient = {0.2, 0.2, 0.2};
  s.camera.position = {0, 1.2, -1};
  s.camera.look_at = {0, 0, 5};
  s.materials = {MakeMaterial({0.9, 0.9, 0.9}, 0.8, 0, 1, 0),
                 MakeMaterial({0.3, 0.6, 1}, 0.7, 0.5, 30, 0)};
  s.planes = {{{0, 1, 0}, -1.3, 0}};
  s.lights = {Point({-4, 5, 1}, {0.9, 0.9, 0.9}), {Normalize({1, -1, 0.5}), {0.3, 0.3, 0.3}}};
  const std::string obj = folder + "/lancer_compare_icosphere.obj";
  if (!bench::WriteObj(bench::MakeIcosphere(12), obj)) return s;
  lang::ObjResult result = lang::ReadObjMesh(obj, smooth);
  if (!result.mesh) return s;
  s.meshes = {std::make_shared<const shapes::Mesh>(std::move(*result.mesh))};
  const Similarity to_world = Similarity::Translation({0.2, 0, 5})
                                  .After(Similarity::Rotation(RotationXYZ({0.3, 0.5, 0.1})))
                                  .After(Similarity::Scaling(1.2));
  s.instances = {{0, to_world, smooth, 1}};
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

std::string Vector(const Vec3& v) { return Format("<%.17g,%.17g,%.17g>", v.x, v.y, v.z); }

// POV-Ray's matrix acts on row vectors: its rows are our columns, then the translation.
std::string Matrix(const Mat3& m, const Vec3& at) {
  return Format(
      " matrix <%.17g,%.17g,%.17g, %.17g,%.17g,%.17g, %.17g,%.17g,%.17g, %.17g,%.17g,%.17g>",
      m.m[0][0], m.m[1][0], m.m[2][0], m.m[0][1], m.m[1][1], m.m[2][1], m.m[0][2], m.m[1][2],
      m.m[2][2], at.x, at.y, at.z);
}

std::string Sdl(const scene::Scene& s, const scene::Sphere& sp) {
  return "sphere { " + Vector(sp.center) + Format(", %.17g ", sp.radius) +
         Texture(s, s.materials[sp.material]) + " }";
}

std::string Sdl(const scene::Scene& s, const scene::Box& b) {
  return "box { " + Vector(b.lengths * -0.5) + ", " + Vector(b.lengths * 0.5) + " " +
         Texture(s, s.materials[b.material]) + Matrix(b.orientation, b.center) + " }";
}

std::string Sdl(const scene::Scene& s, const scene::Plane& p) {
  return "plane { " + Vector(p.normal) + Format(", %.17g ", p.shift) +
         Texture(s, s.materials[p.material]) + " }";
}

std::string Sdl(const scene::Scene& s, const scene::Cylinder& c) {
  return "cylinder { " + Vector(c.base) + ", " + Vector(c.apex) + Format(", %.17g ", c.radius) +
         (c.open ? "open " : "") + Texture(s, s.materials[c.material]) + " }";
}

std::string Sdl(const scene::Scene& s, const scene::Cone& c) {
  return "cone { " + Vector(c.base) + Format(", %.17g, ", c.base_radius) + Vector(c.apex) +
         Format(", %.17g ", c.apex_radius) + (c.open ? "open " : "") +
         Texture(s, s.materials[c.material]) + " }";
}

std::string Sdl(const scene::Scene& s, const scene::Disc& d) {
  return "disc { " + Vector(d.center) + ", " + Vector(d.normal) +
         Format(", %.17g, %.17g ", d.radius, d.hole) + Texture(s, s.materials[d.material]) + " }";
}

std::string Sdl(const scene::Scene& s, const scene::Torus& t) {
  return Format("torus { %.17g, %.17g ", t.major, t.minor) + Texture(s, s.materials[t.material]) +
         Matrix(t.orientation, t.center) + " }";
}

std::string Sdl(const scene::Scene& s, const scene::Triangle& t) {
  return "triangle { " + Vector(t.a) + ", " + Vector(t.b) + ", " + Vector(t.c) + " " +
         Texture(s, s.materials[t.material]) + " }";
}

// A CSG node and its operands; a union inside a node is POV-Ray's merge (no inner surfaces),
// as Lancer's.
std::string Sdl(const scene::Scene& s, const shapes::Csg& node) {
  static constexpr const char* kNames[] = {"merge", "intersection", "difference"};
  std::string out = std::string(kNames[static_cast<int>(node.operation)]) + " {\n";
  for (std::uint32_t i = 0; i < node.count; ++i) {
    shapes::Visit(s.csg_parts.shapes, s.csg_parts.operands[node.first + i], [&](const auto& shape) {
      if constexpr (!std::is_same_v<std::decay_t<decltype(shape)>, shapes::Instance>)
        out += "  " + Sdl(s, shape) + "\n";
    });
  }
  return out + "}";
}

// Each instance as a mesh of its triangles moved into place (in double, from the float corners
// Lancer intersects), smooth_triangle with the moved normals when the instance is smooth.
void WriteMeshes(const scene::Scene& s, std::ofstream& pov) {
  for (const shapes::Instance& instance : s.instances) {
    const shapes::Mesh& mesh = *s.meshes[instance.mesh];
    pov << "mesh {\n";
    for (std::size_t i = 0; i < mesh.TriangleCount(); ++i) {
      Vec3 corner[3];
      mesh.Corners(i, &corner[0], &corner[1], &corner[2]);
      pov << (instance.smooth ? "smooth_triangle { " : "triangle { ");
      for (int k = 0; k < 3; ++k) {
        pov << Vector(instance.to_world.Point(corner[k]));
        if (instance.smooth)
          pov << ", "
              << Vector(instance.to_world.Direction(
                     mesh.ShadingNormal(i, k == 1 ? 1 : 0, k == 2 ? 1 : 0)));
        pov << (k < 2 ? ", " : " }\n");
      }
    }
    pov << Texture(s, s.materials[instance.material]) << " }\n";
  }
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
  for (const auto& sp : s.spheres) pov << Sdl(s, sp) << "\n";
  for (const auto& b : s.boxes) pov << Sdl(s, b) << "\n";
  for (const auto& p : s.planes) pov << Sdl(s, p) << "\n";
  for (const auto& c : s.cylinders) pov << Sdl(s, c) << "\n";
  for (const auto& c : s.cones) pov << Sdl(s, c) << "\n";
  for (const auto& d : s.discs) pov << Sdl(s, d) << "\n";
  for (const auto& t : s.tori) pov << Sdl(s, t) << "\n";
  for (const auto& t : s.triangles) pov << Sdl(s, t) << "\n";
  for (const auto& node : s.csgs) pov << Sdl(s, node) << "\n";
  WriteMeshes(s, pov);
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
      {"shadow", ShadowScene},
      {"cylinder", CylinderScene},
      {"cone", ConeScene},
      {"disc", DiscScene},
      {"torus", TorusScene},
      {"triangle", TriangleScene},
      {"csg-difference", [] { return CsgScene(shapes::CsgOperation::kDifference); }},
      {"csg-intersection", [] { return CsgScene(shapes::CsgOperation::kIntersection); }},
      {"mesh", [&folder] { return MeshScene(folder, false); }},
      {"mesh-smooth", [&folder] { return MeshScene(folder, true); }}};
  bool ok = true;
  for (const auto& [name, make] : cases) {
    if (only != nullptr && std::strcmp(only, name) != 0) continue;
    ok = Compare(name, make(), depth, folder) && ok;
  }
  return ok ? 0 : 1;
}
