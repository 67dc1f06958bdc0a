#pragma once

#include <cstdint>

#include "scene/scene.h"

// Where light comes from: the directions, distances and intensities of each light's samples.
namespace lancer::render {

// One shadow ray's worth of a light, as seen from a point.
struct LightSample {
  Vec3 to_light;    // unit
  double distance;  // to the light's sample point; infinity for a light at infinity
  Vec3 intensity;   // arriving there before shadows: spot cone and fade applied, 1/n of it each
};

// How many samples a light takes: `samples` for an area light (radius > 0), else 1.
int SampleCount(const scene::Light& light);

// A spot light's cone by its cosines (cos angle, cos falloff), 1 and 1 for other lights.
struct SpotCone {
  double cos_full = 1, cos_zero = 1;
  bool spot = false;
  explicit SpotCone(const scene::Light& light);
};

// A spot light's cone: 1 within `angle` of its axis, 0 past `falloff`, and in between
// s = (cos a - cos falloff) / (cos angle - cos falloff), (3 - 2 s) s^2 (POV-Ray's spotlight,
// tightness 0). to_light is the unit direction from the lit point to the light. 1 otherwise.
double SpotFactor(const scene::Light& light, const Vec3& to_light);
// The same with the cone's cosines computed once (SpotCone(light)): the same value.
double SpotFactor(const scene::Light& light, const SpotCone& cone, const Vec3& to_light);

// The samples of one light seen from one point: sample `index` of count(). An area light is a
// disc of its radius centred on its position and facing the point, its samples the strata of
// SampleOffset (jittered inside their cell by a hash of `spin` when n is a square) mapped onto
// the disc (concentric mapping), turned by the angle 2 pi * spin. What does not depend on the
// sample (the disc's frame, its turn, the spot's cosines) is computed once, here: the
// trigonometry of those was two thirds of a render with a 16-sample area light. The light must
// outlive the sampler; `cone` is SpotCone(light).
class LightSampler {
 public:
  LightSampler(const scene::Light& light, const SpotCone& cone, const Vec3& point, double spin);
  int count() const { return count_; }
  LightSample Sample(int index) const;

 private:
  const scene::Light& light_;
  SpotCone cone_;
  Vec3 point_;
  int count_;
  // Area lights: the disc's axes, the stratified grid's side (0: not a square count), the
  // jitter's seed and the turn's cosine and sine.
  Vec3 a_, b_;
  int side_ = 0;
  std::uint32_t seed_ = 0;
  double cos_turn_ = 1, sin_turn_ = 0;
};

// Attenuation with distance: 2 / (1 + (d / fade_distance)^fade_power) when fade_distance > 0
// (POV-Ray's fade_distance / fade_power), else 1.
double FadeFactor(const scene::Light& light, double distance);

// A number in [0,1) from the bits of a point: a per-point turn of the area-light samples, so
// that their strata do not line up into bands (deterministic: the same point, the same turn).
double PointSpin(const Vec3& point);

}  // namespace lancer::render
