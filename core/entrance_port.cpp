#include "core/entrance_port.h"

namespace lg {

bool entrance_port::crossed_outward(const vec3& o, const vec3& d, double slack) const {
  const double cos_d = d.dot(inward);
  if (cos_d >= 0.0) return false;  // heading into the guide, or along the aperture
  const double t = (center - o).dot(inward) / cos_d;
  if (t < -slack) return false;  // the aperture lies behind the photon
  const vec3 q = o + t * d - center;
  const frame f(inward, up);
  const double u = q.dot(f.s), v = q.dot(f.t);
  if (round) return u * u + v * v <= half_width * half_width * (1.0 + 1e-9);
  return std::abs(u) <= half_width * (1.0 + 1e-9) && std::abs(v) <= half_height * (1.0 + 1e-9);
}

}  // namespace lg
