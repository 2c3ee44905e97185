// Thin-lens cameras and luminance meters (core/camera.h) against closed forms, through the
// path tracer (unbiased) and the combined solver.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/integrator.h"
#include "core/shapes.h"
#include "tests/core/solver_util.h"

namespace lg {
namespace {

// Area of the intersection of two discs of radii a and b whose centres are d apart.
double disc_overlap(double a, double b, double d) {
  if (d >= a + b) return 0.0;
  if (d <= std::abs(a - b)) return pi * std::pow(std::min(a, b), 2);
  const double ca = std::acos((d * d + a * a - b * b) / (2 * d * a));
  const double cb = std::acos((d * d + b * b - a * a) / (2 * d * b));
  return a * a * (ca - 0.5 * std::sin(2 * ca)) + b * b * (cb - 0.5 * std::sin(2 * cb));
}

TEST(camera, thin_lens_blurs_an_emitter_off_the_focus_plane_by_the_lens_geometry) {
  // A disc emitter of radius 40 mm at 300 mm, the lens (radius 5 mm) focused at 100 mm: a lens
  // ray aimed at focus point F lands 300 mm away displaced by -2 x its lens offset, so a pixel
  // whose centre ray lands at radius rho sees Le times the share of a 10 mm disc around that
  // point that lies on the emitter.
  scene s;
  const double R = 40.0, z = 300.0, lens = 5.0, focus = 100.0;
  s.add_source(make_lambertian_disc(1.0, {0, 0, z}, -vec3::UnitZ(), R));
  luminance_camera c;
  c.id = "cam";
  c.look_at = vec3::UnitZ();
  c.fov_deg = 20.0;
  c.width = c.height = 32;
  c.aperture_radius_mm = lens;
  c.focus_distance_mm = focus;
  s.add_camera(c);
  s.commit();
  const double Le = s.sources()[0]->luminance_cd_m2();
  solver_settings st = test::solver(solver_method::path, 32, 0);
  st.samples_per_pass = 16;
  const solver_output r = run_solver(s, st);
  const double blur = lens * (z / focus - 1.0);
  const int m = c.width;
  const double bound = test::t_bound(m, st.replicates);
  double worst = 0.0;
  for (int x = 0; x < c.width; ++x) {  // the middle row
    const int y = c.height / 2;
    double exact = 0.0;
    const int sub = 8;
    for (int i = 0; i < sub; ++i)
      for (int j = 0; j < sub; ++j) {
        const vec3 d = c.ray_direction(x + (i + 0.5) / sub, y + (j + 0.5) / sub);
        const double rho = (d * (z / d.z())).head<2>().norm();
        exact += Le * disc_overlap(blur, R, rho) / (pi * blur * blur) / (sub * sub);
      }
    const estimate& e = r.cameras[0].pixels[size_t(y * c.width + x)];
    // A pixel that no sample of the emitter reached shows no spread: one hit's worth of error.
    const double floor = Le / double(st.passes * st.samples_per_pass);
    const double zscore = (e.value - exact) / std::max(e.stderr_, floor);
    worst = std::max(worst, std::abs(zscore));
    EXPECT_LE(std::abs(zscore), bound) << "pixel " << x << ": " << e.value << " +- " << e.stderr_ << " vs " << exact;
  }
  std::printf("  thin lens: worst pixel of the middle row %.2f sigma (bound %.2f)\n", worst, bound);
  // The pinhole sees a sharp edge: the same row's middle pixel is Le either way.
  EXPECT_NEAR(r.cameras[0].pixels[size_t(16 * 32 + 16)].value, Le, 1e-9 * Le);
}

TEST(camera, luminance_meter_reads_the_projected_solid_angle_share_of_a_small_emitter) {
  // On the axis of a disc emitter of angular radius alpha, a meter of half-angle a > alpha
  // (a point aperture) reads Le sin^2(alpha) / sin^2(a): the cosine-weighted share of its cone.
  scene s;
  const double radius = 20.0, dist = 200.0;
  s.add_source(make_lambertian_disc(1.0, {0, 0, dist}, -vec3::UnitZ(), radius));
  luminance_camera m;
  m.id = "meter";
  m.kind = camera_kind::meter;
  m.look_at = vec3::UnitZ();
  m.width = m.height = 1;
  m.half_angle_deg = 10.0;
  s.add_camera(m);
  s.commit();
  const double Le = s.sources()[0]->luminance_cd_m2();
  const double sin_alpha = radius / std::hypot(radius, dist);
  const double exact = Le * sin_alpha * sin_alpha / std::pow(std::sin(deg_to_rad(10.0)), 2);
  for (solver_method method : {solver_method::path, solver_method::automatic}) {
    solver_settings st = test::solver(method, 256, 0);  // auto: the pass size adapts
    if (method == solver_method::path) st.samples_per_pass = 8;
    const solver_output r = run_solver(s, st);
    const estimate& e = r.cameras[0].mean;
    std::printf("  meter (%s): %.5g vs %.5g, bound %.3g\n", method_name(method), e.value, exact, e.error);
    // The reported bound is at 95 %; the test's own false-alarm rate needs the wider t bound.
    const double t95 = student_t_quantile(0.975, st.replicates - 1);
    EXPECT_LE(std::abs(e.value - exact), test::t_bound(1, st.replicates) / t95 * e.error)
        << method_name(method);
    EXPECT_GT(e.error, 0.0);
  }
}

}  // namespace
}  // namespace lg
