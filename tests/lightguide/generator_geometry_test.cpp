// Generated geometry: solids closed and free of self-intersections, volumes and areas against
// analytic values (exact for the polygons built, within the tessellation error of the smooth
// shapes), face counts per surface role, frames and hole positions as specified.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numeric>

#include "lightguide/generators.h"
#include "lightguide/mesh_cgal.h"

namespace lg {
namespace {

std::map<std::string, size_t> faces_per_role(const triangle_mesh& m) {
  std::map<std::string, size_t> n;
  for (const auto& r : m.roles) n[r] = 0;
  for (uint16_t r : m.face_role) ++n[m.roles[r]];
  return n;
}

double polygon_area(int n, double r) {
  return 0.5 * n * r * r * std::sin(2.0 * pi / n);
}
double polygon_perimeter(int n, double r) {
  return 2.0 * n * r * std::sin(pi / n);
}

void expect_valid_solid(const triangle_mesh& m, const char* what) {
  const auto closed = check_closed(m);
  EXPECT_FALSE(closed) << what << ": " << *closed;
  const cgal_mesh_report rep = cgal_inspect(m);
  EXPECT_TRUE(rep.manifold) << what;
  EXPECT_TRUE(rep.closed) << what;
  EXPECT_FALSE(rep.self_intersects) << what;
  // CGAL and the core agree on volume and area.
  EXPECT_NEAR(std::abs(rep.volume), std::abs(signed_volume(m)), 1e-9 * std::abs(rep.volume))
      << what;
  EXPECT_NEAR(rep.area, surface_area(m), 1e-9 * rep.area) << what;
}

// ---- hollow_mirror_tube ----------------------------------------------------------------------

TEST(hollow_tube_geometry, capped_straight_tube_is_a_closed_prism_with_exact_volume) {
  hollow_tube_settings s;
  s.radius = 20;
  s.path = {{300}};
  s.segments = 96;
  s.entrance_cap = s.exit_cap = end_cap::mirror;
  const triangle_mesh m = make_hollow_tube(s);
  expect_valid_solid(m, "capped tube");
  EXPECT_NEAR(signed_volume(m), polygon_area(96, 20) * 300, 1e-9 * signed_volume(m));  // outward
  const double area = polygon_perimeter(96, 20) * 300 + 2 * polygon_area(96, 20);
  EXPECT_NEAR(surface_area(m), area, 1e-9 * area);
  const auto roles = faces_per_role(m);
  EXPECT_EQ(roles.at("inner_wall"), 2u * 96);
  EXPECT_EQ(roles.at("entrance_cap"), 96u);
  EXPECT_EQ(roles.at("exit_cap"), 96u);
  // Against the circle the tessellation loses 2 pi^2 / (3 N^2) of the volume, to first order.
  const double circle = pi * 400 * 300, err = 2.0 * pi * pi / (3.0 * 96 * 96);
  EXPECT_NEAR(signed_volume(m) / circle, 1.0 - err, 0.1 * err);
}

TEST(hollow_tube_geometry, open_ends_have_no_faces_and_roles) {
  hollow_tube_settings s;
  s.rectangular = true;
  s.width = 30;
  s.height = 10;
  s.path = {{100}};
  const triangle_mesh m = make_hollow_tube(s);
  EXPECT_EQ(m.roles, std::vector<std::string>{"inner_wall"});
  EXPECT_EQ(m.triangles.size(), 8u);
  EXPECT_NEAR(surface_area(m), 2 * (30 + 10) * 100, 1e-9);
  EXPECT_FALSE(cgal_inspect(m).self_intersects);
}

TEST(hollow_tube_geometry, bends_carry_the_frame_and_keep_the_section) {
  hollow_tube_settings s;
  s.radius = 10;
  s.segments = 64;
  s.path = {{100}, {0, 200, 90, 0}, {50}, {0, 100, 90, 90}, {30}};
  s.entrance_cap = s.exit_cap = end_cap::absorber;
  const guide_frame e = tube_exit_frame(s);
  // Up 100, turn towards +x on a 200 mm radius, 50 along +x, then turn towards the local y
  // (still +y) on 100 mm, 30 along +y.
  EXPECT_LT((e.origin - vec3(200 + 50 + 100, 100 + 30, 100 + 200)).norm(), 1e-9);
  EXPECT_LT((e.z - vec3(0, 1, 0)).norm(), 1e-12);
  EXPECT_NEAR(tube_path_length(s), 100 + 200 * pi / 2 + 50 + 100 * pi / 2 + 30, 1e-9);
  const triangle_mesh m = make_hollow_tube(s);
  expect_valid_solid(m, "bent tube");
  // Pappus: section area x centre-line length; chords of 2 degree steps shorten it slightly.
  const double ideal = polygon_area(64, 10) * tube_path_length(s);
  EXPECT_NEAR(std::abs(signed_volume(m)) / ideal, 1.0, 1e-3);
  // Every ring keeps its radius around the centre line: vertices lie at 10 mm from some point
  // of the path (checked on the last ring, which follows two bends).
  for (size_t i = m.positions.size() - 2 - 64; i < m.positions.size() - 2; ++i)
    EXPECT_NEAR((m.positions[i] - e.origin).norm(), 10.0, 1e-9);
}

TEST(hollow_tube_geometry, placement_moves_the_whole_tube) {
  hollow_tube_settings s;
  s.radius = 5;
  s.path = {{40}};
  s.origin = vec3(1, 2, 3);
  s.axis = vec3(1, 0, 0);
  s.up = vec3(0, 0, 1);
  const guide_frame e = tube_exit_frame(s);
  EXPECT_LT((e.origin - vec3(41, 2, 3)).norm(), 1e-12);
  for (const vec3& p : make_hollow_tube(s).positions) {
    EXPECT_NEAR(std::hypot(p.y() - 2, p.z() - 3), 5.0, 1e-9);
    EXPECT_GE(p.x(), 1 - 1e-12);
  }
}

TEST(hollow_tube_geometry, check_rejects_a_bend_tighter_than_the_section) {
  hollow_tube_settings s;
  s.rectangular = true;
  s.width = 40;
  s.height = 10;
  s.path = {{10}, {0, 15, 90, 0}};  // towards +x the half-extent is 20
  try {
    s.check();
    FAIL();
  } catch (const settings_error& e) {
    EXPECT_EQ(e.key, "/path/1/bend/radius");
  }
  s.path[1].bend_direction_deg = 90;  // towards +y it is 5: fine
  EXPECT_NO_THROW(s.check());
}

// ---- prism_film_pipe -------------------------------------------------------------------------

TEST(prism_pipe_geometry, film_is_a_closed_solid_with_true_prisms) {
  prism_pipe_settings s;
  s.radius = 20;
  s.length = 500;
  s.film_thickness = 0.3;
  s.pitch = 0.5;
  s.length_segments = 2;
  const std::vector<generated_part> parts = make_prism_pipe(s);
  ASSERT_EQ(parts.size(), 1u);
  const triangle_mesh& m = parts[0].mesh;
  EXPECT_TRUE(parts[0].solid);
  expect_valid_solid(m, "prism film");
  const int p = s.prism_count();
  EXPECT_EQ(p, int(std::lround(2 * pi * 20.3 / 0.5)));
  const auto roles = faces_per_role(m);
  EXPECT_EQ(roles.at("inner_face"), size_t(2 * p * 2));
  EXPECT_EQ(roles.at("prism_facets"), size_t(4 * p * 2));
  EXPECT_EQ(roles.at("entrance_face"), size_t(3 * p));
  EXPECT_EQ(roles.at("exit_face"), size_t(3 * p));
  // Volume: exactly the polygon section times the length; against the smooth film (annulus plus
  // triangular teeth on the arc pitch) within the polygon's O(d^2) error, d = 2 pi / p.
  EXPECT_NEAR(std::abs(signed_volume(m)), prism_pipe_section_area(s) * 500,
              1e-9 * signed_volume(m));
  const double w = 2 * pi * s.valley_radius() / p;
  const double smooth = pi * (std::pow(s.valley_radius(), 2) - 400) + p * 0.5 * w * (0.5 * w);
  const double d = 2 * pi / p;
  EXPECT_NEAR(prism_pipe_section_area(s) / smooth, 1.0, d * d);
  // Every prism has its apex angle (90 degrees) between the facets in the section.
  for (int i = 0; i < p; ++i) {
    const vec3 v0 = m.positions[p + i], a = m.positions[2 * p + i],
               v1 = m.positions[p + (i + 1) % p];
    const double angle = std::acos((v0 - a).normalized().dot((v1 - a).normalized()));
    ASSERT_NEAR(rad_to_deg(angle), 90.0, 1e-9) << "prism " << i;
  }
}

TEST(prism_pipe_geometry, optional_parts_sit_where_specified) {
  prism_pipe_settings s;
  s.radius = 25;
  s.length = 300;
  s.prisms = 200;
  s.end_mirror = prism_pipe_settings::end_mirror_t{2.0};
  s.extractor = prism_pipe_settings::extractor_t{};
  s.jacket = prism_pipe_settings::jacket_t{};
  s.jacket->coverage_deg = 360;
  const auto parts = make_prism_pipe(s);
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_EQ(parts[1].name, "end_mirror");
  EXPECT_EQ(parts[2].name, "extractor");
  EXPECT_EQ(parts[3].name, "jacket");
  for (const vec3& q : parts[1].mesh.positions) EXPECT_NEAR(q.z(), 302.0, 1e-12);
  // The extractor strip: radius - gap, 20 degrees around -y, the full length.
  for (const vec3& q : parts[2].mesh.positions) {
    EXPECT_NEAR(std::hypot(q.x(), q.y()), 24.9, 1e-9);
    EXPECT_LT(std::abs(rad_to_deg(std::atan2(q.y(), q.x())) + 90.0), 10.0 + 1e-9);
  }
  EXPECT_NEAR(surface_area(parts[2].mesh), 2 * 24.9 * std::sin(deg_to_rad(20) / 16) * 8 * 300,
              1e-6);
  // A full jacket closes on itself: every edge is shared, no seam.
  for (const vec3& q : parts[3].mesh.positions)
    EXPECT_NEAR(std::hypot(q.x(), q.y()), s.apex_radius() + 1.0, 1e-9);
  EXPECT_EQ(parts[3].mesh.positions.size(), 2u * 180);
  for (const auto& part : parts) EXPECT_FALSE(cgal_inspect(part.mesh).self_intersects) << part.name;
}

// ---- perforated_solid_guide ------------------------------------------------------------------

// Connected groups of faces with a role (shared vertices), with their area-weighted centroids.
std::vector<vec3> role_patches(const triangle_mesh& m, const std::string& role) {
  std::vector<size_t> parent(m.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<size_t> faces;
  for (size_t f = 0; f < m.triangles.size(); ++f)
    if (m.roles[m.face_role[f]] == role) {
      faces.push_back(f);
      const auto& t = m.triangles[f];
      parent[find(t[1])] = find(t[0]);
      parent[find(t[2])] = find(t[0]);
    }
  std::map<size_t, std::pair<vec3, double>> acc;
  for (size_t f : faces) {
    const auto& t = m.triangles[f];
    const vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    auto& [sum, w] = acc[find(t[0])];
    if (w == 0.0) sum = vec3::Zero();
    sum += area * (a + b + c) / 3.0;
    w += area;
  }
  std::vector<vec3> centroids;
  for (const auto& [root, sw] : acc) centroids.push_back(sw.first / sw.second);
  std::sort(centroids.begin(), centroids.end(),
            [](const vec3& a, const vec3& b) { return a.z() < b.z(); });
  return centroids;
}

TEST(perforated_guide_geometry, blind_holes_in_a_bar_have_exact_volume_area_and_positions) {
  perforated_guide_settings s;
  s.width = 12;
  s.thickness = 6;
  s.length = 200;
  s.hole_segments = 24;
  const std::vector<double> z = hole_positions("linear", 12, 0, 10, 190, 3.0);
  for (double zk : z) s.holes.push_back({zk, 3.0, 2.0});
  const auto parts = make_perforated_guide(s);
  const triangle_mesh& m = parts[0].mesh;
  expect_valid_solid(m, "perforated bar");
  const double hole = polygon_area(24, 1.5), perim = polygon_perimeter(24, 1.5);
  EXPECT_NEAR(std::abs(signed_volume(m)), 12 * 6 * 200 - 12 * hole * 2.0, 1e-7);
  EXPECT_NEAR(surface_area(m), 2 * (12 * 6 + 12 * 200 + 6 * 200) + 12 * perim * 2.0, 1e-7);
  const auto roles = faces_per_role(m);
  for (const char* r : {"entrance_face", "end_face", "front_face", "back_face", "side_faces",
                        "hole_walls", "hole_bottoms"})
    EXPECT_GT(roles.count(r) ? roles.at(r) : 0, 0u) << r;
  EXPECT_EQ(roles.count("hole_entry"), 0u);
  // One bottom per hole, centred on the hole axis at the depth asked for.
  const std::vector<vec3> bottoms = role_patches(m, "hole_bottoms");
  ASSERT_EQ(bottoms.size(), z.size());
  for (size_t k = 0; k < z.size(); ++k) {
    EXPECT_NEAR(bottoms[k].z(), z[k], 1e-9);
    EXPECT_NEAR(bottoms[k].x(), 0.0, 1e-9);
    EXPECT_NEAR(bottoms[k].y(), -3.0 + 2.0, 1e-9);
  }
}

TEST(perforated_guide_geometry, through_holes_and_a_side_face) {
  perforated_guide_settings s;
  s.width = 10;
  s.thickness = 4;
  s.length = 100;
  s.face = "right";
  s.through = true;
  s.offset = 0.5;
  for (double zk : hole_positions("uniform", 0, 9.0, 0, 100, 1)) s.holes.push_back({zk, 2.0, 0});
  ASSERT_EQ(s.holes.size(), 11u);
  const triangle_mesh m = make_perforated_guide(s)[0].mesh;
  expect_valid_solid(m, "bar with through holes");
  const double hole = polygon_area(32, 1.0), perim = polygon_perimeter(32, 1.0);
  EXPECT_NEAR(std::abs(signed_volume(m)), 10 * 4 * 100 - 11 * hole * 10, 1e-7);
  EXPECT_NEAR(surface_area(m), 2 * (10 * 4 + 10 * 100 + 4 * 100) - 22 * hole + 11 * perim * 10,
              1e-7);
  EXPECT_EQ(faces_per_role(m).count("hole_bottoms"), 0u);
  // Walls: one tube of faces per hole, centred at its z and offset across the face (along y).
  const std::vector<vec3> walls = role_patches(m, "hole_walls");
  ASSERT_EQ(walls.size(), 11u);
  for (size_t k = 0; k < 11; ++k) {
    EXPECT_NEAR(walls[k].z(), s.holes[k].z, 1e-9);
    EXPECT_NEAR(walls[k].y(), 0.5, 1e-9);
  }
}

TEST(perforated_guide_geometry, rod_with_radial_blind_holes_and_placement) {
  perforated_guide_settings s;
  s.rod = true;
  s.radius = 4;
  s.segments = 48;
  s.length = 150;
  s.azimuth_deg = 90;
  s.origin = vec3(10, 0, 0);
  s.axis = vec3(0, 1, 0);
  s.up = vec3(0, 0, 1);
  for (double zk : hole_positions("exponential", 8, 0, 20, 140, 4.0))
    s.holes.push_back({zk, 2.0, 1.5});
  s.back_reflector = perforated_guide_settings::back_reflector_t{};
  s.end_mirror = perforated_guide_settings::end_mirror_t{};
  const auto parts = make_perforated_guide(s);
  ASSERT_EQ(parts.size(), 3u);
  const triangle_mesh& m = parts[0].mesh;
  expect_valid_solid(m, "perforated rod");
  // A hole is centred on a flat facet; the facets beside it fall away, so it removes a little
  // less than (polygon area x depth): about 4 % at 2 mm on a 4 mm rod.
  const double rod = polygon_area(48, 4) * 150, hole = polygon_area(32, 1.0) * 1.5;
  EXPECT_GT(std::abs(signed_volume(m)), rod - 8 * hole);
  EXPECT_LT(std::abs(signed_volume(m)), rod - 8 * hole * 0.9);
  EXPECT_EQ(role_patches(m, "hole_bottoms").size(), 8u);
  // Placed: the axis runs along +y from (10, 0, 0); nothing lies before the entrance.
  for (const vec3& p : m.positions) EXPECT_GE(p.y(), -1e-9);
  // The back reflector lies gap beyond the drilled side (local +y = world +z here).
  for (const vec3& p : parts[1].mesh.positions) EXPECT_NEAR(p.z(), 4.0 + 0.5, 1e-12);
  for (const vec3& p : parts[2].mesh.positions) EXPECT_NEAR(p.y(), 150.1, 1e-12);
}

TEST(perforated_guide_geometry, hole_distributions) {
  const auto u = hole_positions("uniform", 4, 0, 0, 100, 1);
  EXPECT_EQ(u, (std::vector<double>{12.5, 37.5, 62.5, 87.5}));
  const auto p = hole_positions("uniform", 0, 30, 0, 100, 1);  // 3 at 30 mm, centred
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0], 20, 1e-12);
  EXPECT_NEAR(p[2], 80, 1e-12);
  // Linear: a gap is 1 / (count x density) at its midpoint, density 1 + (ratio - 1) z / length
  // (to second order in the gap).
  const auto lin = hole_positions("linear", 200, 0, 0, 1000, 3.0);
  const auto density = [](double z) { return 1.0 + 2.0 * z / 1000.0; };
  EXPECT_NEAR((lin[1] - lin[0]) / (lin[199] - lin[198]),
              density(0.5 * (lin[198] + lin[199])) / density(0.5 * (lin[0] + lin[1])), 1e-3);
  // Exponential: the same end-to-start density ratio, and equal density steps over equal
  // lengths: the gap halfway (in z) is the geometric mean of the end gaps.
  const auto ex = hole_positions("exponential", 100, 0, 0, 1000, 4.0);
  EXPECT_NEAR((ex[1] - ex[0]) / (ex[99] - ex[98]), 4.0, 0.15);
  const size_t mid = std::lower_bound(ex.begin(), ex.end(), 500.0) - ex.begin();
  EXPECT_NEAR((ex[mid] - ex[mid - 1]) / (ex[99] - ex[98]), 2.0, 0.1);
  for (const auto& v : {lin, ex})
    for (size_t k = 1; k < v.size(); ++k) EXPECT_GT(v[k], v[k - 1]);
}

TEST(perforated_guide_geometry, check_names_the_bad_hole) {
  perforated_guide_settings s;
  s.length = 50;
  s.holes = {{10, 3, 2}, {12, 3, 2}};
  try {
    s.check();
    FAIL();
  } catch (const settings_error& e) {
    EXPECT_EQ(e.key, "/holes");
    EXPECT_NE(std::string(e.what()).find("hole 1 (z = 12 mm, diameter 3 mm) overlaps"),
              std::string::npos)
        << e.what();
  }
  s.holes = {{10, 3, 6}};  // deeper than the 5 mm bar
  EXPECT_THROW(s.check(), settings_error);
}

// ---- parabolic_reflector ---------------------------------------------------------------------

TEST(parabolic_geometry, vertices_on_the_paraboloid_and_area_vs_analytic) {
  parabolic_settings s;
  s.focal_length = 8;
  s.aperture_radius = 40;
  s.inner_radius = 5;
  s.segments = 256;
  s.rings = 128;
  const triangle_mesh m = make_parabolic_reflector(s);
  for (const vec3& p : m.positions) {
    const double rho2 = p.x() * p.x() + p.y() * p.y();
    ASSERT_NEAR(p.z(), rho2 / (4 * s.focal_length) - s.focal_length, 1e-9);
    ASSERT_GE(std::sqrt(rho2), 5 - 1e-9);
    ASSERT_LE(std::sqrt(rho2), 40 + 1e-9);
  }
  // Area of z = rho^2/(4f): (8 pi f^2 / 3) [(1 + (rho/2f)^2)^(3/2)] from rho0 to rho1.
  const auto F = [&](double rho) {
    return std::pow(1 + std::pow(rho / (2 * s.focal_length), 2), 1.5);
  };
  const double exact = 8 * pi * s.focal_length * s.focal_length / 3 * (F(40) - F(5));
  EXPECT_NEAR(surface_area(m) / exact, 1.0, 1e-3);
  EXPECT_LT(surface_area(m), exact);  // inscribed facets
  const cgal_mesh_report rep = cgal_inspect(m);
  EXPECT_TRUE(rep.manifold);
  EXPECT_FALSE(rep.closed);
  EXPECT_FALSE(rep.self_intersects);
  EXPECT_NEAR(s.rim_height(), 1600 / 32.0 - 8, 1e-12);
}

TEST(parabolic_geometry, closed_vertex_fan_without_hole) {
  parabolic_settings s;
  s.focal_length = 3;
  s.aperture_radius = 10;
  s.rings = 10;
  s.segments = 16;
  s.focus = vec3(0, 0, 100);
  s.axis = vec3(0, 0, -1);  // beam downwards
  const triangle_mesh m = make_parabolic_reflector(s);
  EXPECT_EQ(m.positions.size(), 1u + 10 * 16);
  EXPECT_EQ(m.triangles.size(), 16u + 9 * 32);
  EXPECT_LT((m.positions[0] - vec3(0, 0, 103)).norm(), 1e-12);  // vertex behind the focus
  EXPECT_FALSE(cgal_inspect(m).self_intersects);
}

}  // namespace
}  // namespace lg
