// Warping functions from the unit square to directions and areas. Each returns a value whose
// density is given by the matching *_pdf function; tests check them with chi-square.
#pragma once

#include "core/math.h"

namespace lg {

// Cosine-weighted hemisphere around +z; pdf = cos(theta)/pi.
vec3 sample_cosine_hemisphere(double u1, double u2);
// Uniform sphere; pdf = 1/(4 pi).
vec3 sample_uniform_sphere(double u1, double u2);
// Uniform within a cone of half-angle theta_max around +z; pdf = 1/(2 pi (1 - cos theta_max)).
vec3 sample_uniform_cone(double u1, double u2, double cos_theta_max);
// Uniform point on the unit disc (concentric map); returns (x, y).
Eigen::Vector2d sample_uniform_disc(double u1, double u2);

}  // namespace lg
