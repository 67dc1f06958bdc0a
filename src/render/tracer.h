#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "accel/accelerator.h"
#include "render/lights.h"
#include "render/materials.h"
#include "scene/scene.h"

namespace lancer::render {

// Component-wise clamp to [0,1].
inline Vec3 Saturate(const Vec3& c) {
  return {std::clamp(c.x, 0.0, 1.0), std::clamp(c.y, 0.0, 1.0), std::clamp(c.z, 0.0, 1.0)};
}

// How far to move a ray's origin off the surface at `point`, reached from `origin`, so that
// it cannot hit that surface again: relative to the magnitudes involved. Double rounding of a
// hit point is ~1e-16 of these magnitudes; 1e-9 leaves a wide margin and stays far below
// anything visible (5e-6 at the coordinates ~5000 of Annex A). Inline: it is on every
// secondary ray's path.
inline double SurfaceOffset(const Vec3& origin, const Vec3& point) {
  const double o = std::max({std::abs(origin.x), std::abs(origin.y), std::abs(origin.z)});
  const double p = std::max({std::abs(point.x), std::abs(point.y), std::abs(point.z)});
  return 1e-9 * std::max({o, p, 1e-3});
}

// Whitted-style tracing of one scene: shadows (hard, soft from area lights, tinted through
// transparent shapes), mirror reflection, refraction.
class Tracer {
 public:
  // Builds the accelerator over the scene's shapes.
  // shadow_grid: whether to prepare the accelerator for each light at infinity's shadow rays
  // (Accelerator::PrepareDirection).
  Tracer(const scene::Scene& scene, int build_threads, bool shadow_grid = true);

  // The colour (clamped to [0,1]) seen along the ray, following up to `depth` reflection and
  // refraction bounces. `weight` is the share of the pixel this ray stands for (the product of
  // the mirror and transmission weights on its way): a bounce whose weight falls below
  // kBailout, which could not change the pixel by a whole level, is not traced (POV-Ray's
  // adc_bailout, 1/255). A ray that hits nothing sees the scene's background.
  // Adds the rays it traces to *rays. `leaving`: the surface the ray starts from, when it
  // cannot meet it again (accel::Leaving), which its query then does not test.
  Vec3 Trace(const Ray& ray, int depth, std::uint64_t* rays, double weight = 1.0,
             accel::Leaving leaving = {}) const;

  // Trace for each of up to accel::Accelerator::kPacket primary rays (weight 1), their
  // closest hits found together (Accelerator::IntersectPacket): colours[i] is
  // Trace(rays[i], depth, rays_traced), the same bytes.
  void TracePacket(std::span<const Ray> rays, int depth, std::uint64_t* rays_traced,
                   Vec3* colours) const;

  static constexpr double kBailout = 1.0 / 255;

  const accel::Accelerator& accelerator() const { return accelerator_; }

 private:
  const scene::Material& MaterialOf(const accel::Hit& hit) const;
  // The colour of a ray's closest hit: everything Trace does after finding it.
  Vec3 Shade(const Ray& ray, const accel::Hit& hit, int depth, std::uint64_t* rays,
             double weight) const;
  // Whether a surface of this material takes the seed's path: lights, all at infinity; no
  // transparent material in the scene; one colour, no Fresnel.
  bool SeedPath(const scene::Material& material) const;
  // The seed's path in parts: the ray's unit direction, the normal on the viewer's side, and
  // the point moved off the surface, where shadow and mirror rays start (both go to the side
  // of that normal, so they leave the surface)...
  struct SeedPoint {
    Vec3 direction, normal, origin;
    accel::Leaving leaving;
  };
  void SeedPointOf(const Ray& ray, const accel::Hit& hit, SeedPoint* out) const;
  // ... whether its mirror ray is traced (a mirror, bounces left, a weight of kBailout or more),
  // that ray and its weight ...
  bool SeedMirror(const SeedPoint& point, const scene::Material& material, int depth, double weight,
                  Ray* mirror, double* mirror_weight) const;
  // ... and, given the colour lit there, the mirror's share added and the sum clamped.
  Vec3 SeedFinish(const SeedPoint& point, const scene::Material& material, Vec3 colour, int depth,
                  std::uint64_t* rays, double weight) const;
  // What TracePacket and TraceMirrors do once the closest hits are found (bit i of `found`:
  // rays[i] has hits[i]): the background, Shade, or for the seed's surfaces ShadeSeedPacket;
  // weights and bounce as there.
  void ShadeHits(std::span<const Ray> rays, const accel::Hit* hits, unsigned found,
                 const double* weights, int depth, std::uint64_t* rays_traced, Vec3* colours,
                 int bounce) const;
  // Shade for the rays of a packet in `seed` (all SeedPath, hit i's material materials[i]),
  // each of weight weights[i] (null: 1), `bounce` mirror bounces after a primary ray (0:
  // primary rays): their shadow rays toward each light traced together
  // (Accelerator::OccludedPacket) where they are primary, and their mirror rays together too
  // (TraceMirrors): the same colours.
  void ShadeSeedPacket(std::span<const Ray> rays, const accel::Hit* hits,
                       const scene::Material* const* materials, unsigned seed,
                       const double* weights, int depth, std::uint64_t* rays_traced, Vec3* colours,
                       int bounce) const;
  // Trace for each of up to accel::Accelerator::kPacket mirror rays of bounce `bounce` (1: off
  // the hits of primary rays), ray i of weight weights[i] leaving leaving[i]: colours[i] is
  // Trace(rays[i], depth, rays_traced, weights[i], leaving[i]), the same bytes. The first
  // bounce's closest hits are found together (Accelerator::IntersectGroup).
  void TraceMirrors(std::span<const Ray> rays, const accel::Leaving* leaving, const double* weights,
                    int depth, std::uint64_t* rays_traced, Vec3* colours, int bounce) const;
  // Everything but the seed's opaque, plain, directionally lit surface: patterns, point, spot
  // and area lights, transparency, refraction, Fresnel.
  Vec3 ShadeGeneral(const Ray& ray, const accel::Hit& hit, const scene::Material& material,
                    int depth, std::uint64_t* rays, double weight) const;
  // Ambient plus every light's Phong terms at a point (lights.cpp); origin is the point moved
  // off the surface, normal faces the viewer. The diffuse and ambient terms are times opacity.
  Vec3 DirectLight(const scene::Material& material, const Vec3& colour, double opacity,
                   const Vec3& origin, const Vec3& normal, const Vec3& to_eye,
                   std::uint64_t* rays) const;
  // The share of light that travels from origin along the unit direction for `distance`
  // (lights.cpp): 0 past an opaque shape, the product of colour * transparency of each
  // transparent surface crossed. Counts the rays it traces past the first.
  Vec3 Transmittance(const Vec3& origin, const Vec3& direction, double distance,
                     std::uint64_t* rays) const;

  const scene::Scene& scene_;
  accel::Accelerator accelerator_;
  scene::Material default_material_;
  std::vector<SpotCone> spot_cones_;  // each light's, computed once
  bool directional_only_ = true;      // every light is at infinity
  bool has_transparent_ = false;      // some material lets light through
  // Some surface's colour depends on more than its material's colour and the ambient light:
  // there are lights, or a material reflects, lets light through or has a pattern.
  bool surface_needed_ = true;
};

}  // namespace lancer::render
