#pragma once

#include <cstdint>
#include <vector>

#include "accel/accelerator.h"
#include "scene/scene.h"
#include "shapes/ray.h"

namespace lancer::render {

// Component-wise clamp to [0,1].
Vec3 Saturate(const Vec3& colour);

// The Phong contribution of one light that reaches the point, before clamping:
// intensity * (kd * max(0, N.L) * C + ks * max(0, R.V)^phong), R the mirror of L about N.
// normal faces the viewer, to_light and to_eye are unit.
Vec3 LightContribution(const scene::Material& material, const Vec3& normal, const Vec3& to_light,
                       const Vec3& to_eye, const Vec3& intensity);

// How far to move a ray's origin off the surface at `point`, reached from `origin`, so that
// it cannot hit that surface again: relative to the magnitudes involved.
double SurfaceOffset(const Vec3& origin, const Vec3& point);

// Whitted-style tracing of one scene: hard shadows from lights at infinity, mirror reflection.
class Tracer {
 public:
  // Builds the accelerator over the scene's shapes.
  Tracer(const scene::Scene& scene, int build_threads);

  // The colour (clamped to [0,1]) seen along the ray, following up to `depth` reflection
  // bounces. `weight` is the share of the pixel this ray stands for (the product of the
  // mirror weights on its way): a bounce whose weight falls below kBailout, which could not
  // change the pixel by a whole level, is not traced (POV-Ray's adc_bailout, 1/255).
  // Adds the rays it traces to *rays.
  Vec3 Trace(const shapes::Ray& ray, int depth, std::uint64_t* rays, double weight = 1.0) const;

  static constexpr double kBailout = 1.0 / 255;

  const accel::Accelerator& accelerator() const { return accelerator_; }

 private:
  const scene::Material& MaterialOf(const accel::Hit& hit) const;

  const scene::Scene& scene_;
  accel::Accelerator accelerator_;
  scene::Material default_material_;
};

}  // namespace lancer::render
