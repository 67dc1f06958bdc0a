#include "scene/dump.h"

#include <cstdio>
#include <type_traits>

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

const char* PatternName(PatternKind kind) {
  static constexpr const char* kNames[] = {"none",  "checker", "stripes", "rings", "gradient",
                                           "noise", "marble",  "wood",    "image"};
  return kNames[static_cast<int>(kind)];
}

void AppendPattern(std::string& out, const Pattern& p) {
  out += " pattern ";
  out += PatternName(p.kind);
  Append(out, "color2", p.color2);
  Append(out, "scale", p.scale);
  Append(out, "turbulence", p.turbulence);
  if (p.kind == PatternKind::kImage) {
    static constexpr const char* kMappings[] = {"planar", "spherical", "cylindrical"};
    Append(out, "image", static_cast<double>(p.image));
    out += " mapping ";
    out += kMappings[static_cast<int>(p.mapping)];
  }
  out += " to_object";
  for (const auto& row : p.to_object.linear.m) {
    for (double x : row) Append(out, x);
  }
  Append(out, "offset", p.to_object.offset);
}

void AppendLight(std::string& out, const Light& l) {
  out += "light";
  if (l.kind == LightKind::kDirectional) {
    Append(out, "direction", l.direction);
    Append(out, "intensity", l.intensity);
    out += '\n';
    return;
  }
  out += l.kind == LightKind::kSpot ? " spot" : " point";
  Append(out, "position", l.position);
  Append(out, "intensity", l.intensity);
  if (l.kind == LightKind::kSpot) {
    Append(out, "direction", l.direction);
    Append(out, "angle", l.angle);
    Append(out, "falloff", l.falloff);
  }
  if (l.fade_distance > 0) {
    Append(out, "fade_distance", l.fade_distance);
    Append(out, "fade_power", l.fade_power);
  }
  if (l.radius > 0) {
    Append(out, "radius", l.radius);
    Append(out, "samples", l.samples);
  }
  out += '\n';
}

void AppendMaterial(std::string& out, const Scene& scene, MaterialId id) {
  const Material& m = scene.materials.at(id);
  Append(out, "kd", m.kd);
  Append(out, "ks", m.ks);
  Append(out, "phong", m.phong);
  Append(out, "reflect", m.reflect);
  Append(out, "color", m.color);
  if (m.transparency != 0 || m.ior != 1 || m.fresnel) {
    Append(out, "transparency", m.transparency);
    Append(out, "ior", m.ior);
    if (m.fresnel) out += " fresnel";
  }
  if (m.pattern.kind != PatternKind::kNone) AppendPattern(out, m.pattern);
  out += '\n';
}

std::string Counted(std::size_t count, const char* singular, const char* plural) {
  return std::to_string(count) + ' ' + (count == 1 ? singular : plural);
}

// A rotation's columns: where the shape's own x, y and z axes point.
template <typename Rotation>
void AppendAxes(std::string& out, const Rotation& rotation) {
  Append(out, "axis_x", rotation.Column(0));
  Append(out, "axis_y", rotation.Column(1));
  Append(out, "axis_z", rotation.Column(2));
}

void AppendShape(std::string& out, const Scene& scene, const Sphere& s) {
  out += "sphere";
  Append(out, "center", s.center);
  Append(out, "radius", s.radius);
  AppendMaterial(out, scene, s.material);
}

void AppendShape(std::string& out, const Scene& scene, const Plane& p) {
  out += "plane";
  Append(out, "normal", p.normal);
  Append(out, "shift", p.shift);
  AppendMaterial(out, scene, p.material);
}

void AppendShape(std::string& out, const Scene& scene, const Box& b) {
  out += "box";
  Append(out, "center", b.center);
  Append(out, "lengths", b.lengths);
  AppendAxes(out, b.orientation);
  AppendMaterial(out, scene, b.material);
}

void AppendShape(std::string& out, const Scene& scene, const Cylinder& c) {
  out += c.open ? "cylinder open" : "cylinder";
  Append(out, "base", c.base);
  Append(out, "apex", c.apex);
  Append(out, "radius", c.radius);
  AppendMaterial(out, scene, c.material);
}

void AppendShape(std::string& out, const Scene& scene, const Cone& c) {
  out += c.open ? "cone open" : "cone";
  Append(out, "base", c.base);
  Append(out, "base_radius", c.base_radius);
  Append(out, "apex", c.apex);
  Append(out, "apex_radius", c.apex_radius);
  AppendMaterial(out, scene, c.material);
}

void AppendShape(std::string& out, const Scene& scene, const Disc& d) {
  out += "disc";
  Append(out, "center", d.center);
  Append(out, "normal", d.normal);
  Append(out, "radius", d.radius);
  Append(out, "hole", d.hole);
  AppendMaterial(out, scene, d.material);
}

void AppendShape(std::string& out, const Scene& scene, const Torus& t) {
  out += "torus";
  Append(out, "center", t.center);
  AppendAxes(out, t.orientation);
  Append(out, "major", t.major);
  Append(out, "minor", t.minor);
  AppendMaterial(out, scene, t.material);
}

void AppendShape(std::string& out, const Scene& scene, const Triangle& t) {
  out += "triangle";
  Append(out, "a", t.a);
  Append(out, "b", t.b);
  Append(out, "c", t.c);
  AppendMaterial(out, scene, t.material);
}

// A mesh instance: the mesh (its index in Scene::meshes, its triangle count, whether it is
// closed) and the similarity that places it.
void AppendShape(std::string& out, const Scene& scene, const shapes::Instance& instance) {
  const shapes::Mesh& mesh = *scene.meshes[instance.mesh];
  out += instance.smooth ? "mesh smooth" : "mesh";
  Append(out, "id", static_cast<double>(instance.mesh));
  Append(out, "triangles", static_cast<double>(mesh.TriangleCount()));
  out += mesh.closed ? " closed" : " open";
  Append(out, "scale", instance.to_world.scale);
  AppendAxes(out, instance.to_world.rotation);
  Append(out, "translation", instance.to_world.translation);
  AppendMaterial(out, scene, instance.material);
}

const char* OperationName(shapes::CsgOperation operation) {
  switch (operation) {
    case shapes::CsgOperation::kUnion:
      return "union";
    case shapes::CsgOperation::kIntersection:
      return "intersection";
    case shapes::CsgOperation::kDifference:
      break;
  }
  return "difference";
}

// A CSG node, then each operand on its own line, indented one more level.
void AppendCsg(std::string& out, const Scene& scene, const shapes::Csg& node, int depth) {
  out += std::string(2 * depth, ' ') + OperationName(node.operation) + " of " +
         std::to_string(node.count) + '\n';
  for (std::uint32_t i = 0; i < node.count; ++i) {
    const shapes::ShapeRef ref = scene.csg_parts.operands[node.first + i];
    shapes::Visit(scene.csg_parts.shapes, ref, [&](const auto& shape) {
      using T = std::decay_t<decltype(shape)>;
      if constexpr (std::is_same_v<T, shapes::Csg>) {
        AppendCsg(out, scene, shape, depth + 1);
      } else {
        out += std::string(2 * depth + 2, ' ');
        AppendShape(out, scene, shape);
      }
    });
  }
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
  const Camera seed;
  if (scene.camera.position != seed.position || scene.camera.look_at != seed.look_at ||
      scene.camera.up != seed.up) {
    Append(out, "position", scene.camera.position);
    Append(out, "look_at", scene.camera.look_at);
    Append(out, "up", scene.camera.up);
  }
  out += '\n';
  if (scene.background != Vec3{0, 0, 0}) {
    out += "background";
    Append(out, scene.background.x);
    Append(out, scene.background.y);
    Append(out, scene.background.z);
    out += '\n';
  }
  for (const Light& l : scene.lights) AppendLight(out, l);
  for (const Sphere& s : scene.spheres) AppendShape(out, scene, s);
  for (const Plane& p : scene.planes) AppendShape(out, scene, p);
  for (const Box& b : scene.boxes) AppendShape(out, scene, b);
  for (const Cylinder& c : scene.cylinders) AppendShape(out, scene, c);
  for (const Cone& c : scene.cones) AppendShape(out, scene, c);
  for (const Disc& d : scene.discs) AppendShape(out, scene, d);
  for (const Torus& t : scene.tori) AppendShape(out, scene, t);
  for (const Triangle& t : scene.triangles) AppendShape(out, scene, t);
  for (const shapes::Instance& i : scene.instances) AppendShape(out, scene, i);
  for (const shapes::Csg& node : scene.csgs) AppendCsg(out, scene, node, 0);
  return out;
}

std::string SceneSummary(const Scene& scene) {
  return Counted(scene.ObjectCount(), "object", "objects") + ", " +
         Counted(scene.lights.size(), "light", "lights");
}

}  // namespace lancer::scene
