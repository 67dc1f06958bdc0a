#pragma once

// The layout of make bench's sphere grid, shared by grid_scene (which writes it as .scn and
// .pov) and render_bench (which builds it in memory): count spheres on a cube of side
// s = ceil(cbrt(count)), spacing 1, filled x first, then y, then z; the front face 1.1 s ahead
// of the eye, rounded to a half; the floor 0.22 of that below, rounded to a half; the lowest
// spheres resting on it; one parallel light.

#include <cmath>

#include "geometry/rotation.h"
#include "geometry/vec3.h"

namespace lancer::bench {

inline constexpr double kGridAmbient = 0.2;
inline constexpr double kGridCameraAngle = 0.8;  // horizontal field of view, radians
inline constexpr double kGridRadius = 0.35;
inline constexpr Vec3 kGridLightRotation = {-0.6, 0, 0.4};  // from above, behind the eye, left
inline constexpr double kGridLightIntensity = 0.8;

struct GridLayout {
  explicit GridLayout(long count)
      : side(static_cast<int>(std::ceil(std::cbrt(static_cast<double>(count)) - 1e-9))),
        z0(Half(1.1 * side)),
        floor_y(Half(-0.22 * z0)),
        x0(-(side - 1) / 2.0),
        y0(floor_y + 0.5) {}

  // The centre of the sphere in column i, row j, layer k.
  Vec3 Center(int i, int j, int k) const { return {x0 + i, y0 + j, z0 + k}; }
  // The light's direction of travel.
  static Vec3 LightDirection() { return RotationXYZ(kGridLightRotation) * Vec3{0, -1, 0}; }

  // Rounds to a multiple of 0.5, so the coordinates print short and exact.
  static double Half(double value) { return std::round(2 * value) / 2; }

  int side;
  double z0, floor_y;  // the front face's z, the floor's height
  double x0, y0;       // the first sphere's x and y
};

}  // namespace lancer::bench
