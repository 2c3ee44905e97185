// The footprint of an eye sample carried through a specular chain by ray differentials (Igehy
// 1999, as pbrt does for texture filtering): four offset rays (one pixel step in x and y, one
// aperture radius across the lens) transferred to each hit and reflected or refracted with the
// flat facet's normal. At the vertex where density estimation starts, the spread of the offset
// points is the spatial footprint and the spread of their directions the angular one; the SPPM
// kernels start from these (DESIGN.md, "Progressive shrinking").
#pragma once

#include <array>

#include "core/camera.h"

namespace lg {

struct ray_footprint {
  std::array<camera_ray, 4> diff;  // (d origin, d direction) per offset

  // Moves the offsets along with the ray o + t d to its hit on a plane of normal n.
  void transfer(const vec3& d, double t, const vec3& n) {
    const double dn = d.dot(n);
    for (camera_ray& r : diff) {
      vec3 p = r.o + t * r.d;
      if (std::abs(dn) > 1e-12) p -= (p.dot(n) / dn) * d;
      r.o = p;
    }
  }
  // Mirror reflection at a flat facet of normal n.
  void reflect(const vec3& n) {
    for (camera_ray& r : diff) r.d -= 2.0 * r.d.dot(n) * n;
  }
  // Refraction d' = eta d + (eta c_i - c_t) n at a flat facet, n facing the arriving ray
  // (c_i = -d.n > 0); eta = n1 / n2.
  void refract(const vec3& d, const vec3& n, double eta, double cos_i, double cos_t) {
    if (cos_t <= 1e-9) return;
    for (camera_ray& r : diff) {
      const double dci = -r.d.dot(n);
      const double dct = eta * eta * cos_i * dci / cos_t;
      r.d = eta * r.d + (eta * dci - dct) * n;
    }
  }
  // Half-width of the footprint in the surface plane of normal n (mm).
  double spatial_radius(const vec3& n) const {
    double m = 0.0;
    for (const camera_ray& r : diff) m = std::max(m, (r.o - r.o.dot(n) * n).norm());
    return m;
  }
  // Half-width of the spread of directions (radians).
  double angular_radius() const {
    double m = 0.0;
    for (const camera_ray& r : diff) m = std::max(m, r.d.norm());
    return m;
  }
};

}  // namespace lg
