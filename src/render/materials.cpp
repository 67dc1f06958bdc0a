#include "render/materials.h"

#include <algorithm>
#include <cmath>

namespace lancer::render {
namespace {

// ks (r.v)^phong: without the library's pow where r.v is 0 and the exponent positive, whose
// power is +0 (about half the lit points see no highlight).
double Highlight(const scene::Material& material, double r_dot_v) {
  if (!(material.ks > 0)) return 0;
  if (r_dot_v == 0 && material.phong > 0) return material.ks * 0.0;
  return material.ks * std::pow(r_dot_v, material.phong);
}

}  // namespace

Vec3 LightContribution(const scene::Material& material, const Vec3& normal, const Vec3& to_light,
                       const Vec3& to_eye, const Vec3& intensity) {
  const double n_dot_l = Dot(normal, to_light);
  const Vec3 mirrored = normal * (2 * n_dot_l) - to_light;
  const double r_dot_v = std::max(0.0, Dot(mirrored, to_eye));
  const double highlight = Highlight(material, r_dot_v);
  const Vec3 diffuse = material.color * (material.kd * std::max(0.0, n_dot_l));
  return intensity * (diffuse + Vec3{highlight, highlight, highlight});
}

Vec3 LightContribution(const scene::Material& material, const Vec3& colour, double opacity,
                       const Vec3& normal, const Vec3& to_light, const Vec3& to_eye,
                       const Vec3& intensity) {
  const double n_dot_l = Dot(normal, to_light);
  const Vec3 mirrored = normal * (2 * n_dot_l) - to_light;
  const double r_dot_v = std::max(0.0, Dot(mirrored, to_eye));
  const double highlight = Highlight(material, r_dot_v);
  const Vec3 diffuse = colour * (material.kd * std::max(0.0, n_dot_l) * opacity);
  return intensity * (diffuse + Vec3{highlight, highlight, highlight});
}

double FresnelReflectance(double cos_incidence, double relative_ior) {
  // R = 1/2 ((g - c) / (g + c))^2 (1 + ((c (g + c) - 1) / (c (g - c) + 1))^2),
  // g = sqrt(n^2 + c^2 - 1): the exact unpolarised reflectance of a dielectric.
  const double c = cos_incidence;
  const double g_squared = relative_ior * relative_ior + c * c - 1;
  if (g_squared <= 0) return 1;
  const double g = std::sqrt(g_squared);
  const double a = (g - c) / (g + c);
  const double b = (c * (g + c) - 1) / (c * (g - c) + 1);
  return std::clamp(0.5 * a * a * (1 + b * b), 0.0, 1.0);
}

bool Refract(const Vec3& direction, const Vec3& normal, double eta, Vec3* refracted) {
  // Heckbert's form of Snell's law, as POV-Ray computes it.
  const double cos_i = -Dot(direction, normal);
  const double k = 1 + eta * eta * (cos_i * cos_i - 1);
  if (k < 0) return false;
  *refracted = Normalize(direction * eta + normal * (eta * cos_i - std::sqrt(k)));
  return true;
}

}  // namespace lancer::render
