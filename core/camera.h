// Luminance camera: a pinhole camera whose pixels estimate the luminance (cd/m^2) seen along
// their rays. fov_deg is the full vertical field of view; pixels are square.
#pragma once

#include <string>

#include "core/math.h"

namespace lg {

struct luminance_camera {
  std::string id;
  vec3 position = vec3::Zero();
  vec3 look_at = vec3::UnitZ();
  vec3 up = vec3::UnitY();
  double fov_deg = 40.0;
  int width = 64, height = 64;

  // Direction through image point (x, y) in pixel units, x right, y down, (0, 0) the top-left.
  vec3 ray_direction(double x, double y) const {
    const vec3 f = (look_at - position).normalized();
    const vec3 r = f.cross(up).normalized();
    const vec3 u = r.cross(f);
    const double half_h = std::tan(0.5 * deg_to_rad(fov_deg));
    const double half_w = half_h * double(width) / double(height);
    const double sx = (2.0 * x / width - 1.0) * half_w;
    const double sy = (1.0 - 2.0 * y / height) * half_h;
    return (f + sx * r + sy * u).normalized();
  }
  int pixel_count() const { return width * height; }
};

}  // namespace lg
