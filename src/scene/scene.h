#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "geometry/rotation.h"
#include "geometry/vec3.h"
#include "scene/image.h"
#include "scene/pattern.h"
#include "shapes/csg.h"
#include "shapes/mesh.h"
#include "shapes/shape_set.h"

namespace lancer::scene {

// Phong texture of a shape. Colours are RGB in [0,1] (the language's 0..255 divided by 255).
struct Material {
  double kd = 1.0;       // diffuse coefficient, 0..1
  double ks = 0.0;       // specular (Phong highlight) coefficient, 0..1
  double phong = 1.0;    // Phong exponent, > 0
  double reflect = 0.0;  // mirror weight, 0..1 (the language defaults it to ks)
  Vec3 color{1, 1, 1};
  double transparency = 0;  // share of light passing through, tinted by the colour, 0..1
  double ior = 1;           // index of refraction inside the shape, > 0
  bool fresnel = false;     // mirror weight times the Fresnel reflectance; transmission the rest
  Pattern pattern;          // colour varying over the surface (none by default)
  friend bool operator==(const Material&, const Material&) = default;
};

// Index into Scene::materials; shapes share interned materials.
using MaterialId = std::uint32_t;

// The shapes, defined once in shapes/ (each with its material id).
using Sphere = shapes::Sphere;
using Plane = shapes::Plane;
using Box = shapes::Box;
using Cylinder = shapes::Cylinder;
using Cone = shapes::Cone;
using Disc = shapes::Disc;
using Torus = shapes::Torus;
using Triangle = shapes::Triangle;

enum class LightKind : std::uint8_t { kDirectional, kPoint, kSpot };

// A light at infinity (kDirectional: light travels along `direction`, unit), or at `position`
// (kPoint; kSpot: aimed along `direction`, full intensity within `angle` of it, none past
// `falloff`, smooth in between). Colour intensity in [0,1]^3. A `radius` > 0 makes a point or
// spot light a disc facing the lit point, sampled `samples` times (soft shadows).
struct Light {
  Light() = default;
  // A directional light.
  Light(const Vec3& direction_, const Vec3& intensity_)
      : direction(direction_), intensity(intensity_) {}

  Vec3 direction{0, -1, 0};
  Vec3 intensity{1, 1, 1};
  LightKind kind = LightKind::kDirectional;
  Vec3 position;
  double angle = 0;          // spot: half-angle of full intensity (radians)
  double falloff = 0;        // spot: half-angle where the intensity reaches 0 (radians)
  double fade_distance = 0;  // 0: no attenuation with distance
  double fade_power = 2;
  double radius = 0;
  int samples = 1;
};

// The eye at `position` looking at `look_at`, `up` the image's up (made orthogonal to the view
// direction); `angle` is the horizontal field of view in radians (rectilinear below pi, an
// equidistant fisheye from pi to 2 pi). `distance` is the focus distance of the thin lens when
// aperture > 0 (pinhole otherwise).
struct Camera {
  double distance = 1;
  double angle = 0.8;
  double aperture = 0;
  Vec3 position{0, 0, 0};
  Vec3 look_at{0, 0, 1};
  Vec3 up{0, 1, 0};
};

// Everything the renderer draws, in world space (left-handed: +x right, +y up, +z forward).
// The shapes put at the top level are the ShapeSet's vectors (spheres, planes, boxes, …).
struct Scene : shapes::ShapeSet {
  Vec3 ambient{0.1, 0.1, 0.1};
  Vec3 background{0, 0, 0};  // the colour of rays that hit nothing
  Camera camera;
  std::vector<Material> materials;
  std::vector<Light> lights;
  std::vector<TextureImage> images;  // Pattern::image indexes them
  // The operands of the CSG nodes (csgs), which are not drawn on their own.
  shapes::CsgParts csg_parts;
  // The meshes the instances place, each stored once.
  std::vector<std::shared_ptr<const shapes::Mesh>> meshes;

  // Shapes put into the scene (lights excluded; a CSG node or a mesh counts once).
  std::size_t ObjectCount() const { return ShapeCount(); }
};

}  // namespace lancer::scene
