#pragma once

#include "scene/scene.h"

// Surface optics: the Phong terms of one light, Fresnel reflectance, Snell refraction.
namespace lancer::render {

// The Phong contribution of one light that reaches the point, before clamping:
// intensity * (kd * max(0, N.L) * C + ks * max(0, R.V)^phong), R the mirror of L about N,
// C = material.color. normal faces the viewer, to_light and to_eye are unit.
Vec3 LightContribution(const scene::Material& material, const Vec3& normal, const Vec3& to_light,
                       const Vec3& to_eye, const Vec3& intensity);

// The same with the surface colour C given (a pattern's) and the diffuse term times `opacity`
// (1 - transparency; the highlight is not weakened, as in POV-Ray).
Vec3 LightContribution(const scene::Material& material, const Vec3& colour, double opacity,
                       const Vec3& normal, const Vec3& to_light, const Vec3& to_eye,
                       const Vec3& intensity);

// Fresnel reflectance of unpolarised light meeting, at cos_incidence (> 0) from its normal, a
// medium whose index relative to the one the light comes from is `relative_ior` (n2 / n1);
// 1 past the critical angle. POV-Ray's FresnelR.
double FresnelReflectance(double cos_incidence, double relative_ior);

// Snell's law: the direction of `direction` (unit) refracted through a surface of unit normal
// `normal` (facing the incoming ray), `eta` = n1 / n2. False on total internal reflection.
bool Refract(const Vec3& direction, const Vec3& normal, double eta, Vec3* refracted);

}  // namespace lancer::render
