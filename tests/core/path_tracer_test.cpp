// The comparison path tracer (method "path") against the same closed forms as SPPM.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/integrator.h"
#include "core/shapes.h"
#include "tests/core/solver_util.h"

namespace lg {
namespace {

solver_settings settings(int passes) { return test::solver(solver_method::path, passes, 0); }

luminance_camera camera(const vec3& pos, const vec3& at, const vec3& up, double fov, int n) {
  luminance_camera c;
  c.id = "cam";
  c.position = pos;
  c.look_at = at;
  c.up = up;
  c.fov_deg = fov;
  c.width = c.height = n;
  return c;
}

// Each pixel within a Bonferroni bound of its replicate error.
void expect_all(const image_estimate& img, double expected, int replicates, const char* what) {
  const int m = int(img.pixels.size());
  const double bound = test::t_bound(m, replicates);
  double worst = 0.0, rel = 0.0;
  for (int k = 0; k < m; ++k) {
    const estimate& e = img.pixels[size_t(k)];
    rel += (e.value / expected - 1.0) / m;
    const double dev = (e.value - expected) / std::max(e.stderr_, 1e-12 * expected);
    worst = std::max(worst, std::abs(dev));
    EXPECT_LE(std::abs(dev), bound) << what << " pixel " << k << ": " << e.value << " vs " << expected;
  }
  std::printf("  %s: worst pixel %.2f sigma (bound %.2f), mean relative deviation %+.4f\n", what,
              worst, bound, rel);
}

TEST(path_tracer, sees_emitter_directly_and_through_a_mirror) {
  scene s;
  const double flux = 1000.0, side = 400.0, R = 0.9;
  const int mirror = s.add_material("mirror", make_mirror(R, 0.0));
  triangle_mesh m = make_rectangle(vec3::Zero(), vec3::UnitZ(), vec3::UnitY(), 600, 600);
  s.add_object({"mirror", m, {mirror}, -1});
  s.add_source(make_lambertian_rect(flux, {0, 0, 100}, -vec3::UnitZ(), vec3::UnitY(), side, side));
  s.add_camera(camera({0, 0, 50}, vec3::Zero(), vec3::UnitY(), 20.0, 4));   // at the mirror
  s.add_camera(camera({0, 0, 50}, {0, 0, 100}, vec3::UnitY(), 20.0, 4));    // at the emitter
  s.commit();
  const solver_output r = run_solver(s, settings(8));
  const double m_over_pi = flux / (side * side * 1e-6) / pi;
  // Purely specular chains: exact, no noise.
  for (double v : test::values(r.cameras[0])) EXPECT_NEAR(v, R * m_over_pi, 1e-9 * m_over_pi);
  for (double v : test::values(r.cameras[1])) EXPECT_NEAR(v, m_over_pi, 1e-9 * m_over_pi);
}

TEST(path_tracer, diffuse_furnace_with_next_event_estimation) {
  scene s;
  const double a = 0.6, flux = 100.0;
  const int wall = s.add_material("wall", make_lambertian(a));
  triangle_mesh sphere = make_sphere(vec3::Zero(), 100.0, 48);
  const double area = surface_area(sphere);
  const int obj = s.add_object({"sphere", sphere, {wall}, -1});
  s.add_surface_emitter(obj, -1, false, flux);
  s.add_camera(camera(vec3::Zero(), {1, 0.3, 0.2}, vec3::UnitZ(), 60.0, 5));
  s.commit();
  const int passes = 64;
  const solver_output r = run_solver(s, settings(passes));
  expect_all(r.cameras[0], flux / (area * 1e-6) / pi / (1.0 - a), 8, "path furnace");
}

TEST(path_tracer, irradiance_under_a_point_source) {
  // E = I h / (h^2 + rho^2)^(3/2) at cell centres; cells are small so the cell average is the
  // centre value to well below the error.
  scene s;
  irradiance_detector d;
  d.id = "floor";
  d.width = d.height = 20.0;
  d.nx = d.ny = 2;
  s.add_detector(d);
  const double flux = 1000.0, h = 100.0;
  s.add_source(make_point_source(flux, {0, 0, h}));
  s.commit();
  const int passes = 64;
  const solver_output r = run_solver(s, settings(passes));
  // Every NEE sample of a point source is exact; only the cosine-sampled bounce is random, and
  // here nothing bounces: the estimate must equal the analytic cell average up to jitter.
  const double I = flux / (4.0 * pi);
  double analytic = 0.0;  // cell average over a fine grid (all four cells are symmetric)
  const int n = 200;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = (i + 0.5) * 10.0 / n, y = (j + 0.5) * 10.0 / n;
      analytic += I * h / std::pow(h * h + x * x + y * y, 1.5) * 1e6 / (n * n);
    }
  expect_all(r.detectors[0].cells, analytic, 8, "path point source");
}

}  // namespace
}  // namespace lg
