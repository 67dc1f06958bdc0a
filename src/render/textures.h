#pragma once

#include "scene/scene.h"

// Image textures: how an image wraps onto a shape (docs/language.md, Image textures).
namespace lancer::render {

// The (u, v) in [0,1)^2 of the image at a point of pattern space: planar, the x-y plane, the
// image's [0,1]^2 square repeated (v up); spherical, longitude about y from -z and latitude
// from the bottom; cylindrical, longitude about y and v = frac(y).
void ImageCoordinates(scene::Mapping mapping, const Vec3& p, double* u, double* v);

// The colour of the pixel of `image` under (u, v) (nearest pixel; v = 0 is the bottom row).
Vec3 ImageColour(const scene::TextureImage& image, double u, double v);

}  // namespace lancer::render
