#include "render/tracer.h"

#include <algorithm>
#include <cmath>

#include "render/patterns.h"
#include "render/scratch.h"

namespace lancer::render {
namespace {

// The shadow rays toward each light at infinity all go its way: with shadow_grid, one grid
// across each such direction (Accelerator::PrepareDirection).
accel::Accelerator BuildAccelerator(const scene::Scene& scene, int threads, bool shadow_grid) {
  accel::BuildOptions options{.max_leaf_size = 4, .threads = threads};
  if (shadow_grid)
    for (const scene::Light& light : scene.lights)
      if (light.kind == scene::LightKind::kDirectional)
        options.shadow_directions.push_back(-light.direction);
  return accel::Accelerator(scene, scene.csg_parts, scene.meshes, options);
}

}  // namespace

Tracer::Tracer(const scene::Scene& scene, int build_threads, bool shadow_grid)
    : scene_(scene), accelerator_(BuildAccelerator(scene, build_threads, shadow_grid)) {
  for (const scene::Light& light : scene.lights) {
    spot_cones_.emplace_back(light);
    directional_only_ = directional_only_ && light.kind == scene::LightKind::kDirectional;
  }
  surface_needed_ = !scene.lights.empty();
  for (const scene::Material& material : scene.materials) {
    has_transparent_ = has_transparent_ || material.transparency > 0;
    surface_needed_ = surface_needed_ || material.reflect > 0 || material.transparency > 0 ||
                      material.pattern.kind != scene::PatternKind::kNone || material.fresnel;
  }
}

const scene::Material& Tracer::MaterialOf(const accel::Hit& hit) const {
  const scene::MaterialId id = hit.material;
  return id < scene_.materials.size() ? scene_.materials[id] : default_material_;
}

Vec3 Tracer::Trace(const Ray& ray, int depth, std::uint64_t* rays, double weight,
                   accel::Leaving leaving) const {
  ++*rays;
  accel::Hit hit;
  if (!accelerator_.Intersect(ray, 0, kNoHit, &hit, surface_needed_, leaving))
    return scene_.background;
  return Shade(ray, hit, depth, rays, weight);
}

[[gnu::always_inline]] inline bool Tracer::SeedPath(const scene::Material& material) const {
  return surface_needed_ && directional_only_ && !has_transparent_ &&
         material.pattern.kind == scene::PatternKind::kNone && !material.fresnel;
}

[[gnu::always_inline]] inline void Tracer::SeedPointOf(const Ray& ray, const accel::Hit& hit,
                                                       SeedPoint* out) const {
  SeedPoint& p = *out;
  p.direction = Normalize(ray.direction);
  const Vec3 point = ray.At(hit.t);
  // Both sides of every surface are lit: use the normal on the viewer's side.
  const bool inner_side = Dot(hit.normal, p.direction) > 0;
  p.normal = inner_side ? -hit.normal : hit.normal;
  p.leaving = accel::LeavingSurface(hit, !inner_side);
  // Offset along the normal so that secondary rays cannot hit this surface again.
  p.origin = point + p.normal * SurfaceOffset(ray.origin, point);
}

[[gnu::always_inline]] inline bool Tracer::SeedMirror(const SeedPoint& p,
                                                      const scene::Material& material, int depth,
                                                      double weight, Ray* mirror,
                                                      double* mirror_weight) const {
  *mirror_weight = weight * material.reflect;
  if (!(depth > 0 && material.reflect > 0 && *mirror_weight >= kBailout)) return false;
  *mirror = {p.origin, p.direction - p.normal * (2 * Dot(p.direction, p.normal))};
  return true;
}

[[gnu::always_inline]] inline Vec3 Tracer::SeedFinish(const SeedPoint& p,
                                                      const scene::Material& material, Vec3 colour,
                                                      int depth, std::uint64_t* rays,
                                                      double weight) const {
  Ray mirror;
  double mirror_weight;
  if (SeedMirror(p, material, depth, weight, &mirror, &mirror_weight))
    colour += Trace(mirror, depth - 1, rays, mirror_weight, p.leaving) * material.reflect;
  return Saturate(colour);
}

void Tracer::TracePacket(std::span<const Ray> rays, int depth, std::uint64_t* rays_traced,
                         Vec3* colours) const {
  Scratch<accel::Hit, accel::Accelerator::kPacket> scratch;
  accel::Hit* hits = scratch.data();
  const unsigned found = accelerator_.IntersectPacket(rays, 0, kNoHit, hits, surface_needed_);
  ShadeHits(rays, hits, found, nullptr, depth, rays_traced, colours, 0);
}

void Tracer::ShadeHits(std::span<const Ray> rays, const accel::Hit* hits, unsigned found,
                       const double* weights, int depth, std::uint64_t* rays_traced, Vec3* colours,
                       int bounce) const {
  const std::size_t count = std::min<std::size_t>(rays.size(), accel::Accelerator::kPacket);
  *rays_traced += count;
  // The seed's surfaces (SeedPath) are shaded together, with their materials as looked up here.
  Scratch<const scene::Material*, accel::Accelerator::kPacket> materials;
  unsigned seed = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if ((found >> i & 1) == 0) {
      colours[i] = scene_.background;
      continue;
    }
    const scene::Material& material = MaterialOf(hits[i]);
    if (SeedPath(material)) {
      materials[i] = &material;
      seed |= 1u << i;
    } else {
      colours[i] =
          Shade(rays[i], hits[i], depth, rays_traced, weights != nullptr ? weights[i] : 1.0);
    }
  }
  if (seed != 0)
    ShadeSeedPacket(rays, hits, materials.data(), seed, weights, depth, rays_traced, colours,
                    bounce);
}

void Tracer::TraceMirrors(std::span<const Ray> rays, const accel::Leaving* leaving,
                          const double* weights, int depth, std::uint64_t* rays_traced,
                          Vec3* colours, int bounce) const {
  Scratch<accel::Hit, accel::Accelerator::kPacket> scratch;
  accel::Hit* hits = scratch.data();
  const std::size_t count = std::min<std::size_t>(rays.size(), accel::Accelerator::kPacket);
  // The mirror rays of a primary packet's hits start from neighbouring points in nearby
  // directions, and are walked as groups; after another bounce they have scattered, and the
  // group walk no longer pays (on grids of 10^3 and 10^5 mirror spheres, walking the second
  // bounce's rays as groups too took 0-4 % longer).
  unsigned found = 0;
  if (bounce == 1) {
    found = accelerator_.IntersectGroup(rays, leaving, hits, surface_needed_);
  } else {
    found = accelerator_.IntersectEach(rays.first(count), leaving, hits, surface_needed_);
  }
  ShadeHits(rays, hits, found, weights, depth, rays_traced, colours, bounce);
}

void Tracer::ShadeSeedPacket(std::span<const Ray> rays, const accel::Hit* hits,
                             const scene::Material* const* materials, unsigned seed,
                             const double* weights, int depth, std::uint64_t* rays_traced,
                             Vec3* colours, int bounce) const {
  constexpr int kPacket = accel::Accelerator::kPacket;
  Scratch<SeedPoint, kPacket> points;
  for (unsigned rest = seed; rest != 0; rest &= rest - 1) {
    const int i = __builtin_ctz(rest);
    SeedPointOf(rays[i], hits[i], &points[i]);
    colours[i] = scene_.ambient * materials[i]->color;
  }
  for (const scene::Light& light : scene_.lights) {
    const Vec3 to_light = -light.direction;
    Scratch<Ray, kPacket> shadow;
    Scratch<accel::Leaving, kPacket> leaving;
    Scratch<int, kPacket> of;  // the ray of each shadow ray
    int n = 0;
    for (unsigned rest = seed; rest != 0; rest &= rest - 1) {
      const int i = __builtin_ctz(rest);
      // A light behind the surface is blocked by the surface itself: its ray is written but
      // not counted (no branch: the side a light is on is data; a NaN is counted, as before).
      shadow[n] = {points[i].origin, to_light};
      leaving[n] = points[i].leaving;
      of[n] = i;
      n += !(Dot(points[i].normal, to_light) <= 0) ? 1 : 0;
    }
    *rays_traced += static_cast<std::uint64_t>(n);
    // The shadow rays of a primary packet start from neighbouring points (their spheres walked
    // in packets); those of mirror rays' hits are scattered, and go one by one (each through
    // the light's grid, where it has one).
    unsigned occluded = 0;
    if (bounce == 0) {
      occluded = accelerator_.OccludedPacket(std::span<const Ray>(shadow.data(), n), 0, kNoHit,
                                             leaving.data());
    } else {
      occluded = accelerator_.OccludedEach(std::span<const Ray>(shadow.data(), n), 0, kNoHit,
                                           leaving.data());
    }
    for (int s = 0; s < n; ++s) {
      if ((occluded >> s & 1) != 0) continue;
      const int i = of[s];
      colours[i] += LightContribution(*materials[i], points[i].normal, to_light,
                                      -points[i].direction, light.intensity);
    }
  }
  // SeedFinish for the packet: the mirror rays that it would trace, traced together.
  Scratch<Ray, kPacket> mirrors;
  Scratch<accel::Leaving, kPacket> leaving;
  Scratch<double, kPacket> mirror_weights;
  Scratch<int, kPacket> of;  // the ray of each mirror ray
  int n = 0;
  for (unsigned rest = seed; rest != 0; rest &= rest - 1) {
    const int i = __builtin_ctz(rest);
    if (SeedMirror(points[i], *materials[i], depth, weights != nullptr ? weights[i] : 1.0,
                   &mirrors[n], &mirror_weights[n])) {
      leaving[n] = points[i].leaving;
      of[n++] = i;
    } else {
      colours[i] = Saturate(colours[i]);
    }
  }
  if (n == 0) return;
  Scratch<Vec3, kPacket> seen;
  TraceMirrors(std::span<const Ray>(mirrors.data(), n), leaving.data(), mirror_weights.data(),
               depth - 1, rays_traced, seen.data(), bounce + 1);
  for (int m = 0; m < n; ++m) {
    const int i = of[m];
    colours[i] = Saturate(colours[i] + seen[m] * materials[i]->reflect);
  }
}

Vec3 Tracer::Shade(const Ray& ray, const accel::Hit& hit, int depth, std::uint64_t* rays,
                   double weight) const {
  const scene::Material& material = MaterialOf(hit);
  // Without lights, mirrors, glass or patterns a surface shows its ambient colour (what the
  // path below computes then), and its normal is not needed.
  if (!surface_needed_) return Saturate(scene_.ambient * material.color);
  // The seed's surfaces keep the seed's path, unchanged: opaque, one colour, lights at infinity.
  if (!SeedPath(material)) return ShadeGeneral(ray, hit, material, depth, rays, weight);
  SeedPoint p;
  SeedPointOf(ray, hit, &p);
  const Vec3 to_eye = -p.direction;
  Vec3 colour = scene_.ambient * material.color;
  for (const scene::Light& light : scene_.lights) {
    const Vec3 to_light = -light.direction;
    // A light behind the surface is blocked by the surface itself.
    if (Dot(p.normal, to_light) <= 0) continue;
    ++*rays;
    if (accelerator_.Occluded({p.origin, to_light}, 0, kNoHit, p.leaving)) continue;
    colour += LightContribution(material, p.normal, to_light, to_eye, light.intensity);
  }
  return SeedFinish(p, material, colour, depth, rays, weight);
}

Vec3 Tracer::ShadeGeneral(const Ray& ray, const accel::Hit& hit, const scene::Material& material,
                          int depth, std::uint64_t* rays, double weight) const {
  const Vec3 direction = Normalize(ray.direction);
  const Vec3 point = ray.At(hit.t);
  const bool entering = Dot(hit.normal, direction) <= 0;
  const Vec3 normal = entering ? hit.normal : -hit.normal;
  const double offset = SurfaceOffset(ray.origin, point);
  const Vec3 origin = point + normal * offset;
  const Vec3 colour_here = SurfaceColour(material, point, scene_);
  const double t = material.transparency;
  Vec3 colour = DirectLight(material, colour_here, 1 - t, origin, normal, -direction, rays);
  // n2 / n1 across this surface: into the shape from the air, or out of it into the air.
  const double relative_ior = entering ? material.ior : 1 / material.ior;
  double reflect = material.reflect;
  if (material.fresnel) reflect *= FresnelReflectance(-Dot(direction, normal), relative_ior);
  const Vec3 mirror = direction - normal * (2 * Dot(direction, normal));
  if (t > 0 && depth > 0) {
    // Light through the surface, filtered by its colour; with Fresnel, what is not reflected.
    const Vec3 filter = colour_here * (t * (material.fresnel ? 1 - reflect : 1));
    const double filter_weight = weight * std::max({filter.x, filter.y, filter.z});
    if (filter_weight >= kBailout) {
      Vec3 refracted = direction;
      if (material.ior != 1 && !Refract(direction, normal, 1 / relative_ior, &refracted)) {
        // Total internal reflection: the light that would pass is reflected, unfiltered (as
        // POV-Ray does).
        colour += Trace({origin, mirror}, depth - 1, rays, filter_weight);
      } else {
        colour +=
            filter * Trace({point - normal * offset, refracted}, depth - 1, rays, filter_weight);
      }
    }
  }
  const double reflected_weight = weight * reflect;
  if (depth > 0 && reflect > 0 && reflected_weight >= kBailout)
    colour += Trace({origin, mirror}, depth - 1, rays, reflected_weight) * reflect;
  return Saturate(colour);
}

}  // namespace lancer::render
