// hollow_mirror_tube: a mirror pipe (daylight pipe, sun pipe) of circular or rectangular section
// swept along straight runs and circular bends. The wall is a surface (both sides act), not a
// solid: its material is a mirror (optionally partly diffuse), lambertian or absorber.
//
//   key            type     default   unit / range   meaning
//   radius         number   -         mm, > 0        circular section (or width + height)
//   width, height  number   -         mm, > 0        rectangular section along local x, y
//   length         number   -         mm, > 0        one straight run (or path)
//   path           array    -                        steps: {"straight": mm} or
//                                                    {"bend": {"radius": mm (centre line),
//                                                     "angle_deg": (0, 360), "direction_deg": 0}}
//   segments       integer  256       [3, 100000]    sides of a circular section; vertices on the
//                                                    circle (the polygon is inscribed)
//   bend_step_deg  number   2         (0, 45]        largest angle between rings along a bend
//   end_caps       object   open      {"entrance": CAP, "exit": CAP}; CAP is "open" (no faces),
//                                                    "mirror" (the wall material) or "absorber"
//   origin         vec3     [0,0,0]   mm             centre of the entrance
//   axis           vec3     [0,0,1]                  direction of the first run
//   up             vec3     [0,1,0]                  local y of the section; local x = up x axis
//
// A bend turns towards cos(direction_deg) x + sin(direction_deg) y of the section where the bend
// starts; the section is carried along without twist. Roles: inner_wall, and entrance_cap /
// exit_cap for capped ends (override a cap with role_materials, e.g. {"exit_cap": "diffuser"}).
// An open end has no faces: put a detector there. The entrance is the plane through origin
// normal to axis; the exit frame is written to the resolved spec (derived.exit_center,
// exit_axis, exit_up) and printed by `lightguide mesh`.
//
// {"id": "pipe", "type": "hollow_mirror_tube", "material": "silver", "radius": 150,
//  "path": [{"straight": 1000}, {"bend": {"radius": 400, "angle_deg": 90}}, {"straight": 800}]}
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lightguide/generators.h"

namespace lg {
namespace {

// Ring frames along the path, start to end.
std::vector<guide_frame> stations(const hollow_tube_settings& s) {
  std::vector<guide_frame> out{guide_frame::from(s.origin, s.axis, s.up)};
  for (const tube_path_step& step : s.path) {
    const guide_frame f = out.back();
    if (step.straight > 0.0) {
      guide_frame g = f;
      g.origin += f.z * step.straight;
      out.push_back(g);
      continue;
    }
    // Rotation about the bend's centre of curvature; frames are carried along (no twist).
    const double phi = deg_to_rad(step.bend_direction_deg);
    const vec3 towards = f.x * std::cos(phi) + f.y * std::sin(phi);
    const vec3 centre = f.origin + step.bend_radius * towards;
    const vec3 normal = f.z.cross(towards);
    const int rings = std::max(1, int(std::ceil(step.bend_angle_deg / s.bend_step_deg - 1e-9)));
    for (int i = 1; i <= rings; ++i) {
      const Eigen::AngleAxisd rot(deg_to_rad(step.bend_angle_deg) * i / rings, normal);
      guide_frame g;
      g.origin = centre + rot * (f.origin - centre);
      g.x = rot * f.x;
      g.y = rot * f.y;
      g.z = rot * f.z;
      out.push_back(g);
    }
  }
  return out;
}

// Section outline in the local (x, y) plane, counter-clockwise seen from +z.
std::vector<Eigen::Vector2d> outline(const hollow_tube_settings& s) {
  std::vector<Eigen::Vector2d> p;
  if (s.rectangular) {
    const double w = 0.5 * s.width, h = 0.5 * s.height;
    p = {{-w, -h}, {w, -h}, {w, h}, {-w, h}};
  } else {
    for (int i = 0; i < s.segments; ++i) {
      const double a = 2.0 * pi * i / s.segments;
      p.emplace_back(s.radius * std::cos(a), s.radius * std::sin(a));
    }
  }
  return p;
}

std::string mm_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

end_cap parse_cap(const spec_node& caps, const std::string& key) {
  const std::string v = caps.string(key, "open");
  if (v == "open") return end_cap::open;
  if (v == "mirror") return end_cap::mirror;
  if (v == "absorber") return end_cap::absorber;
  caps.fail_key(key, "must be open, mirror or absorber, got '" + v + "'");
}

}  // namespace

void hollow_tube_settings::check() const {
  if (rectangular ? !(width > 0.0 && height > 0.0) : !(radius > 0.0))
    throw settings_error(rectangular ? "/width" : "/radius",
                         "the section must have a positive size");
  if (path.empty()) throw settings_error("/path", "must not be empty");
  if (!rectangular && segments < 3) throw settings_error("/segments", "must be at least 3");
  if (!(bend_step_deg > 0.0 && bend_step_deg <= 45.0))
    throw settings_error("/bend_step_deg", "must be in (0, 45]");
  if (std::abs(up.normalized().dot(axis.normalized())) > 1.0 - 1e-9)
    throw settings_error("/up", "must not be parallel to axis");
  // Rings: one per straight step, bend angle / bend step per bend; 2 triangles per side each.
  const auto rings = [&](double step) {
    double n = 0.0;
    for (const tube_path_step& st : path)
      n += st.straight > 0.0 ? 1.0 : std::ceil(st.bend_angle_deg / step);
    return n;
  };
  const double sides = rectangular ? 4 : segments;
  // Blame the bend step when the default step (2 degrees) would have fitted the budget.
  const bool step_to_blame =
      rectangular || rings(std::max(bend_step_deg, 2.0)) * 2.0 * sides <= max_generated_triangles;
  check_triangle_budget(step_to_blame ? "/bend_step_deg" : "/segments",
                        rings(bend_step_deg) * 2.0 * sides);
  for (size_t i = 0; i < path.size(); ++i) {
    const tube_path_step& st = path[i];
    const std::string at = "/path/" + std::to_string(i);
    if (st.straight > 0.0) continue;
    if (!(st.bend_angle_deg > 0.0 && st.bend_angle_deg < 360.0))
      throw settings_error(at + "/bend/angle_deg", "must be in (0, 360)");
    // The inner side of the bend must stay on this side of the centre of curvature.
    const double phi = deg_to_rad(st.bend_direction_deg);
    const double reach =
        rectangular ? 0.5 * width * std::abs(std::cos(phi)) + 0.5 * height * std::abs(std::sin(phi))
                    : radius;
    if (!(st.bend_radius > reach))
      throw settings_error(at + "/bend/radius",
                           "must exceed the section's half-extent towards the bend (" +
                               mm_text(reach) + " mm), got " + mm_text(st.bend_radius));
  }
}

guide_frame tube_exit_frame(const hollow_tube_settings& s) {
  return stations(s).back();
}

double tube_path_length(const hollow_tube_settings& s) {
  double l = 0.0;
  for (const auto& st : s.path)
    l += st.straight > 0.0 ? st.straight : st.bend_radius * deg_to_rad(st.bend_angle_deg);
  return l;
}

triangle_mesh make_hollow_tube(const hollow_tube_settings& s) {
  s.check();
  const std::vector<guide_frame> rings = stations(s);
  const std::vector<Eigen::Vector2d> ring = outline(s);
  const size_t m = ring.size();
  triangle_mesh mesh;
  mesh.roles = {"inner_wall"};
  for (const guide_frame& f : rings)
    for (const auto& p : ring) mesh.add_vertex(f.origin + f.x * p.x() + f.y * p.y());
  // Wall: quads between consecutive rings, wound so normals point out of the tube.
  for (size_t j = 0; j + 1 < rings.size(); ++j)
    for (size_t i = 0; i < m; ++i) {
      const size_t a0 = j * m + i, a1 = j * m + (i + 1) % m, b0 = a0 + m, b1 = a1 + m;
      mesh.add_triangle(a0, a1, b1, 0);
      mesh.add_triangle(a0, b1, b0, 0);
    }
  // Caps: fans around the end centres, normals pointing away from the tube.
  const auto cap = [&](end_cap c, const guide_frame& f, size_t first, const char* role,
                       bool outward_is_z) {
    if (c == end_cap::open) return;
    const uint16_t r = mesh.role_index(role);
    const size_t centre = mesh.add_vertex(f.origin);
    for (size_t i = 0; i < m; ++i) {
      const size_t a = first + i, b = first + (i + 1) % m;
      if (outward_is_z)
        mesh.add_triangle(centre, a, b, r);
      else
        mesh.add_triangle(centre, b, a, r);
    }
  };
  cap(s.entrance_cap, rings.front(), 0, "entrance_cap", false);
  cap(s.exit_cap, rings.back(), (rings.size() - 1) * m, "exit_cap", true);
  return mesh;
}

hollow_tube_settings read_hollow_tube_settings(const spec_node& n) {
  hollow_tube_settings s;
  const bool circle = n.has("radius"), rect = n.has("width") || n.has("height");
  if (circle == rect)
    n.fail("give either radius (circular section) or width and height (rectangular)");
  if (circle) {
    s.radius = n.number_in("radius", std::nullopt, 0.0, HUGE_VAL, true);
    s.segments = int(n.integer_in("segments", s.segments, 3, 100000));
  } else {
    s.rectangular = true;
    s.width = n.number_in("width", std::nullopt, 0.0, HUGE_VAL, true);
    s.height = n.number_in("height", std::nullopt, 0.0, HUGE_VAL, true);
  }
  if (n.has("length") == n.has("path")) n.fail("give either length (one straight run) or path");
  if (n.has("length")) {
    s.path.push_back({n.number_in("length", std::nullopt, 0.0, HUGE_VAL, true)});
  } else {
    const spec_node path = n.child("path");
    if (!path.is_array() || path.size() == 0) path.fail("must be a non-empty array of steps");
    for (size_t i = 0; i < path.size(); ++i) {
      const spec_node e = path.element(i);
      e.require_object();
      if (e.has("straight") == e.has("bend"))
        e.fail(
            R"(a step is either {"straight": mm} or {"bend": {"radius": mm, "angle_deg": deg}})");
      tube_path_step st;
      if (e.has("straight")) {
        st.straight = e.number_in("straight", std::nullopt, 0.0, HUGE_VAL, true);
      } else {
        const spec_node b = e.child("bend");
        b.require_object();
        st.bend_radius = b.number_in("radius", std::nullopt, 0.0, HUGE_VAL, true);
        st.bend_angle_deg = b.number_in("angle_deg", std::nullopt, 0.0, 360.0, true, true);
        st.bend_direction_deg = b.number_in("direction_deg", 0.0, -360.0, 360.0);
      }
      s.path.push_back(st);
    }
  }
  s.bend_step_deg = n.number_in("bend_step_deg", s.bend_step_deg, 0.0, 45.0, true);
  if (n.has("end_caps")) {
    const spec_node caps = n.child("end_caps");
    caps.require_object();
    s.entrance_cap = parse_cap(caps, "entrance");
    s.exit_cap = parse_cap(caps, "exit");
  } else {
    n.record("end_caps", {{"entrance", "open"}, {"exit", "open"}});
  }
  read_placement(n, s.origin, s.axis, s.up);
  check_settings(n, s);
  return s;
}

generated_geometry create_hollow_mirror_tube(const spec_node& n) {
  const hollow_tube_settings s = read_hollow_tube_settings(n);
  const auto source = [](end_cap c) {
    return c == end_cap::absorber ? material_source::absorber() : material_source::entry();
  };
  generated_geometry g;
  generated_part wall;
  wall.mesh = make_hollow_tube(s);
  wall.role_defaults = {{"entrance_cap", source(s.entrance_cap)}, {"exit_cap", source(s.exit_cap)}};
  g.parts.push_back(std::move(wall));
  const guide_frame in = guide_frame::from(s.origin, s.axis, s.up), out = tube_exit_frame(s);
  g.entrances.push_back(s.rectangular ? in.rect_port(s.width, s.height) : in.round_port(s.radius));
  g.derived = {{"entrance_center", json_vec3(in.origin)},
               {"entrance_axis", json_vec3(in.z)},
               {"exit_center", json_vec3(out.origin)},
               {"exit_axis", json_vec3(out.z)},
               {"exit_up", json_vec3(out.y)},
               {"path_length_mm", tube_path_length(s)}};
  return g;
}

}  // namespace lg
