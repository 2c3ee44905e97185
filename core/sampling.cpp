#include "core/sampling.h"

namespace lg {

Eigen::Vector2d sample_uniform_disc(double u1, double u2) {
  // Shirley-Chiu concentric mapping: keeps strata compact and has no singularity at the centre.
  const double a = 2.0 * u1 - 1.0, b = 2.0 * u2 - 1.0;
  if (a == 0.0 && b == 0.0) return {0.0, 0.0};
  double r, phi;
  if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = (pi / 4.0) * (b / a);
  } else {
    r = b;
    phi = (pi / 2.0) - (pi / 4.0) * (a / b);
  }
  return {r * std::cos(phi), r * std::sin(phi)};
}

vec3 sample_cosine_hemisphere(double u1, double u2) {
  const Eigen::Vector2d d = sample_uniform_disc(u1, u2);
  return {d.x(), d.y(), safe_sqrt(1.0 - d.squaredNorm())};
}

vec3 sample_uniform_sphere(double u1, double u2) {
  const double z = 1.0 - 2.0 * u1;
  const double r = safe_sqrt(1.0 - z * z);
  const double phi = 2.0 * pi * u2;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

vec3 sample_uniform_cone(double u1, double u2, double cos_theta_max) {
  const double z = 1.0 - u1 * (1.0 - cos_theta_max);
  const double r = safe_sqrt(1.0 - z * z);
  const double phi = 2.0 * pi * u2;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace lg
