#include "core/material.h"

#include "core/sampling.h"

namespace lg {

vec3 refract_direction(const vec3& dir, const vec3& n, double eta, double cos_i, double cos_t) {
  // n faces the arriving side, so dir.dot(n) = -cos_i.
  return (eta * dir + (eta * cos_i - cos_t) * n).normalized();
}

vec3 sample_lambertian_direction(const vec3& n, pcg32& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform();
  return frame(n).to_world(sample_cosine_hemisphere(u1, u2)).normalized();
}

}  // namespace lg
