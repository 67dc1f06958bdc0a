#pragma once

#include <cstdint>

#include "geometry/rotation.h"
#include "geometry/vec3.h"

namespace lancer::scene {

// How a texture's colour varies over a surface. kNone: the material's one colour.
enum class PatternKind : std::uint8_t {
  kNone,
  kChecker,
  kStripes,
  kRings,
  kGradient,
  kNoise,
  kMarble,
  kWood,
  kImage,
};

// How an image wraps onto a shape (kImage only).
enum class Mapping : std::uint8_t { kPlanar, kSpherical, kCylindrical };

// p_pattern = linear * p_world + offset: from world space to the object's own space, where the
// pattern is defined. Transformations of the object after its texture was given compose into it.
struct Affine {
  Mat3 linear;
  Vec3 offset;
  Vec3 Apply(const Vec3& p) const { return linear * p + offset; }
  friend bool operator==(const Affine&, const Affine&) = default;
};

// A pattern between the material's `color` and `color2`; formulas in docs/language.md.
struct Pattern {
  PatternKind kind = PatternKind::kNone;
  Vec3 color2{0, 0, 0};
  double scale = 1;         // size of one cell, stripe, ring or noise feature
  double turbulence = 0;    // noise, marble, wood: how much turbulence displaces the pattern
  std::uint32_t image = 0;  // kImage: index into Scene::images
  Mapping mapping = Mapping::kPlanar;
  Affine to_object;
  friend bool operator==(const Pattern&, const Pattern&) = default;
};

}  // namespace lancer::scene
