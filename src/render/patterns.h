#pragma once

#include "scene/scene.h"

// Colour patterns: functions of a point in the object's own space (docs/language.md, Patterns).
namespace lancer::render {

// The surface colour of `material` at the world-space point: its colour, or its pattern's
// colour there (the point mapped by the pattern's to_object, then divided by its scale).
Vec3 SurfaceColour(const scene::Material& material, const Vec3& point, const scene::Scene& scene);

// The pattern's value at a point of pattern space (already scaled): 0 (`color`) .. 1 (`color2`).
double PatternValue(const scene::Pattern& pattern, const Vec3& p);

// Sum over six octaves of |PerlinNoise(2^i p)| / 2^i (geometry/noise.h): rough, about 0..1.
double Turbulence(const Vec3& p);

}  // namespace lancer::render
