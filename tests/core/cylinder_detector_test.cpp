// The cylinder_surface irradiance detector: its frame and tessellation, and the forward tracer
// and SPPM against the closed-form flux of an on-axis isotropic point source through the
// (faceted) lateral surface. Tolerances: chi-square / Bonferroni z bounds (tests/core/stats.h).
#include <gtest/gtest.h>

#include <cstdio>

#include "core/photon_tracer.h"
#include "core/scene.h"
#include "core/integrator.h"
#include "tests/core/solver_util.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

irradiance_detector make_cylinder_detector(const std::string& id, double radius, double length,
                                           int n_axial, int n_azimuth, bool absorbing) {
  irradiance_detector d;
  d.id = id;
  d.shape = detector_shape::cylinder;
  d.center = vec3(1.0, -2.0, 0.0);
  d.normal = vec3::UnitZ();
  d.up = vec3(0.0, 1.0, 0.3);  // not normal to the axis: the frame must project it
  d.radius = radius;
  d.width = length;
  d.height = 2.0 * pi * radius;
  d.nx = n_axial;
  d.ny = n_azimuth;
  d.absorbing = absorbing;
  return d;
}

// Fraction of an isotropic point source on the axis (at axial position zs from the middle)
// whose photons cross each cell of the faceted lateral surface. In the direction of azimuth
// phi the facet lies at distance rho(phi) = R cos(pi/F) / cos(phi - phi_mid) from the axis, and
// a direction at polar angle theta meets it at z = rho cot(theta); cos(theta) is uniform, so
// the band [z0, z1] receives (g(z1) - g(z0)) / 2 of the directions, g(z) = z / sqrt(rho^2 + z^2).
std::vector<double> cell_fractions(const irradiance_detector& d, double zs) {
  const int f = d.facets(), per_cell = 64;
  std::vector<double> p(d.cell_count(), 0.0);
  for (int iy = 0; iy < d.ny; ++iy)
    for (int k = 0; k < per_cell * f / d.ny; ++k) {
      const double dphi = 2.0 * pi / (double(per_cell) * f);
      const double phi = -pi + 2.0 * pi * iy / d.ny + (k + 0.5) * dphi;
      const int j = int((phi + pi) / (2.0 * pi) * f);
      const double mid = -pi + (j + 0.5) * 2.0 * pi / f;
      const double rho = d.radius * std::cos(pi / f) / std::cos(phi - mid);
      for (int ix = 0; ix < d.nx; ++ix) {
        const double z0 = -0.5 * d.width + ix * d.width / d.nx - zs, z1 = z0 + d.width / d.nx;
        const auto g = [rho](double z) { return z / std::sqrt(rho * rho + z * z); };
        p[size_t(iy) * d.nx + ix] += 0.5 * (g(z1) - g(z0)) * dphi / (2.0 * pi);
      }
    }
  return p;
}

TEST(cylinder_detector, frame_cells_and_mesh_agree) {
  const irradiance_detector d = make_cylinder_detector("c", 7.0, 30.0, 5, 12, true);
  const detector_locator loc(d);
  // Every cell centre maps back to its own cell, lies on the surface and sees the axis in front.
  for (int iy = 0; iy < d.ny; ++iy)
    for (int ix = 0; ix < d.nx; ++ix) {
      const vec3 p = d.surface_point(d.cell_x(ix), d.cell_y(iy));
      EXPECT_EQ(loc.cell(p), iy * d.nx + ix) << "cell " << ix << ", " << iy;
      const vec3 q = p - d.center;
      EXPECT_NEAR(q.dot(d.normal), d.cell_x(ix), 1e-9);
      const vec3 radial = q - q.dot(d.normal) * d.normal;
      EXPECT_LE(radial.norm(), d.radius + 1e-9);
      EXPECT_GE(radial.norm(), d.radius * std::cos(pi / d.facets()) - 1e-9);
      EXPECT_LT(d.front_normal(d.cell_x(ix), d.cell_y(iy)).dot(radial), 0.0);
    }
  // Azimuth 0 is up (projected), a quarter turn is axis x up.
  const vec3 up = d.surface_point(0.0, 0.0) - d.center;
  EXPECT_GT(up.normalized().dot(vec3(0.0, 1.0, 0.0)), 0.999);
  const vec3 quarter = d.surface_point(0.0, 0.5 * pi * d.radius) - d.center;
  EXPECT_GT(quarter.normalized().dot(vec3::UnitZ().cross(vec3::UnitY())), 0.999);
  // The mesh: facets with normals towards the axis, total area = sum of the cell areas.
  const triangle_mesh m = d.mesh();
  EXPECT_EQ(int(m.triangles.size()), 2 * d.facets());
  EXPECT_EQ(d.facets() % d.ny, 0);
  double area = 0.0;
  for (const auto& t : m.triangles) {
    const vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    const vec3 n = (b - a).cross(c - a);
    area += 0.5 * n.norm();
    const vec3 centroid = (a + b + c) / 3.0 - d.center;
    EXPECT_LT(n.dot(centroid - centroid.dot(d.normal) * d.normal), 0.0);
  }
  EXPECT_NEAR(area, d.area_mm2(), 1e-9 * area);
  // Facet areas: f flat facets of chord 2 r sin(pi / f), short of the smooth cylinder by
  // 1 - sin(x) / x ~ pi^2 / (6 f^2) <= 1.004e-4 at the minimum of 128 facets (README), for any ny.
  for (int ny : {1, 4, 12, 100, 129, 256}) {
    irradiance_detector c = d;
    c.ny = ny;
    const int f = c.facets();
    EXPECT_GE(f, 128);
    EXPECT_EQ(f % ny, 0);
    EXPECT_NEAR(c.area_mm2(), c.width * f * 2.0 * c.radius * std::sin(pi / f), 1e-12 * c.area_mm2()) << ny;
    const double short_by = 1.0 - c.area_mm2() / (2.0 * pi * c.radius * c.width);
    EXPECT_GT(short_by, 0.0);
    EXPECT_LE(short_by, 1.0041e-4) << ny << " cells around";
  }
}

TEST(cylinder_detector, forward_tracer_counts_follow_the_solid_angle_of_each_cell) {
  constexpr uint64_t photons = 1'000'000;
  const double zs = 6.0;  // off the middle, so a reversed axial mapping fails
  scene s;
  // An absorbing cylinder and a virtual one inside it: both see the same source.
  const irradiance_detector outer = make_cylinder_detector("outer", 12.0, 80.0, 10, 6, true);
  const irradiance_detector inner = make_cylinder_detector("inner", 5.0, 30.0, 6, 4, false);
  s.add_detector(outer);
  s.add_detector(inner);
  const vec3 src = outer.center + zs * outer.normal;
  s.add_source(make_point_source(50.0, src));
  s.commit();
  trace_settings st;
  st.photons = photons;
  st.seed = test::test_seed();
  st.threads = 2;
  const trace_result r = trace_photons(s, st);
  ASSERT_TRUE(r.ledger.closes());
  EXPECT_EQ(r.ledger.detected, r.detectors[0].total());
  EXPECT_EQ(r.ledger.detected + r.ledger.escaped, photons);  // out through the open ends

  for (int which = 0; which < 2; ++which) {
    const irradiance_detector& d = which == 0 ? outer : inner;
    const std::vector<double> p = cell_fractions(d, zs);
    std::vector<uint64_t> observed;
    std::vector<double> expected;
    double inside = 0.0;
    for (int k = 0; k < d.cell_count(); ++k) {
      observed.push_back(r.detectors[size_t(which)].cell_total(k));
      expected.push_back(p[size_t(k)] * photons);
      inside += p[size_t(k)];
    }
    observed.push_back(photons - r.detectors[size_t(which)].total());  // missed it
    expected.push_back((1.0 - inside) * photons);
    const test::chi_square_result c = test::chi_square(observed, expected);
    EXPECT_GT(c.p, test::false_alarm / 2) << d.id << ": " << c.summary;
    std::printf("  %s: %s\n", d.id.c_str(), c.summary.c_str());
  }
}

TEST(cylinder_detector, sppm_irradiance_matches_the_closed_form) {
  scene s;
  const irradiance_detector d = make_cylinder_detector("tube", 10.0, 60.0, 6, 4, true);
  s.add_detector(d);
  const double flux = 100.0, zs = -8.0;
  s.add_source(make_point_source(flux, d.center + zs * d.normal));
  s.commit();
  solver_settings st = test::solver(solver_method::sppm, 48, 20'000);
  st.replicates = 24;  // enough that each cell's error estimate is itself good to ~15 %
  const solver_output r = run_solver(s, st);
  const std::vector<double> p = cell_fractions(d, zs);
  // Kernels shrink below a tenth of a cell within a few passes; the remaining blur bias
  // (curvature of E over a kernel) is far below the pass-spread error at this photon count.
  const double z = test::t_bound(d.cell_count() + 1, st.replicates);
  double total = 0.0;
  const auto& cells = r.detectors[0].cells.pixels;
  for (int k = 0; k < d.cell_count(); ++k) {
    const double exact = p[size_t(k)] * flux * 1e6 / d.cell_area_mm2(0);
    total += p[size_t(k)] * flux;
    EXPECT_LE(std::abs(cells[size_t(k)].value - exact), z * cells[size_t(k)].stderr_)
        << "cell " << k << ": sppm " << cells[size_t(k)].value << " +- "
        << cells[size_t(k)].stderr_ << ", exact " << exact;
  }
  const estimate& f = r.detectors[0].flux_lm;
  EXPECT_LE(std::abs(f.value - total), z * f.stderr_) << "flux " << f.value << " +- " << f.stderr_ << ", exact " << total;
  std::printf("  flux: sppm %.4f +- %.4f lm, exact %.4f lm\n", f.value, f.stderr_, total);
}

}  // namespace
}  // namespace lg
