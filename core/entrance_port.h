// An entrance port: the aperture through which light is meant to enter a guide (its entrance
// face or open end). Photons that leave the scene back out through it are booked as
// "returned" in the ledger, apart from those escaping elsewhere: light a designer loses by
// reflection and scattering back towards the source rather than through the guide's walls.
#pragma once

#include <string>

#include "core/math.h"

namespace lg {

struct entrance_port {
  std::string name;                 // e.g. the geometry id
  vec3 center = vec3::Zero();
  vec3 inward = vec3::UnitZ();      // unit normal pointing into the guide
  vec3 up = vec3::UnitY();          // the aperture's local y (rectangles)
  double half_width = 0.0, half_height = 0.0;  // mm; round ports use half_width as radius
  bool round = true;

  // True if a ray leaving from o along d (after its last interaction) crosses the aperture
  // outwards at or ahead of o. `slack` (mm) admits origins already offset just past the face.
  bool crossed_outward(const vec3& o, const vec3& d, double slack = 1e-3) const;
};

}  // namespace lg
