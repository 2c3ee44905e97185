// Method "auto" (core/integrators/merging.cpp): never worse than the histogram on detectors,
// open-ended runs stop at the target error, results depend only on the seed.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/integrator.h"
#include "core/shapes.h"
#include "tests/core/solver_util.h"

namespace lg {
namespace {

// An n x n floor 200 x 200 mm under an isotropic point source 100 mm above its centre; exact
// cell means from the solid angle of each cell's rectangle (Van Oosterom & Strackee).
struct point_floor {
  scene s;
  irradiance_detector d;
  double flux = 1000.0, h = 100.0;
  explicit point_floor(int n = 8) : d(test::square_floor(200.0, n)) {
    s.add_detector(d);
    s.add_source(make_point_source(flux, {0, 0, h}));
    s.commit();
  }
  // Solid angle of the rectangle [x0, x1] x [y0, y1] at depth h below the source.
  double solid_angle(double x0, double x1, double y0, double y1) const {
    return test::rect_solid_angle(x0, x1, y0, y1, h);
  }
  double exact_lux(int cell) const { return test::point_source_cell_lux(d, cell, flux / (4.0 * pi), h); }
  // Root mean square relative error of the cells against their exact values.
  double rms_relative(const image_estimate& img) const {
    double ss = 0.0;
    for (int k = 0; k < d.cell_count(); ++k) {
      const double e = exact_lux(k);
      ss += std::pow(img.pixels[size_t(k)].value / e - 1.0, 2);
    }
    return std::sqrt(ss / d.cell_count());
  }
};

TEST(auto_method, detector_error_is_never_worse_than_the_histogram_of_the_same_photons) {
  point_floor f(16);
  solver_settings st = test::solver(solver_method::automatic, 32, 6250);  // 200,000 photons
  const solver_output a = run_solver(f.s, st);
  solver_settings fw = st;
  fw.method = solver_method::forward;
  fw.photons = 200'000;
  const solver_output h = run_solver(f.s, fw);
  const double ea = f.rms_relative(a.detectors[0].cells), eh = f.rms_relative(h.detectors[0].cells);
  std::printf("  cell RMS relative error: auto %.4f (%s, path share %.2f), histogram %.4f\n", ea,
              a.detectors[0].estimator.c_str(), a.detectors[0].path_share, eh);
  // About half (README). Over 256 cells ln(ea / eh) has a spread of about
  // sqrt(2 / 256 + 2 / 256) / 2 = 0.0625, so 3/4 is 6 of them above the expected 0.5.
  EXPECT_LT(ea, 0.75 * eh);
  // And the flux against its closed form within the reported bound, widened from its 95 % to
  // the suite's false-alarm rate.
  const double exact = f.flux / (4.0 * pi) * f.solid_angle(-100, 100, -100, 100);
  const estimate& fl = a.detectors[0].flux_lm;
  const double widen = test::t_bound(1, st.replicates) / student_t_quantile(0.975, st.replicates - 1);
  EXPECT_LE(std::abs(fl.value - exact), std::abs(fl.bias) + widen * (fl.error - std::abs(fl.bias)))
      << fl.value << " vs " << exact;
  EXPECT_TRUE(a.photons.ledger.closes());
}

TEST(auto_method, detector_far_from_the_light_keeps_the_histogram) {
  // A detector behind a diffuse wall the light reaches only by bouncing: path samples find
  // the source by chance only, so the histogram keeps (nearly) all the weight.
  scene s;
  const int white = s.add_material("white", make_lambertian(0.9));
  scene_object wall;
  wall.id = "wall";
  wall.mesh = make_rectangle({0, 0, 200}, -vec3::UnitZ(), vec3::UnitY(), 400, 400);
  wall.role_material.assign(wall.mesh.roles.size(), white);
  s.add_object(std::move(wall));
  irradiance_detector d;
  d.id = "floor";
  d.width = d.height = 100.0;
  d.nx = d.ny = 4;
  d.normal = vec3::UnitZ();
  s.add_detector(d);
  s.add_source(make_collimated_disc(100.0, {0, 0, 10}, vec3::UnitZ(), 20.0, 0.0));
  s.commit();
  const solver_output a = run_solver(s, test::solver(solver_method::automatic, 32, 4000));
  EXPECT_LT(a.detectors[0].path_share, 0.05) << a.detectors[0].estimator;
}

TEST(auto_method, open_ended_run_stops_at_the_target_error) {
  point_floor f;
  solver_settings st = test::solver(solver_method::automatic, 0, 0);  // passes open, pass size chosen
  st.target_error = 0.01;
  const solver_output a = run_solver(f.s, st);
  EXPECT_EQ(a.stopped_by, "target_error");
  const estimate& e = a.detectors[0].flux_lm;
  EXPECT_LE(e.error, 0.01 * e.value) << e.value << " +- " << e.error;
  EXPECT_EQ(a.passes_done % st.replicates, 0) << "stops after complete rounds";
}

TEST(auto_method, results_depend_only_on_the_seed) {
  // A mirror furnace with a diffuse share: cameras merge at cones and diffuse vertices, the
  // pass size and eye samples adapt; 1, 2 and 3 threads give the same bytes.
  scene s;
  const int m = s.add_material("wall", make_mirror(0.7, 0.2));
  triangle_mesh sphere = make_sphere(vec3::Zero(), 100.0, 32);
  scene_object o;
  o.id = "sphere";
  o.role_material.assign(sphere.roles.size(), m);
  o.mesh = std::move(sphere);
  const int obj = s.add_object(std::move(o));
  s.add_surface_emitter(obj, -1, false, 100.0);
  luminance_camera c;
  c.id = "cam";
  c.look_at = {1, 0.3, 0.2};
  c.up = vec3::UnitZ();
  c.width = c.height = 8;
  s.add_camera(c);
  irradiance_detector d;
  d.id = "probe";
  d.width = d.height = 20.0;
  d.nx = d.ny = 2;
  d.absorbing = false;
  s.add_detector(d);
  s.commit();
  solver_settings st = test::solver(solver_method::automatic, 24, 0);
  st.photons_per_pass = 0;  // adapted
  st.max_specular_depth = 3;
  std::vector<std::vector<double>> runs;
  for (int threads : {1, 2, 3}) {
    st.threads = threads;
    const solver_output r = run_solver(s, st);
    std::vector<double> v = test::values(r.cameras[0]);
    for (const estimate& e : r.cameras[0].pixels) v.push_back(e.bias), v.push_back(e.error);
    for (const estimate& e : r.detectors[0].cells.pixels) v.push_back(e.value), v.push_back(e.error);
    v.push_back(double(r.photons.ledger.emitted));
    runs.push_back(std::move(v));
  }
  EXPECT_EQ(runs[0], runs[1]);
  EXPECT_EQ(runs[0], runs[2]);
}

}  // namespace
}  // namespace lg
