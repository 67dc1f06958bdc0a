#pragma once

#include "geometry/vec3.h"

namespace lancer {

// A 3x3 matrix acting on column vectors; here always a rotation (orthonormal, det +1).
struct Mat3 {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

  static constexpr Mat3 Identity() { return Mat3{}; }
  constexpr Vec3 operator*(const Vec3& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  constexpr Mat3 operator*(const Mat3& o) const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r.m[i][j] = m[i][0] * o.m[0][j] + m[i][1] * o.m[1][j] + m[i][2] * o.m[2][j];
    return r;
  }
  constexpr Mat3 Transposed() const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = m[j][i];
    return r;
  }
  // Column j: the image of the j-th basis vector.
  constexpr Vec3 Column(int j) const { return {m[0][j], m[1][j], m[2][j]}; }
  friend constexpr bool operator==(const Mat3&, const Mat3&) = default;
};

// The language's rotation rx, ry, rz (radians): x first, then y, then z, i.e. R = Rz*Ry*Rx.
Mat3 RotationXYZ(const Vec3& angles);

}  // namespace lancer
