// Projected solid angle of a cone of directions: how much a detector's cell sees of a
// luminance meter's acceptance cone, so that flux within the cone turns into luminance
// exactly (L = flux / (area x projected solid angle)).
#pragma once

#include "core/math.h"

namespace lg {

// The integral over the directions w within half-angle alpha (radians, [0, pi/2]) of the unit
// axis v of max(0, n . w) (one_side) or |n . w| (both sides) for unit n (sr). A cone wholly on
// the side n points to gives pi sin^2(alpha) (n . v); one cut by the horizon is integrated
// (Gauss-Legendre on either side of the angle where the horizon enters the cone's rings),
// to about 1e-12.
double cone_projected_solid_angle(const vec3& n, const vec3& v, double alpha, bool both_sides = false);

}  // namespace lg
