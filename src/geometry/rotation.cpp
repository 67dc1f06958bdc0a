#include "geometry/rotation.h"

#include <cmath>

namespace lancer {

namespace {

// cos(pi / 2) is 6e-17, not 0, because pi is rounded: snap such residues so that quarter
// turns are exact and axis-aligned shapes stay axis-aligned.
double Snap(double value) { return std::abs(value) < 1e-15 ? 0.0 : value; }

}  // namespace

Mat3 RotationXYZ(const Vec3& angles) {
  const double cx = Snap(std::cos(angles.x)), sx = Snap(std::sin(angles.x));
  const double cy = Snap(std::cos(angles.y)), sy = Snap(std::sin(angles.y));
  const double cz = Snap(std::cos(angles.z)), sz = Snap(std::sin(angles.z));
  Mat3 rx, ry, rz;
  rx.m[1][1] = cx;
  rx.m[1][2] = -sx;
  rx.m[2][1] = sx;
  rx.m[2][2] = cx;
  ry.m[0][0] = cy;
  ry.m[0][2] = sy;
  ry.m[2][0] = -sy;
  ry.m[2][2] = cy;
  rz.m[0][0] = cz;
  rz.m[0][1] = -sz;
  rz.m[1][0] = sz;
  rz.m[1][1] = cz;
  return rz * ry * rx;
}

}  // namespace lancer
