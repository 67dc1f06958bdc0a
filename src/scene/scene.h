#pragma once

#include <cstdint>
#include <vector>

#include "geometry/rotation.h"
#include "geometry/vec3.h"

namespace lancer::scene {

// Phong texture of a shape. Colours are RGB in [0,1] (the language's 0..255 divided by 255).
struct Material {
  double kd = 1.0;       // diffuse coefficient, 0..1
  double ks = 0.0;       // specular (Phong highlight) coefficient, 0..1
  double phong = 1.0;    // Phong exponent, > 0
  double reflect = 0.0;  // mirror weight, 0..1 (the language defaults it to ks)
  Vec3 color{1, 1, 1};
  friend bool operator==(const Material&, const Material&) = default;
};

// Index into Scene::materials; shapes share interned materials.
using MaterialId = std::uint32_t;

struct Sphere {
  Vec3 center;
  double radius = 1;
  MaterialId material = 0;
};

// The points p with Dot(normal, p) == shift; normal is unit length. Both sides are lit.
struct Plane {
  Vec3 normal{0, 1, 0};
  double shift = 0;
  MaterialId material = 0;
};

// A box centred on `center` with side lengths `lengths` along its own axes, which are the
// columns of `orientation` in world space.
struct Box {
  Vec3 center;
  Vec3 lengths{1, 1, 1};
  Mat3 orientation;
  MaterialId material = 0;
};

// A light at infinity: light travels along `direction` (unit); colour intensity in [0,1]^3.
struct Light {
  Vec3 direction{0, -1, 0};
  Vec3 intensity{1, 1, 1};
};

// Eye at the origin looking along +z; `angle` is the horizontal field of view in radians.
// `distance` is the focus distance of the thin lens when aperture > 0 (pinhole otherwise).
struct Camera {
  double distance = 1;
  double angle = 0.8;
  double aperture = 0;
};

// Everything the renderer draws, in world space (left-handed: +x right, +y up, +z forward).
struct Scene {
  Vec3 ambient{0.1, 0.1, 0.1};
  Camera camera;
  std::vector<Material> materials;
  std::vector<Sphere> spheres;
  std::vector<Plane> planes;
  std::vector<Box> boxes;
  std::vector<Light> lights;

  // Shapes put into the scene (lights excluded).
  std::size_t ObjectCount() const { return spheres.size() + planes.size() + boxes.size(); }
};

}  // namespace lancer::scene
