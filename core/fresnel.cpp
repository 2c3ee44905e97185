#include "core/fresnel.h"

#include <algorithm>
#include <cmath>

namespace lg {

double fresnel_dielectric(double cos_i, double n1, double n2, double* cos_t_out) {
  cos_i = std::clamp(cos_i, 0.0, 1.0);
  const double eta = n1 / n2;
  const double sin2_t = eta * eta * (1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) {
    if (cos_t_out) *cos_t_out = 0.0;
    return 1.0;
  }
  const double cos_t = std::sqrt(1.0 - sin2_t);
  if (cos_t_out) *cos_t_out = cos_t;
  const double rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
  const double rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
  return 0.5 * (rs * rs + rp * rp);
}

}  // namespace lg
