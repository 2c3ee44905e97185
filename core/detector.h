// Irradiance detectors: a rectangle divided into nx x ny cells that counts the photons arriving
// at its front side (the side its normal points to). Absorbing detectors stop photons (and
// absorb those arriving from the back); virtual ones count and let every photon pass.
#pragma once

#include <string>

#include "core/math.h"

namespace lg {

struct irradiance_plane {
  std::string id;
  vec3 center = vec3::Zero();
  vec3 normal = vec3::UnitZ();
  vec3 up = vec3::UnitY();
  double width = 1.0, height = 1.0;  // mm
  int nx = 1, ny = 1;
  bool absorbing = true;

  // Local frame: x along "right" (up x normal), y along up, both through the centre.
  vec3 right_axis() const { return frame(normal.normalized(), up).s; }
  vec3 up_axis() const { return frame(normal.normalized(), up).t; }
  double cell_area_mm2() const { return (width / nx) * (height / ny); }
  int cell_count() const { return nx * ny; }
  // Cell centre in the detector's own frame (mm).
  double cell_x(int ix) const { return -0.5 * width + (ix + 0.5) * width / nx; }
  double cell_y(int iy) const { return -0.5 * height + (iy + 0.5) * height / ny; }
  std::string to_string() const;
};

}  // namespace lg
