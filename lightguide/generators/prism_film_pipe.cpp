// prism_film_pipe: a prismatic light pipe built as its true microgeometry: one closed dielectric
// solid, a tube whose wall is a film with a smooth inner face and longitudinal prisms on the
// outer face. Light in the hollow core is returned by total internal reflection at the prism
// facets while its angle to the axis stays below theta_max, sin theta_max = (sqrt2 - 1)
// sqrt(n^2 - 1) for 90 degree prisms (27.2 degrees for PMMA, n = 1.49).
//
//   key              type     default  unit / range  meaning
//   material         material -        dielectric    the film (e.g. PMMA)
//   radius           number   -        mm, > 0       inner radius (inner face vertices on it)
//   length           number   -        mm, > 0
//   film_thickness   number   0.3      mm, > 0       inner face to the prism valleys
//   prisms           integer  -        [8, 100000]   prisms around (or pitch)
//   pitch            number   0.36     mm, > 0       valley spacing: prisms = round(2 pi r_v /
//   pitch),
//                                                    r_v = radius + film_thickness
//   apex_deg         number   90       (0, 180)      prism apex angle in the cross-section
//   length_segments  integer  1        [1, 10000]    rings along the length (facets are flat
//   anyway) origin, axis, up vec3     [0,0,0], [0,0,1], [0,1,0]  entrance centre, axis, local y
//   end_mirror       object   absent   {"material": M, "gap": 0.5 mm}: a disc of the prism apex
//                                      radius, gap beyond the far end (a second pass for the light)
//   extractor        object   absent   {"material": M, "azimuth_deg": 270, "width_deg": 20,
//                                      "gap": 0.1 mm, "start": 0, "end": length (mm),
//                                      "segments": 8}: a strip (e.g. white lambertian) along the
//                                      inside, gap inside the inner face, that sends light out
//   jacket           object   absent   {"material": M, "azimuth_deg": 90, "coverage_deg": 180,
//                                      "gap": 1 mm, "segments": 180 (per full turn)}: an outer
//                                      reflector over part of the circumference, gap outside the
//                                      prism apexes
//
// Roles of the film: inner_face, prism_facets, entrance_face (z = 0), exit_face (z = length).
// Parts: "<id>.end_mirror", "<id>.extractor", "<id>.jacket", each role "surface". Azimuths are
// measured in the section from local x towards local y.
//
// {"id": "pipe", "type": "prism_film_pipe", "material": "pmma", "radius": 50, "length": 2000,
//  "end_mirror": {"material": "silver"}}
#include <cmath>

#include "core/shapes.h"
#include "lightguide/generators.h"

namespace lg {
namespace {

// A cylindrical strip of radius r over azimuths [a0, a0 + span] (radians), z in [z0, z1]; a
// full turn closes without a seam.
triangle_mesh make_strip(const guide_frame& f, double r, double a0, double span, double z0,
                         double z1, int segments) {
  triangle_mesh m;
  const bool full = span >= 2.0 * pi - 1e-12;
  const int cols = full ? segments : segments + 1;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < cols; ++i) {
      const double a = a0 + span * i / segments;
      m.add_vertex(f.to_world(vec3(r * std::cos(a), r * std::sin(a), j ? z1 : z0)));
    }
  for (int i = 0; i < segments; ++i) {
    const int a = i, b = (i + 1) % cols;
    m.add_triangle(a, b, cols + b);
    m.add_triangle(a, cols + b, cols + a);
  }
  return m;
}

}  // namespace

int prism_pipe_settings::prism_count() const {
  if (prisms > 0) return prisms;
  return std::max(8, int(std::lround(2.0 * pi * valley_radius() / pitch)));
}

double prism_pipe_settings::apex_radius() const {
  const double half = pi / prism_count(), rv = valley_radius();
  return rv * std::cos(half) + rv * std::sin(half) / std::tan(0.5 * deg_to_rad(apex_deg));
}

double prism_pipe_section_area(const prism_pipe_settings& s) {
  const int p = s.prism_count();
  const double d = 2.0 * pi / p, rv = s.valley_radius();
  const double ring = 0.5 * (rv * rv - s.radius * s.radius) * std::sin(d);
  const double tooth =
      0.5 * (2.0 * rv * std::sin(0.5 * d)) * (s.apex_radius() - rv * std::cos(0.5 * d));
  return p * (ring + tooth);
}

void prism_pipe_settings::check() const {
  if (!(radius > 0.0)) throw settings_error("/radius", "must be > 0");
  if (!(length > 0.0)) throw settings_error("/length", "must be > 0");
  if (!(film_thickness > 0.0)) throw settings_error("/film_thickness", "must be > 0");
  if (!(apex_deg > 0.0 && apex_deg < 180.0))
    throw settings_error("/apex_deg", "must be in (0, 180)");
  if (prism_count() < 8)
    throw settings_error(prisms > 0 ? "/prisms" : "/pitch", "fewer than 8 prisms");
  if (length_segments < 1) throw settings_error("/length_segments", "must be at least 1");
  if (end_mirror && !(end_mirror->gap > 0.0))
    throw settings_error("/end_mirror/gap", "must be > 0");
  if (extractor) {
    const extractor_t& e = *extractor;
    if (!(e.gap > 0.0 && e.gap < radius))
      throw settings_error("/extractor/gap", "must be in (0, radius)");
    if (!(e.width_deg > 0.0 && e.width_deg <= 360.0))
      throw settings_error("/extractor/width_deg", "must be in (0, 360]");
    if (!(e.start >= 0.0 && e.start < length))
      throw settings_error("/extractor/start", "must be in [0, length)");
    const double end = e.end < 0.0 ? length : e.end;
    if (!(end > e.start && end <= length))
      throw settings_error("/extractor/end", "must be in (start, length]");
    if (e.segments < 1) throw settings_error("/extractor/segments", "must be at least 1");
  }
  if (jacket) {
    if (!(jacket->gap > 0.0)) throw settings_error("/jacket/gap", "must be > 0");
    if (!(jacket->coverage_deg > 0.0 && jacket->coverage_deg <= 360.0))
      throw settings_error("/jacket/coverage_deg", "must be in (0, 360]");
    if (jacket->segments < 3) throw settings_error("/jacket/segments", "must be at least 3");
  }
}

std::vector<generated_part> make_prism_pipe(const prism_pipe_settings& s) {
  s.check();
  const guide_frame f = guide_frame::from(s.origin, s.axis, s.up);
  const int p = s.prism_count(), rings = s.length_segments + 1;
  const double d = 2.0 * pi / p, rv = s.valley_radius(), ra = s.apex_radius();

  // Film solid. Ring j holds inner vertices I_i, valleys V_i, apexes A_i (3p vertices).
  triangle_mesh film;
  film.roles = {"inner_face", "prism_facets", "entrance_face", "exit_face"};
  for (int j = 0; j < rings; ++j) {
    const double z = s.length * j / s.length_segments;
    for (int i = 0; i < p; ++i)
      film.add_vertex(f.to_world(vec3(s.radius * std::cos(i * d), s.radius * std::sin(i * d), z)));
    for (int i = 0; i < p; ++i)
      film.add_vertex(f.to_world(vec3(rv * std::cos(i * d), rv * std::sin(i * d), z)));
    for (int i = 0; i < p; ++i)
      film.add_vertex(
          f.to_world(vec3(ra * std::cos((i + 0.5) * d), ra * std::sin((i + 0.5) * d), z)));
  }
  const auto I = [&](int j, int i) { return size_t(j) * 3 * p + (i % p); };
  const auto V = [&](int j, int i) { return size_t(j) * 3 * p + p + (i % p); };
  const auto A = [&](int j, int i) { return size_t(j) * 3 * p + 2 * p + (i % p); };
  // A long quad a -> b (counter-clockwise in the section) between rings j and j+1, normal
  // pointing to the right of a -> b, i.e. radially out when outward is true.
  const auto side = [&](size_t a0, size_t b0, size_t a1, size_t b1, uint16_t role, bool outward) {
    if (outward) {
      film.add_triangle(a0, b0, b1, role);
      film.add_triangle(a0, b1, a1, role);
    } else {
      film.add_triangle(a0, b1, b0, role);
      film.add_triangle(a0, a1, b1, role);
    }
  };
  for (int j = 0; j + 1 < rings; ++j)
    for (int i = 0; i < p; ++i) {
      side(I(j, i), I(j, i + 1), I(j + 1, i), I(j + 1, i + 1), 0, false);  // faces the core
      side(V(j, i), A(j, i), V(j + 1, i), A(j + 1, i), 1, true);
      side(A(j, i), V(j, i + 1), A(j + 1, i), V(j + 1, i + 1), 1, true);
    }
  // End faces: the annulus as quads I_i V_i V_i+1 I_i+1 plus the prism teeth V_i A_i V_i+1.
  for (int e = 0; e < 2; ++e) {
    const int j = e ? rings - 1 : 0;
    const uint16_t role = e ? 3 : 2;
    const auto tri = [&](size_t a, size_t b, size_t c) {
      if (e)
        film.add_triangle(a, b, c, role);  // exit: normal +z
      else
        film.add_triangle(a, c, b, role);  // entrance: normal -z
    };
    for (int i = 0; i < p; ++i) {
      tri(I(j, i), V(j, i), V(j, i + 1));
      tri(I(j, i), V(j, i + 1), I(j, i + 1));
      tri(V(j, i), A(j, i), V(j, i + 1));
    }
  }
  std::vector<generated_part> parts;
  parts.push_back({"", std::move(film), true, material_source::entry(), {}});

  // Optional surfaces, each with the material given in its own object.
  if (s.end_mirror) {
    triangle_mesh disc = make_disc(f.to_world(vec3(0, 0, s.length + s.end_mirror->gap)), -f.z, ra,
                                   std::min(p, 1024));
    parts.push_back({"end_mirror",
                     std::move(disc),
                     false,
                     material_source::at({"end_mirror"}, "material"),
                     {}});
  }
  if (s.extractor) {
    const auto& e = *s.extractor;
    const double span = deg_to_rad(e.width_deg);
    triangle_mesh strip = make_strip(f, s.radius - e.gap, deg_to_rad(e.azimuth_deg) - 0.5 * span,
                                     span, e.start, e.end < 0.0 ? s.length : e.end, e.segments);
    parts.push_back(
        {"extractor", std::move(strip), false, material_source::at({"extractor"}, "material"), {}});
  }
  if (s.jacket) {
    const auto& jk = *s.jacket;
    const double span = deg_to_rad(jk.coverage_deg);
    const int segments = std::max(1, int(std::ceil(jk.segments * jk.coverage_deg / 360.0 - 1e-9)));
    triangle_mesh strip = make_strip(f, ra + jk.gap, deg_to_rad(jk.azimuth_deg) - 0.5 * span, span,
                                     0.0, s.length, segments);
    parts.push_back(
        {"jacket", std::move(strip), false, material_source::at({"jacket"}, "material"), {}});
  }
  return parts;
}

prism_pipe_settings read_prism_pipe_settings(const spec_node& n) {
  prism_pipe_settings s;
  s.radius = n.number_in("radius", std::nullopt, 0.0, HUGE_VAL, true);
  s.length = n.number_in("length", std::nullopt, 0.0, HUGE_VAL, true);
  s.film_thickness = n.number_in("film_thickness", s.film_thickness, 0.0, HUGE_VAL, true);
  if (n.has("prisms") && n.has("pitch")) n.fail_key("pitch", "give prisms or pitch, not both");
  if (n.has("prisms"))
    s.prisms = int(n.integer_in("prisms", std::nullopt, 8, 100000));
  else
    s.pitch = n.number_in("pitch", s.pitch, 0.0, HUGE_VAL, true);
  s.apex_deg = n.number_in("apex_deg", s.apex_deg, 0.0, 180.0, true, true);
  s.length_segments = int(n.integer_in("length_segments", s.length_segments, 1, 10000));
  read_placement(n, s.origin, s.axis, s.up);
  if (n.has("end_mirror")) {
    const spec_node e = n.child("end_mirror");
    e.require_object();
    s.end_mirror = prism_pipe_settings::end_mirror_t{};
    s.end_mirror->gap = e.number_in("gap", s.end_mirror->gap, 0.0, HUGE_VAL, true);
  }
  if (n.has("extractor")) {
    const spec_node e = n.child("extractor");
    e.require_object();
    prism_pipe_settings::extractor_t x;
    x.azimuth_deg = e.number_in("azimuth_deg", x.azimuth_deg, -360.0, 360.0);
    x.width_deg = e.number_in("width_deg", x.width_deg, 0.0, 360.0, true);
    x.gap = e.number_in("gap", x.gap, 0.0, HUGE_VAL, true);
    x.start = e.number_in("start", x.start, 0.0, HUGE_VAL);
    x.end = e.number_in("end", s.length, 0.0, HUGE_VAL, true);
    x.segments = int(e.integer_in("segments", x.segments, 1, 100000));
    s.extractor = x;
  }
  if (n.has("jacket")) {
    const spec_node e = n.child("jacket");
    e.require_object();
    prism_pipe_settings::jacket_t j;
    j.azimuth_deg = e.number_in("azimuth_deg", j.azimuth_deg, -360.0, 360.0);
    j.coverage_deg = e.number_in("coverage_deg", j.coverage_deg, 0.0, 360.0, true);
    j.gap = e.number_in("gap", j.gap, 0.0, HUGE_VAL, true);
    j.segments = int(e.integer_in("segments", j.segments, 3, 100000));
    s.jacket = j;
  }
  check_settings(n, s);
  return s;
}

generated_geometry create_prism_film_pipe(const spec_node& n) {
  const prism_pipe_settings s = read_prism_pipe_settings(n);
  generated_geometry g;
  g.parts = make_prism_pipe(s);
  const guide_frame f = guide_frame::from(s.origin, s.axis, s.up);
  g.entrances.push_back(f.round_port(s.apex_radius()));  // the open core and the film's face
  g.derived = {{"prisms", s.prism_count()},
               {"valley_radius_mm", s.valley_radius()},
               {"apex_radius_mm", s.apex_radius()},
               {"section_area_mm2", prism_pipe_section_area(s)},
               {"exit_center", json_vec3(f.to_world(vec3(0, 0, s.length)))},
               {"exit_axis", json_vec3(f.z)}};
  return g;
}

}  // namespace lg
