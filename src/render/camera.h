#pragma once

#include <cstdint>

#include "geometry/ray.h"
#include "scene/scene.h"

namespace lancer::render {

// What a camera needs per ray, computed once: its orthonormal frame (right = up x forward,
// left-handed) and the image's scale.
struct CameraFrame {
  Vec3 origin, right, up, forward;
  double half_width = 0, half_height = 0;  // rectilinear: tan(angle / 2) and its vertical share
  bool fisheye = false;                    // angle >= pi: equidistant fisheye
  double half_angle = 0;                   // fisheye: angle / 2, reached at the image's side
  double aspect = 1;                       // height / width
  double distance = 1, aperture = 0;
};

// The frame of a valid camera (look_at != position, up not parallel to the view) for a
// width x height image.
CameraFrame MakeCameraFrame(const scene::Camera& camera, int width, int height);

// The primary ray through image position (x, y), in pixel units from the top-left corner of
// a width x height image (pixel (i, j) covers [i, i+1) x [j, j+1)). Below pi the projection is
// rectilinear (a pinhole); from pi on it is an equidistant fisheye: the angle from the view
// direction grows linearly with the distance from the image centre, angle / 2 at the left and
// right edges, and a position whose angle would pass pi sees no scene (false: the background).
// (lens_u, lens_v) in [0,1)^2 pick the point on the thin lens when aperture > 0 (the lens
// diameter); the ray then still meets the pinhole ray at `distance` along it (rectilinear:
// at depth `distance`). The direction is unit length.
bool CameraRay(const CameraFrame& frame, int width, int height, double x, double y, double lens_u,
               double lens_v, Ray* ray);

// CameraRay's rectilinear pinhole ray (aperture 0, angle below pi) in two halves, each the
// same for a whole column or row of samples: the right-hand term of image position x, the
// upward term of position y, and the ray through both, which is CameraRay's bit for bit (it
// is how CameraRay makes it). The renderer computes each term once per tile column and row.
inline Vec3 ColumnTerm(const CameraFrame& frame, int width, double x) {
  return frame.right * ((2 * x / width - 1) * frame.half_width);
}
inline Vec3 RowTerm(const CameraFrame& frame, int height, double y) {
  return frame.up * ((1 - 2 * y / height) * frame.half_height);
}
inline Vec3 PinholeThrough(const CameraFrame& frame, const Vec3& column, const Vec3& row) {
  return column + row + frame.forward;
}
inline Ray PinholeRay(const CameraFrame& frame, const Vec3& column, const Vec3& row) {
  return {frame.origin, Normalize(PinholeThrough(frame, column, row))};
}

// The same for a camera given whole (computes its frame; for tests and tools).
Ray CameraRay(const scene::Camera& camera, int width, int height, double x, double y, double lens_u,
              double lens_v);

// Position in [0,1)^2 of sample `index` of `count` inside a pixel: the centres of a
// sqrt(count) x sqrt(count) grid when count is a square, else an R2 low-discrepancy sequence.
void SampleOffset(int index, int count, double* u, double* v);

// The point of the unit disc for (u, v) in [0,1)^2 (Shirley and Chiu's concentric mapping:
// strata of the square stay strata of the disc).
void ConcentricDisc(double u, double v, double* x, double* y);
// The same point in polar form: radius in [0,1] (signed as the mapping gives it) and angle.
void ConcentricDiscPolar(double u, double v, double* radius, double* phi);

// A deterministic pseudo-random number in [0,1) for the given integers (no shared state).
double HashToUnit(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t stream);

}  // namespace lancer::render
