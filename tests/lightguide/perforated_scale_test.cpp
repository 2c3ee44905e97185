// The perforated bar at scale, cheaply: the directly built bar (the path the 10,000-hole example
// takes, examples/scale/perforated_10k_holes.json) equals the CGAL boolean's solid surface by
// surface, and a 500-hole panel loaded through the spec is a closed manifold with every hole,
// the triangle count its construction gives, and a scene Embree accepts.
#include <gtest/gtest.h>

#include <map>
#include <numeric>

#include "lightguide/design.h"
#include "lightguide/generators.h"
#include "lightguide/mesh_cgal.h"

namespace lg {
namespace {

struct role_measure {
  size_t faces = 0;
  double area = 0.0;
};

std::map<std::string, role_measure> measure_roles(const triangle_mesh& m) {
  std::map<std::string, role_measure> out;
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    role_measure& r = out[m.roles[m.face_role[f]]];
    ++r.faces;
    r.area +=
        0.5 *
        (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]).norm();
  }
  return out;
}

// Connected groups of faces with a role (through shared vertices).
size_t role_components(const triangle_mesh& m, const std::string& role) {
  std::vector<size_t> parent(m.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<size_t> used;
  for (size_t f = 0; f < m.triangles.size(); ++f)
    if (m.roles[m.face_role[f]] == role) {
      const auto& t = m.triangles[f];
      parent[find(t[1])] = find(t[0]);
      parent[find(t[2])] = find(t[0]);
      used.push_back(t[0]);
    }
  std::vector<size_t> roots;
  for (size_t v : used) roots.push_back(find(v));
  std::sort(roots.begin(), roots.end());
  return size_t(std::unique(roots.begin(), roots.end()) - roots.begin());
}

void expect_same_solid(const perforated_guide_settings& s, const char* what) {
  const triangle_mesh direct = make_perforated_guide(s)[0].mesh;
  const triangle_mesh boolean = drill_by_boolean(s);
  EXPECT_FALSE(check_closed(direct)) << what << ": " << *check_closed(direct);
  const cgal_mesh_report rep = cgal_inspect(direct);
  EXPECT_TRUE(rep.manifold && rep.closed && !rep.self_intersects) << what;
  EXPECT_EQ(direct.roles, boolean.roles) << what;
  EXPECT_NEAR(signed_volume(direct), signed_volume(boolean), 1e-9 * signed_volume(boolean)) << what;
  const auto a = measure_roles(direct), b = measure_roles(boolean);
  for (const auto& [role, m] : b) {
    ASSERT_TRUE(a.count(role)) << what << ": " << role;
    EXPECT_NEAR(a.at(role).area, m.area, 1e-9 * m.area) << what << ": " << role;
  }
}

TEST(perforated_scale, direct_bar_equals_the_boolean_surface_by_surface) {
  perforated_guide_settings s;
  s.width = 12;
  s.thickness = 5;
  s.length = 60;
  s.hole_segments = 12;
  s.rows = 3;
  s.row_pitch = 3.5;
  s.offset = 0.4;
  for (double z : hole_positions("linear", 6, 0, 5, 55, 3.0)) s.holes.push_back({z, 2.0, 1.5});
  s.holes[2].diameter = 3.0;  // a wider column: the cuts sit between the rims, not the centres
  expect_same_solid(s, "blind, back face");
  s.through = true;
  s.face = "left";
  s.width = 5;
  s.thickness = 12;
  expect_same_solid(s, "through, left face");
}

TEST(perforated_scale, rows_must_fit_and_not_overlap) {
  perforated_guide_settings s;
  s.width = 12;
  s.length = 50;
  s.holes = {{25, 2, 1}};
  s.rows = 3;
  s.row_pitch = 2.005;  // rims 0.005 mm apart: less than the 0.01 mm wall
  try {
    s.check();
    FAIL();
  } catch (const settings_error& e) {
    EXPECT_EQ(e.key, "/holes/row_pitch") << e.what();
  }
  s.row_pitch = 4.0;  // the outer rows reach 4 + 1 = 5 mm of the 6 mm half-width: fits
  EXPECT_NO_THROW(s.check());
  s.offset = 1.0;  // now 6 mm: no wall left
  EXPECT_THROW(s.check(), settings_error);
}

TEST(perforated_scale, a_500_hole_panel_through_the_spec_is_closed_with_every_hole) {
  constexpr int rows = 10, columns = 50, seg = 16;
  const json spec = {{"name", "panel"},
                     {"materials", {{"pmma", {{"type", "dielectric"}, {"ior", 1.49}}}}},
                     {"geometry",
                      {{{"id", "panel"},
                        {"type", "perforated_solid_guide"},
                        {"material", "pmma"},
                        {"width", 40},
                        {"thickness", 3},
                        {"length", 100},
                        {"holes",
                         {{"diameter", 0.8},
                          {"depth", 1},
                          {"segments", seg},
                          {"rows", rows},
                          {"row_pitch", 3.5},
                          {"distribution", "linear"},
                          {"count", columns},
                          {"start", 5},
                          {"end", 95}}}}}},
                     {"sources",
                      {{{"type", "lambertian_disc"},
                        {"flux_lm", 1},
                        {"center", {0, 0, -0.2}},
                        {"normal", {0, 0, 1}},
                        {"radius", 1}}}},
                     {"solver", {{"method", "forward"}, {"photons", 1000}}}};
  const design d = load_design_from_text(spec.dump(), "panel.json", ".");
  const triangle_mesh& m = d.scn->objects().at(0).mesh;
  EXPECT_FALSE(check_closed(m));
  const cgal_mesh_report rep = cgal_inspect(m);
  EXPECT_TRUE(rep.manifold && rep.closed && !rep.self_intersects);
  EXPECT_EQ(d.resolved["geometry"][0]["derived"]["hole_count"], rows * columns);
  EXPECT_EQ(role_components(m, "hole_bottoms"), size_t(rows * columns));
  EXPECT_EQ(role_components(m, "hole_walls"), size_t(rows * columns));
  // Per column slab: 2 side quads, the opposite face quad, the drilled face (a rectangle minus
  // `rows` polygons: vertices + 2 holes - 2 triangles), walls 2 seg and bottoms seg per hole;
  // plus the two end quads.
  const size_t per_column = 4 + 2 + (4 + rows * seg + 2 * rows - 2) + rows * 3 * seg;
  EXPECT_EQ(m.triangles.size(), 4 + columns * per_column);
  EXPECT_EQ(d.scn->triangle_count(), m.triangles.size());
}

}  // namespace
}  // namespace lg
