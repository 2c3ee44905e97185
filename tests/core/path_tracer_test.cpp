// The comparison path tracer (method "path") against the same closed forms as SPPM.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/fresnel.h"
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

// A camera inside a glass block (n = 1.5) looks out through its face at an emitter in air.
// Radiance over n^2 is conserved across the interface, so inside it is n^2 T Le, plus the light
// reflected at the face and again at the back face: n^2 Le T (1 + R^2 + R^4 + ...) =
// n^2 Le T / (1 - R^2), with R and T = 1 - R of Fresnel at the ray's angle. Each eye path is
// one specular chain (the reflection choices are the only noise). Every method that follows eye
// paths through dielectrics (path; auto and sppm, whose cone vertex is the face) must agree.
TEST(path_tracer, camera_inside_glass_sees_n_squared_t_le) {
  const double n = 1.5, flux = 1000.0, side = 400.0;
  for (const solver_method m : {solver_method::path, solver_method::automatic, solver_method::sppm}) {
    scene s;
    const int glass = s.add_material("glass", make_dielectric(n, 0.0));
    s.add_object({"block", make_box(vec3::Zero(), vec3(100.0, 100.0, 20.0)), {glass}, glass});
    s.add_source(make_lambertian_rect(flux, {0, 0, 60}, -vec3::UnitZ(), vec3::UnitY(), side, side));
    s.add_camera(camera({0, 0, 0}, {0, 0, 1}, vec3::UnitY(), 10.0, 4));
    s.commit();
    solver_settings st = test::solver(m, 32, m == solver_method::path ? 0 : 200000);
    st.replicates = 16;
    st.max_specular_depth = 1;
    if (m == solver_method::path) st.samples_per_pass = 8;
    if (m == solver_method::sppm) {
      // The radiance arriving at the face is uniform: wide kernels are unbiased and quiet.
      st.schedule = kernel_schedule::classic;
      st.initial_radius_mm = 20.0;
      st.initial_cone_deg = 25.0;
      st.alpha = st.alpha_cone = 0.98;
    }
    const solver_output r = run_solver(s, st);
    const image_estimate& img = r.cameras[0];
    const double le = flux / (side * side * 1e-6) / pi;
    const luminance_camera& c = s.cameras()[0];
    double exact = 0.0;
    for (int k = 0; k < 16; ++k) {
      const vec3 d = c.ray_direction(k % 4 + 0.5, k / 4 + 0.5);
      const double R = fresnel_dielectric(std::abs(d.z()), n, 1.0);
      exact += n * n * le * (1.0 - R) / (1.0 - R * R) / 16.0;
    }
    const double tol = test::t_bound(1, st.replicates) * img.mean.stderr_ + std::abs(img.mean.bias) + 1e-3 * exact;
    std::printf("  %s: image mean %.2f vs n^2 T Le / (1 - R^2) = %.2f (tolerance %.2f: stderr %.2f, "
                "bias %.2f)\n", method_name(m), img.mean.value, exact, tol, img.mean.stderr_, img.mean.bias);
    EXPECT_LT(tol, 0.1 * exact) << method_name(m) << ": too noisy to pin the n^2 factor";
    EXPECT_NEAR(img.mean.value, exact, tol) << method_name(m);
  }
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
