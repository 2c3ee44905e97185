// parabolic_reflector: a mirror paraboloid that collimates a small source (an LED) at its focus
// into a beam along its axis, e.g. into a light guide's entrance. The surface is open and acts
// on both sides (material: a mirror).
//
//   key              type     default  unit / range   meaning
//   focal_length     number   -        mm, > 0        focus to vertex
//   aperture_radius  number   -        mm, > 0        rim radius: the beam's radius
//   inner_radius     number   0        mm, [0, rim)   truncation around the vertex (a hole for the
//                                                     LED's base); 2 focal_length cuts at the focal
//                                                     plane, the part a forward-facing LED lights
//   segments         integer  128      [8, 100000]    sides around the axis
//   rings            integer  64       [1, 100000]    rings from the inner edge to the rim, evenly
//                                                     spaced in angle seen from the focus
//   focus            vec3     [0,0,0]  mm             where the LED goes
//   axis             vec3     [0,0,1]                 direction of the collimated beam
//   up               vec3     [0,1,0]                 orientation of the tessellation
//
// Surface: z = rho^2 / (4 f) - f along the axis from the focus (vertex at -f). Light leaving the
// focus within derived.direct_half_angle_deg of the axis passes the rim without a reflection.
// The resolved spec gives the vertex, the rim centre and the depth. Role: reflector.
//
// {"id": "reflector", "type": "parabolic_reflector", "material": "silver", "focal_length": 5,
//  "aperture_radius": 48, "inner_radius": 10, "focus": [0, 0, -130]}
#include <cmath>

#include "lightguide/generators.h"

namespace lg {

double parabolic_settings::rim_height() const {
  return aperture_radius * aperture_radius / (4.0 * focal_length) - focal_length;
}

void parabolic_settings::check() const {
  if (!(focal_length > 0.0)) throw settings_error("/focal_length", "must be > 0");
  if (!(aperture_radius > 0.0)) throw settings_error("/aperture_radius", "must be > 0");
  if (!(inner_radius >= 0.0 && inner_radius < aperture_radius))
    throw settings_error("/inner_radius", "must be in [0, aperture_radius)");
  if (segments < 8) throw settings_error("/segments", "must be at least 8");
  if (rings < 1) throw settings_error("/rings", "must be at least 1");
  check_triangle_budget("/rings", 2.0 * double(segments) * double(rings));
  if (std::abs(up.normalized().dot(axis.normalized())) > 1.0 - 1e-9)
    throw settings_error("/up", "must not be parallel to axis");
}

triangle_mesh make_parabolic_reflector(const parabolic_settings& s) {
  s.check();
  const guide_frame f = guide_frame::from(s.focus, s.axis, s.up);
  // psi: angle at the focus from the vertex direction (-z); r(psi) = 2 f / (1 + cos psi),
  // rho = 2 f tan(psi / 2).
  const double psi0 = 2.0 * std::atan(s.inner_radius / (2.0 * s.focal_length));
  const double psi1 = 2.0 * std::atan(s.aperture_radius / (2.0 * s.focal_length));
  const auto point = [&](double psi, double phi) {
    const double r = 2.0 * s.focal_length / (1.0 + std::cos(psi));
    return f.to_world(vec3(r * std::sin(psi) * std::cos(phi), r * std::sin(psi) * std::sin(phi),
                           -r * std::cos(psi)));
  };
  triangle_mesh m;
  m.roles = {"reflector"};
  const int n = s.segments;
  const bool apex = s.inner_radius == 0.0;
  // Ring k at psi_k; with no hole the first ring is the vertex itself (a fan).
  size_t first = 0;
  if (apex) m.add_vertex(point(0.0, 0.0));
  for (int k = apex ? 1 : 0; k <= s.rings; ++k) {
    const double psi = psi0 + (psi1 - psi0) * k / s.rings;
    for (int i = 0; i < n; ++i) m.add_vertex(point(psi, 2.0 * pi * i / n));
  }
  if (apex) {
    for (int i = 0; i < n; ++i) m.add_triangle(0, 1 + (i + 1) % n, 1 + i);
    first = 1;
  }
  // Normals point away from the focus (the convex side).
  const int ring_count = apex ? s.rings : s.rings + 1;
  for (int k = 0; k + 1 < ring_count; ++k)
    for (int i = 0; i < n; ++i) {
      const size_t a0 = first + size_t(k) * n + i, a1 = first + size_t(k) * n + (i + 1) % n;
      const size_t b0 = a0 + n, b1 = a1 + n;
      m.add_triangle(a0, a1, b1);
      m.add_triangle(a0, b1, b0);
    }
  return m;
}

parabolic_settings read_parabolic_settings(const spec_node& n) {
  parabolic_settings s;
  s.focal_length = n.number_in("focal_length", std::nullopt, 0.0, HUGE_VAL, true);
  s.aperture_radius = n.number_in("aperture_radius", std::nullopt, 0.0, HUGE_VAL, true);
  s.inner_radius = n.number_in("inner_radius", 0.0, 0.0, HUGE_VAL);
  s.segments = int(n.integer_in("segments", s.segments, 8, 100000));
  s.rings = int(n.integer_in("rings", s.rings, 1, 100000));
  read_placement(n, s.focus, s.axis, s.up, "focus", "axis");
  check_settings(n, s);
  return s;
}

generated_geometry create_parabolic_reflector(const spec_node& n) {
  const parabolic_settings s = read_parabolic_settings(n);
  generated_geometry g;
  generated_part part;
  part.mesh = make_parabolic_reflector(s);
  g.parts.push_back(std::move(part));
  const guide_frame f = guide_frame::from(s.focus, s.axis, s.up);
  const double h = s.rim_height();
  g.derived = {{"vertex", json_vec3(f.to_world(vec3(0, 0, -s.focal_length)))},
               {"rim_center", json_vec3(f.to_world(vec3(0, 0, h)))},
               {"depth_mm", h + s.focal_length},
               {"direct_half_angle_deg", rad_to_deg(std::atan2(s.aperture_radius, h))}};
  return g;
}

}  // namespace lg
