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

// Each pixel within a Bonferroni bound of its replicate error, and the image mean (path tracing
// is unbiased) within the t bound of its replicate spread: the scale check that per-pixel bounds
// of ~18 sigma cannot make. `max_rel` guards the power of that check.
void expect_all(const image_estimate& img, double expected, int replicates, const char* what,
                double max_rel = 0.03) {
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
  const double tol = test::t_bound(1, replicates) * img.mean.stderr_ + 1e-9 * expected;
  std::printf("  %s: worst pixel %.2f sigma (bound %.2f); image mean %+.4f relative (tolerance %.4f)\n",
              what, worst, bound, img.mean.value / expected - 1.0, tol / expected);
  EXPECT_LT(tol, max_rel * expected) << what << ": too noisy to pin the scale";
  EXPECT_NEAR(img.mean.value, expected, tol) << what;
  EXPECT_NEAR(rel, img.mean.value / expected - 1.0, 1e-9) << "the image mean is the pixels' mean";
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

// A camera inside an absorbing glass block (n = 2, so R = 1/9 at normal incidence; a = 0.05 / mm;
// faces 10 mm in front of and behind it) looks out through its face at an emitter in air.
// Radiance over n^2 is conserved across the interface, so inside it is n^2 T Le attenuated over
// the 10 / cos mm to the face, plus the light reflected at the face and again at the back face
// (a further 40 / cos mm each time): n^2 Le T e^(-10 a / c) / (1 - R^2 e^(-40 a / c)), with R
// and T = 1 - R of Fresnel at the ray's angle. Each eye path is one specular chain (the
// reflection choices are the only noise). Every method that follows eye paths through
// dielectrics (path; auto and sppm, whose cone vertex is the face) must agree.
TEST(path_tracer, camera_inside_absorbing_glass_sees_n_squared_t_le) {
  const double n = 2.0, flux = 1000.0, side = 400.0, a = 0.05;
  for (const solver_method m : {solver_method::path, solver_method::automatic, solver_method::sppm}) {
    scene s;
    const int glass = s.add_material("glass", make_dielectric(n, a));
    s.add_object({"block", make_box(vec3::Zero(), vec3(100.0, 100.0, 20.0)), {glass}, glass});
    s.add_source(make_lambertian_rect(flux, {0, 0, 60}, -vec3::UnitZ(), vec3::UnitY(), side, side));
    s.add_camera(camera({0, 0, 0}, {0, 0, 1}, vec3::UnitY(), 10.0, 4));
    s.commit();
    solver_settings st = test::solver(m, 32, m == solver_method::path ? 0 : 400000);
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
      const double c = std::abs(d.z()), R = fresnel_dielectric(c, n, 1.0);
      exact += n * n * le * (1.0 - R) * std::exp(-10.0 * a / c) / (1.0 - R * R * std::exp(-40.0 * a / c)) / 16.0;
    }
    const double tol = test::t_bound(1, st.replicates) * img.mean.stderr_ + std::abs(img.mean.bias) + 1e-3 * exact;
    std::printf("  %s: image mean %.2f vs exact %.2f (tolerance %.2f: stderr %.2f, "
                "bias %.2f)\n", method_name(m), img.mean.value, exact, tol, img.mean.stderr_, img.mean.bias);
    // Power: path must see the 6 % of the Fresnel choice; every method the n^2 factor (4x) and
    // the attenuation (e^0.25 = 1.28 for half the coefficient).
    EXPECT_LT(tol, (m == solver_method::path ? 0.03 : 0.15) * exact) << method_name(m) << ": too noisy";
    EXPECT_NEAR(img.mean.value, exact, tol) << method_name(m);
  }
}

// Closed sphere with uniform emission and uniform walls: the radiance is Le / (1 - R) inside,
// for a Lambertian wall (next-event estimation) and for a mirror that scatters part of its
// reflection diffusely (both branches of its eye sampling).
TEST(path_tracer, furnaces_give_le_over_one_minus_r) {
  struct wall_case {
    const char* what;
    std::unique_ptr<material> (*make)();
    double R;
  };
  const wall_case cases[] = {
      {"lambertian 0.6", [] { return make_lambertian(0.6); }, 0.6},
      {"mirror 0.7 with diffuse share 0.3", [] { return make_mirror(0.7, 0.3); }, 0.7},
  };
  for (const wall_case& c : cases) {
    scene s;
    const double flux = 100.0;
    const int wall = s.add_material("wall", c.make());
    triangle_mesh sphere = make_sphere(vec3::Zero(), 100.0, 48);
    const double area = surface_area(sphere);
    const int obj = s.add_object({"sphere", sphere, {wall}, -1});
    s.add_surface_emitter(obj, -1, false, flux);
    s.add_camera(camera(vec3::Zero(), {1, 0.3, 0.2}, vec3::UnitZ(), 60.0, 5));
    s.commit();
    solver_settings st = settings(64);
    st.replicates = 16;
    st.samples_per_pass = 16;
    const solver_output r = run_solver(s, st);
    expect_all(r.cameras[0], flux / (area * 1e-6) / pi / (1.0 - c.R), st.replicates, c.what);
  }
}

// Area sources are not geometry: photons pass through them, and so must eye paths. A square
// shaft with lossless mirror walls (the method of images makes it an infinite slab) holds a
// Lambertian floor (rho), an emitter spanning the shaft halfway up, facing down, and a mirror
// ceiling (R). The floor's light passes up through the emitter, comes back from the ceiling and
// passes down through it again: E = M + R rho E on the floor, and looking up through the emitter
// a camera sees M / pi + R rho E / pi = M / (pi (1 - R rho)) (an eye path that stopped at the
// emitter would see M / pi).
TEST(path_tracer, light_passes_through_area_emitters) {
  const double w = 100.0, rho = 0.8, R = 0.9, flux = 100.0;
  for (const solver_method m : {solver_method::path, solver_method::automatic}) {
    scene s;
    const int wall = s.add_material("wall", make_mirror(1.0, 0.0));
    const int ceiling = s.add_material("ceiling", make_mirror(R, 0.0));
    const int floor = s.add_material("floor", make_lambertian(rho));
    s.add_object({"floor", make_rectangle({0, 0, 0}, vec3::UnitZ(), vec3::UnitY(), w, w), {floor}, -1});
    s.add_object({"ceiling", make_rectangle({0, 0, 100}, -vec3::UnitZ(), vec3::UnitY(), w, w), {ceiling}, -1});
    for (int k = 0; k < 4; ++k) {
      const double phi = 0.5 * pi * k;
      const vec3 n(-std::cos(phi), -std::sin(phi), 0.0);
      s.add_object({"wall" + std::to_string(k), make_rectangle(-0.5 * w * n + vec3(0, 0, 50), n, vec3::UnitZ(), w, 100.0), {wall}, -1});
    }
    s.add_source(make_lambertian_rect(flux, {0, 0, 50}, -vec3::UnitZ(), vec3::UnitY(), w, w));
    s.add_camera(camera({0, 0, 10}, {0, 0, 60}, vec3::UnitY(), 30.0, 4));
    s.commit();
    solver_settings st = test::solver(m, 16, m == solver_method::path ? 0 : 20000);
    st.replicates = 16;
    if (m == solver_method::path) st.samples_per_pass = 8;
    const solver_output r = run_solver(s, st);
    const double M = flux / (w * w * 1e-6), exact = M / pi / (1.0 - R * rho);
    const estimate& mean = r.cameras[0].mean;
    const double tol = test::t_bound(1, st.replicates) * mean.stderr_ + std::abs(mean.bias) + 1e-9 * exact;
    std::printf("  %s: camera through the emitter %.2f vs M / (pi (1 - R rho)) = %.2f (tolerance %.2f; "
                "M / pi = %.2f)\n", method_name(m), mean.value, exact, tol, M / pi);
    EXPECT_LT(tol, 0.25 * exact) << method_name(m) << ": too noisy to tell 1 / (1 - R rho) = 3.6 from 1";
    EXPECT_NEAR(mean.value, exact, tol) << method_name(m);
  }
}

TEST(path_tracer, irradiance_under_a_point_source) {
  // E averaged over a cell is I * (solid angle of the cell) / (cell area), exactly. Cells reach
  // 45 degrees off the axis, where the cosine of incidence halves the irradiance.
  scene s;
  const irradiance_detector d = test::square_floor(200.0, 8);
  s.add_detector(d);
  const double flux = 1000.0, h = 100.0, I = flux / (4.0 * pi);
  s.add_source(make_point_source(flux, {0, 0, h}));
  s.commit();
  solver_settings st = settings(64);
  st.replicates = 16;
  const solver_output r = run_solver(s, st);
  // Every NEE sample of a point source is exact; the only noise is the sample's position in its
  // cell.
  const double bound = test::t_bound(d.cell_count() + 1, st.replicates);
  for (int k = 0; k < d.cell_count(); ++k) {
    const double exact = test::point_source_cell_lux(d, k, I, h);
    const estimate& e = r.detectors[0].cells.pixels[size_t(k)];
    EXPECT_NEAR(e.value, exact, bound * e.stderr_ + 1e-9 * exact) << "cell " << k;
  }
  const double exact = I * test::rect_solid_angle(-100, 100, -100, 100, h);
  const estimate& f = r.detectors[0].flux_lm;
  const double tol = bound * f.stderr_ + 1e-9 * exact;
  std::printf("  path point source: flux %.4f vs exact %.4f lm (tolerance %.4f)\n", f.value, exact, tol);
  EXPECT_LT(tol, 0.01 * exact);
  EXPECT_NEAR(f.value, exact, tol);
}

}  // namespace
}  // namespace lg
