#pragma once

#include "geometry/vec3.h"

namespace lancer {

// Gradient noise (Perlin's improved noise, 2002: quintic fade, 12 edge gradients, with our own
// fixed permutation): smooth, in about -1..1, 0 at every point of integer coordinates, the
// same in every run and on every machine. One function for both the language's noise(x, y, z)
// and the texture patterns, so that a scene can place objects by the noise its colours show.
double PerlinNoise(const Vec3& p);

}  // namespace lancer
