#pragma once

#include <cstdint>

#include "scene/scene.h"
#include "shapes/ray.h"

namespace lancer::render {

// The primary ray through image position (x, y), in pixel units from the top-left corner of
// a width x height image (pixel (i, j) covers [i, i+1) x [j, j+1)). (lens_u, lens_v) in [0,1)^2
// pick the point on the thin lens when camera.aperture > 0 (the lens diameter); the ray then
// still meets the pinhole ray at depth z = camera.distance. The direction is unit length.
shapes::Ray CameraRay(const scene::Camera& camera, int width, int height, double x, double y,
                      double lens_u, double lens_v);

// Position in [0,1)^2 of sample `index` of `count` inside a pixel: the centres of a
// sqrt(count) x sqrt(count) grid when count is a square, else an R2 low-discrepancy sequence.
void SampleOffset(int index, int count, double* u, double* v);

// A deterministic pseudo-random number in [0,1) for the given integers (no shared state).
double HashToUnit(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t stream);

}  // namespace lancer::render
