#include "scene/dump.h"

#include <cstdio>

namespace lancer::scene {
namespace {

void Append(std::string& out, double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, " %.17g", value);
  out += buffer;
}

void Append(std::string& out, const char* name, double value) {
  out += ' ';
  out += name;
  Append(out, value);
}

void Append(std::string& out, const char* name, const Vec3& v) {
  out += ' ';
  out += name;
  Append(out, v.x);
  Append(out, v.y);
  Append(out, v.z);
}

void AppendMaterial(std::string& out, const Scene& scene, MaterialId id) {
  const Material& m = scene.materials.at(id);
  Append(out, "kd", m.kd);
  Append(out, "ks", m.ks);
  Append(out, "phong", m.phong);
  Append(out, "reflect", m.reflect);
  Append(out, "color", m.color);
  out += '\n';
}

std::string Counted(std::size_t count, const char* singular, const char* plural) {
  return std::to_string(count) + ' ' + (count == 1 ? singular : plural);
}

}  // namespace

std::string DumpScene(const Scene& scene) {
  std::string out = "ambient";
  Append(out, scene.ambient.x);
  Append(out, scene.ambient.y);
  Append(out, scene.ambient.z);
  out += "\ncamera";
  Append(out, "distance", scene.camera.distance);
  Append(out, "angle", scene.camera.angle);
  Append(out, "aperture", scene.camera.aperture);
  out += '\n';
  for (const Light& l : scene.lights) {
    out += "light";
    Append(out, "direction", l.direction);
    Append(out, "intensity", l.intensity);
    out += '\n';
  }
  for (const Sphere& s : scene.spheres) {
    out += "sphere";
    Append(out, "center", s.center);
    Append(out, "radius", s.radius);
    AppendMaterial(out, scene, s.material);
  }
  for (const Plane& p : scene.planes) {
    out += "plane";
    Append(out, "normal", p.normal);
    Append(out, "shift", p.shift);
    AppendMaterial(out, scene, p.material);
  }
  for (const Box& b : scene.boxes) {
    out += "box";
    Append(out, "center", b.center);
    Append(out, "lengths", b.lengths);
    Append(out, "axis_x", b.orientation.Column(0));
    Append(out, "axis_y", b.orientation.Column(1));
    Append(out, "axis_z", b.orientation.Column(2));
    AppendMaterial(out, scene, b.material);
  }
  return out;
}

std::string SceneSummary(const Scene& scene) {
  return Counted(scene.ObjectCount(), "object", "objects") + ", " +
         Counted(scene.lights.size(), "light", "lights");
}

}  // namespace lancer::scene
