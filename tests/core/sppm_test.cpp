// SPPM with the specular depth limit and cone gathering, against closed-form luminance and
// irradiance. Per-pixel errors come from the spread of independent passes; each test uses a
// Bonferroni bound over its comparisons (tests/core/stats.h), with Student-t allowance for the
// error estimated from the passes themselves.
#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>
#include <random>
#include <set>

#include "core/integrator.h"
#include "core/kernel_estimate.h"
#include "core/shapes.h"
#include "tests/core/solver_util.h"

namespace lg {
namespace {

using test::t_bound;

// Photon merging as pbrt-v4 and the first lightguide did it (kernels only shrink), for the
// tests whose expected values assume the initial kernels bound every later one.
solver_settings base_settings(int passes, uint64_t photons_per_pass) {
  solver_settings st = test::solver(solver_method::sppm, passes, photons_per_pass);
  st.schedule = kernel_schedule::classic;
  return st;
}

luminance_camera make_camera(const vec3& pos, const vec3& at, const vec3& up, double fov, int w,
                             int h) {
  luminance_camera c;
  c.id = "cam";
  c.position = pos;
  c.look_at = at;
  c.up = up;
  c.fov_deg = fov;
  c.width = w;
  c.height = h;
  return c;
}

int add_open_surface(scene& s, const std::string& id, triangle_mesh m, int material) {
  scene_object o;
  o.id = id;
  o.role_material.assign(m.roles.size(), material);
  o.mesh = std::move(m);
  return s.add_object(std::move(o));
}

// Checks each pixel against its expected value within its replicate error.
void expect_pixels(const image_estimate& img, const std::vector<double>& expected,
                   const std::vector<bool>& use, int replicates, const std::string& what) {
  int m = 0;
  for (bool u : use) m += u;
  ASSERT_GT(m, 0);
  const double bound = t_bound(m, replicates);
  double worst = 0.0, rel = 0.0;
  for (size_t k = 0; k < img.pixels.size(); ++k) {
    if (!use[k]) continue;
    const double v = img.pixels[k].value, err = img.pixels[k].stderr_;
    rel += (v / expected[k] - 1.0) / m;
    const double z = (v - expected[k]) / std::max(err, 1e-12 * expected[k]);
    worst = std::max(worst, std::abs(z));
    EXPECT_LE(std::abs(z), bound) << what << " pixel " << k << ": " << v << " vs "
                                  << expected[k] << " +- " << err;
  }
  std::printf("  %s: %d pixels, worst deviation %.2f sigma (bound %.2f), mean relative "
              "deviation %+.4f\n", what.c_str(), m, worst, bound, rel);
  if (m != int(img.pixels.size())) return;
  // The scale: the image mean against the exact mean, with the error of the mean from the
  // spread of independent replicates (it keeps the correlation of pixels that share photons;
  // each pixel's own spread grows with an overestimate and cannot pin the scale).
  double exact = 0.0;
  for (double e : expected) exact += e / double(expected.size());
  const double tol = t_bound(1, replicates) * img.mean.stderr_ + std::abs(img.mean.bias);
  std::printf("  %s: image mean %.5g vs exact %.5g (%+.2f%%, tolerance %.2f%%: stderr %.2f%%, "
              "bias %+.2f%%, %d replicates)\n", what.c_str(), img.mean.value, exact,
              100.0 * (img.mean.value / exact - 1.0), 100.0 * tol / exact,
              100.0 * img.mean.stderr_ / exact, 100.0 * img.mean.bias / exact, replicates);
  EXPECT_LE(tol, 0.08 * exact) << what << ": too noisy to pin the scale";
  EXPECT_NEAR(img.mean.value, exact, tol) << what;
}

// --- Direct view and a plane mirror -----------------------------------------------------------

TEST(sppm, camera_sees_lambertian_emitter_as_m_over_pi) {
  scene s;
  const double flux = 1000.0, side = 100.0;
  s.add_source(make_lambertian_rect(flux, vec3::Zero(), vec3::UnitZ(), vec3::UnitY(), side, side));
  s.add_camera(make_camera({0, 0, 100}, vec3::Zero(), vec3::UnitY(), 20.0, 8, 8));
  s.commit();
  const solver_output r = run_solver(s, base_settings(4, 1000));
  const double expected = flux / (side * side * 1e-6) / pi;  // M / pi in cd/m^2
  for (double v : test::values(r.cameras[0])) EXPECT_NEAR(v, expected, 1e-9 * expected);
}

TEST(sppm, plane_mirror_seen_through_the_cone_estimator_gives_r_m_over_pi) {
  // Emitter facing down at z = 100, mirror at z = 0, camera between them looking down at 30 deg
  // incidence. With D = 1 every eye path ends at the mirror, so only cone gathering sees the
  // emitter. The radiance is uniform over every kernel, so wide, slowly shrinking kernels are
  // unbiased and quiet: the image mean pins the estimator's scale, including the projected
  // solid angle pi sin^2 cos(theta_s) of an oblique cone.
  scene s;
  const double flux = 1000.0, side = 600.0, R = 0.9;
  const int mirror = s.add_material("mirror", make_mirror(R, 0.0));
  add_open_surface(s, "mirror", make_rectangle(vec3::Zero(), vec3::UnitZ(), vec3::UnitY(), 600, 600),
                   mirror);
  s.add_source(make_lambertian_rect(flux, {0, 0, 100}, -vec3::UnitZ(), vec3::UnitY(), side, side));
  s.add_camera(make_camera({0, -50.0 * std::tan(pi / 6.0), 50}, vec3::Zero(), vec3::UnitZ(), 20.0, 6, 6));
  s.commit();
  solver_settings st = base_settings(32, 400000);
  st.max_specular_depth = 1;
  st.replicates = 16;
  st.initial_radius_mm = 20.0;
  st.initial_cone_deg = 20.0;
  st.alpha = st.alpha_cone = 0.98;
  const solver_output r = run_solver(s, st);
  const double m_over_pi = flux / (side * side * 1e-6) / pi;
  const size_t n = r.cameras[0].pixels.size();
  expect_pixels(r.cameras[0], std::vector<double>(n, R * m_over_pi), std::vector<bool>(n, true),
                st.replicates, "mirror R M/pi");
}

TEST(sppm, surface_kernels_are_clipped_to_a_narrow_strip) {
  // A Lambertian strip 4 mm wide under a uniform collimated beam has L = rho E / pi everywhere
  // on it. Kernels of 8 mm reach far past its sides: measured only on the strip, the estimate
  // stays exact (measured as full discs, it would be about 2.5x low).
  scene s;
  const double rho = 0.5, flux = 100.0, beam = 30.0, E = flux / (pi * beam * beam * 1e-6);
  const int white = s.add_material("white", make_lambertian(rho));
  add_open_surface(s, "strip", make_rectangle(vec3::Zero(), vec3::UnitZ(), vec3::UnitY(), 4.0, 40.0), white);
  s.add_source(make_collimated_disc(flux, {0, 0, 50}, -vec3::UnitZ(), beam, 0.0));
  s.add_camera(make_camera({0, 0, 100}, vec3::Zero(), vec3::UnitY(), 1.5, 4, 4));
  s.commit();
  solver_settings st = base_settings(16, 200000);
  st.replicates = 16;
  st.initial_radius_mm = 8.0;
  st.alpha = 0.98;
  const solver_output r = run_solver(s, st);
  const size_t n = r.cameras[0].pixels.size();
  expect_pixels(r.cameras[0], std::vector<double>(n, rho * E / pi), std::vector<bool>(n, true),
                st.replicates, "strip rho E/pi");
}

TEST(sppm, a_cone_wider_than_the_source_reports_its_angular_bias) {
  // A plane mirror (D = 1) shows a 10 mm disc emitter 100 mm away (5.7 degrees) to a camera
  // looking at its centre; cones of 12 degrees that do not shrink gather its light over four
  // times its solid angle and read about a quarter of R Le. Spatially the light is uniform,
  // so the estimated bias must come from the angular kernels (outer minus middle cone) and be
  // large and negative; and the bound must hold more than the noise.
  scene s;
  const double R = 0.9, flux = 10.0, radius = 10.0;
  const int mirror = s.add_material("mirror", make_mirror(R, 0.0));
  add_open_surface(s, "mirror", make_rectangle(vec3::Zero(), vec3::UnitZ(), vec3::UnitY(), 200, 200), mirror);
  s.add_source(make_lambertian_disc(flux, {0, 0, 100}, -vec3::UnitZ(), radius));
  s.add_camera(make_camera({0, 0, 50}, vec3::Zero(), vec3::UnitY(), 1.0, 2, 2));
  s.commit();
  solver_settings st = base_settings(16, 100000);
  st.replicates = 16;
  st.max_specular_depth = 1;
  st.initial_radius_mm = 2.0;
  st.initial_cone_deg = 12.0;
  st.alpha = st.alpha_cone = 0.98;
  const solver_output r = run_solver(s, st);
  const estimate& m = r.cameras[0].mean;
  const double exact = R * flux / (pi * radius * radius * 1e-6) / pi;
  std::printf("  wide cone: %.1f vs exact %.1f cd/m^2, bias %+.1f, bound %.1f\n", m.value, exact, m.bias, m.error);
  EXPECT_LT(m.value, 0.5 * exact) << "the cones should gather over more than the source";
  EXPECT_LT(m.bias, -0.5 * m.value) << "the angular bias was not estimated";
  EXPECT_GT(m.error, -m.bias);
}

// --- Square mirror tube: each pixel sees R^n M / pi after n reflections ----------------------

struct square_tube {
  double w = 40.0, len = 120.0, R = 0.9, flux = 100.0;
  vec3 camera{0.0, 0.0, 0.01};

  // Reflections of the straight (unfolded) ray from p along d before it reaches z = len.
  int crossings(const vec3& p, const vec3& d) const {
    const double t = (len - p.z()) / d.z();
    const auto count = [&](double a, double b) {
      return int(std::abs(std::floor((b + 0.5 * w) / w) - std::floor((a + 0.5 * w) / w)));
    };
    return count(p.x(), p.x() + t * d.x()) + count(p.y(), p.y() + t * d.y());
  }
  // Point of the k-th reflection (1-based) on the unfolded ray, or nothing if fewer.
  bool reflection_point(const vec3& p, const vec3& d, int k, vec3& out, int& wall_axis) const {
    std::vector<std::pair<double, int>> ts;
    for (int axis = 0; axis < 2; ++axis) {
      if (d[axis] == 0.0) continue;
      const double step = d[axis] > 0 ? 1.0 : -1.0;
      for (double plane = (std::floor((p[axis] + 0.5 * w) / w) + (step > 0 ? 1 : 0) - 0.5) * w;;
           plane += step * w) {
        const double t = (plane - p[axis]) / d[axis];
        if (p.z() + t * d.z() >= len) break;
        ts.push_back({t, axis});
      }
    }
    if (int(ts.size()) < k) return false;
    std::sort(ts.begin(), ts.end());
    out = p + ts[size_t(k - 1)].first * d;
    wall_axis = ts[size_t(k - 1)].second;
    return true;
  }
};

TEST(sppm, square_mirror_tube_pixels_see_r_to_the_n) {
  const square_tube tube;
  scene s;
  const int mirror = s.add_material("mirror", make_mirror(tube.R, 0.0));
  const double hw = 0.5 * tube.w, zc = 0.5 * tube.len;
  add_open_surface(s, "x+", make_rectangle({hw, 0, zc}, -vec3::UnitX(), vec3::UnitZ(), tube.w, tube.len), mirror);
  add_open_surface(s, "x-", make_rectangle({-hw, 0, zc}, vec3::UnitX(), vec3::UnitZ(), tube.w, tube.len), mirror);
  add_open_surface(s, "y+", make_rectangle({0, hw, zc}, -vec3::UnitY(), vec3::UnitZ(), tube.w, tube.len), mirror);
  add_open_surface(s, "y-", make_rectangle({0, -hw, zc}, vec3::UnitY(), vec3::UnitZ(), tube.w, tube.len), mirror);
  s.add_source(make_lambertian_rect(tube.flux, {0, 0, tube.len - 1e-3}, -vec3::UnitZ(),
                                    vec3::UnitY(), tube.w, tube.w));
  const luminance_camera cam = make_camera(tube.camera, {0, 0, tube.len}, vec3::UnitY(), 80.0, 24, 24);
  s.add_camera(cam);
  s.commit();

  solver_settings st = base_settings(16, 400000);
  st.max_specular_depth = 2;
  st.initial_radius_mm = 3.0;
  st.initial_cone_deg = 3.0;
  const solver_output on = run_solver(s, st);
  solver_settings st_off = st;  // without cones only direct emission remains: few photons do
  st_off.cone_gathering = false;
  st_off.passes = 2;
  st_off.photons_per_pass = 1000;
  const solver_output off = run_solver(s, st_off);

  // Expected value per pixel: average of R^n over sub-pixel rays. A pixel is tested when its
  // sub-pixel rays all make the same number of reflections n and, for n >= D, every direction
  // and position within the initial kernels at the D-th reflection leads to the same n, so the
  // (shrinking) kernel cannot mix in neighbouring n. Pixels with n < D see the emitter directly.
  const double m_over_pi = tube.flux / (tube.w * tube.w * 1e-6) / pi;
  std::vector<double> expected(size_t(cam.pixel_count())), expected_off(expected.size());
  std::vector<bool> clean(expected.size(), false);
  pcg32 rng(1, 2);
  int with_cone = 0;
  for (int k = 0; k < cam.pixel_count(); ++k) {
    std::set<int> ns;
    for (int j = 0; j < 64; ++j) {
      const vec3 d = cam.ray_direction(k % cam.width + rng.uniform(), k / cam.width + rng.uniform());
      ns.insert(tube.crossings(cam.position, d));
    }
    const vec3 dc = cam.ray_direction(k % cam.width + 0.5, k / cam.width + 0.5);
    const int n = *ns.begin();
    bool ok = ns.size() == 1;
    if (ok && n >= st.max_specular_depth) {
      vec3 p;
      int axis = 0;
      ok = tube.reflection_point(cam.position, dc, st.max_specular_depth, p, axis);
      const frame f(dc);
      const vec3 along = vec3::UnitZ(), across = axis == 0 ? vec3::UnitY() : vec3::UnitX();
      for (int j = 0; ok && j < 64; ++j) {
        const double phi = 2.0 * pi * j / 64.0;
        const double th = deg_to_rad(st.initial_cone_deg) * (j % 2 ? 1.0 : 0.5);
        const vec3 d = f.to_world(vec3(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi), std::cos(th)));
        const vec3 shift = st.initial_radius_mm * (along * std::cos(phi) + across * std::sin(phi));
        for (const vec3& q : {vec3(p + 1e-9 * d), vec3(p + shift + 1e-9 * d)})
          ok = ok && st.max_specular_depth + tube.crossings(q, d) == n;
      }
      with_cone += ok;
    }
    clean[size_t(k)] = ok;
    expected[size_t(k)] = std::pow(tube.R, n) * m_over_pi;
    expected_off[size_t(k)] = n < st.max_specular_depth ? expected[size_t(k)] : 0.0;
  }
  ASSERT_GT(with_cone, 20) << "too few pixels rely on the cone estimator";
  expect_pixels(on.cameras[0], expected, clean, st.replicates, "tube R^n M/pi");

  // Without cone gathering the light of every path longer than D is lost (pbrt-v4 SPPM): the
  // test measures how much of the image's light that is.
  double sum_on = 0.0, sum_off = 0.0, sum_exp = 0.0;
  for (size_t k = 0; k < expected.size(); ++k) {
    sum_on += on.cameras[0].pixels[k].value;
    sum_off += off.cameras[0].pixels[k].value;
    sum_exp += expected[k];
    if (clean[k]) EXPECT_NEAR(off.cameras[0].pixels[k].value, expected_off[k], 1e-9 * expected[k]);
  }
  const double lost = 1.0 - sum_off / sum_on;
  std::printf("  cone gathering off loses %.1f%% of the image's luminance (D = %d); with cones the "
              "image holds %.3f of the exact total (mixed pixels included)\n", 100.0 * lost,
              st.max_specular_depth, sum_on / sum_exp);
  ::testing::Test::RecordProperty("cone_off_energy_loss", std::to_string(lost));
  // The exact loss: light of the paths with n >= D, which cone gathering recovers.
  double exact_lost = 0.0;
  for (size_t k = 0; k < expected.size(); ++k) exact_lost += expected[k] - expected_off[k];
  std::printf("  exact share of the image carried by paths with n >= D: %.3f\n", exact_lost / sum_exp);
  // Over the clean pixels the share lost is exactly that of the paths with n >= D: the image
  // without cones is exact there (checked above), so the deviation is the cone image's, whose
  // relative error the image mean's replicate spread and bias bound.
  double on_clean = 0.0, off_clean = 0.0, exp_clean = 0.0, exp_off_clean = 0.0;
  for (size_t k = 0; k < expected.size(); ++k)
    if (clean[k]) {
      on_clean += on.cameras[0].pixels[k].value, off_clean += off.cameras[0].pixels[k].value;
      exp_clean += expected[k], exp_off_clean += expected_off[k];
    }
  const estimate& mean_on = on.cameras[0].mean;
  const double tol = (t_bound(1, st.replicates) * mean_on.stderr_ + std::abs(mean_on.bias)) / mean_on.value;
  std::printf("  clean pixels: %.4f of the light lost without cones, exact %.4f (tolerance %.4f)\n",
              1.0 - off_clean / on_clean, 1.0 - exp_off_clean / exp_clean, tol);
  EXPECT_NEAR(1.0 - off_clean / on_clean, 1.0 - exp_off_clean / exp_clean, tol);
}

// --- Closed furnaces ----------------------------------------------------------------------------

struct furnace {
  scene s;
  double m_over_pi = 0.0;
};

// Sphere of radius 100 mm emitting `flux` inward with the given wall material; camera at the
// centre. In any closed cavity with uniform emission and uniform walls the radiance is uniform.
void make_furnace(furnace& f, std::unique_ptr<material> wall, double flux, int pixels = 6) {
  const int m = f.s.add_material("wall", std::move(wall));
  triangle_mesh sphere = make_sphere(vec3::Zero(), 100.0, 48);
  const double area = surface_area(sphere);
  const int obj = add_open_surface(f.s, "sphere", std::move(sphere), m);
  f.s.add_surface_emitter(obj, -1, false, flux);  // outward winding: back = inside
  f.s.add_camera(make_camera(vec3::Zero(), {1, 0.3, 0.2}, vec3::UnitZ(), 60.0, pixels, pixels));
  f.s.commit();
  f.m_over_pi = flux / (area * 1e-6) / pi;
}

TEST(sppm, diffuse_furnace_gives_le_over_one_minus_albedo) {
  const double a = 0.5;
  furnace f;
  make_furnace(f, make_lambertian(a), 100.0);
  solver_settings st = base_settings(16, 50000);
  st.replicates = 16;
  const solver_output r = run_solver(f.s, st);
  const size_t n = r.cameras[0].pixels.size();
  expect_pixels(r.cameras[0], std::vector<double>(n, f.m_over_pi / (1.0 - a)),
                std::vector<bool>(n, true), st.replicates, "diffuse furnace");
}

TEST(sppm, mirror_furnace_gives_le_over_one_minus_r) {
  const double R = 0.8;
  furnace f;
  make_furnace(f, make_mirror(R, 0.0), 100.0);
  solver_settings st = base_settings(16, 50000);
  st.replicates = 16;
  st.max_specular_depth = 4;  // eye paths would make about 1/(1-R) = 5 bounces
  const solver_output r = run_solver(f.s, st);
  const size_t n = r.cameras[0].pixels.size();
  expect_pixels(r.cameras[0], std::vector<double>(n, f.m_over_pi / (1.0 - R)),
                std::vector<bool>(n, true), st.replicates, "mirror furnace");
}

TEST(sppm, wide_cones_in_a_mirror_furnace_are_unbiased) {
  // The radiance in a furnace is uniform, so a cone of any width gathers it exactly if its
  // measure is the projected solid angle pi sin^2 cos(theta_s): at 40 degrees the plain solid
  // angle 2 pi (1 - cos) would be 13 % larger.
  const double R = 0.5;
  furnace f;
  make_furnace(f, make_mirror(R, 0.0), 100.0);
  solver_settings st = base_settings(16, 50000);
  st.replicates = 16;
  st.max_specular_depth = 1;
  st.initial_radius_mm = 20.0;
  st.initial_cone_deg = 40.0;
  st.alpha = st.alpha_cone = 0.98;
  const solver_output r = run_solver(f.s, st);
  const size_t n = r.cameras[0].pixels.size();
  expect_pixels(r.cameras[0], std::vector<double>(n, f.m_over_pi / (1.0 - R)),
                std::vector<bool>(n, true), st.replicates, "40 deg cones");
  // A scale check that can see 13 %.
  const estimate& m = r.cameras[0].mean;
  EXPECT_LT(t_bound(1, st.replicates) * m.stderr_ + std::abs(m.bias), 0.06 * f.m_over_pi / (1.0 - R));
}

// --- Convergence rates ------------------------------------------------------------------------

// The RMSE slope the classic rule gives an unbiased (uniform) furnace over these passes: the
// mean of P passes has variance sum_p 1 / m_p / P^2, with m_p photons in pass p's kernel
// (m_p proportional to its measure, which shrinks by the rule): -alpha / 2 asymptotically.
double predicted_slope(double alpha, const std::vector<int>& passes) {
  std::vector<double> x, y;
  for (int P : passes) {
    double f = 1.0, n = 0.0, var = 0.0;
    for (int p = 0; p < P; ++p) {
      const double m = f;  // photons in the kernel, relative to the first pass
      var += 1.0 / m;
      f *= (n + alpha * m) / (n + m);
      n += alpha * m;
    }
    x.push_back(std::log(double(P)));
    y.push_back(0.5 * std::log(var / (double(P) * P)));
  }
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / double(x.size());
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / double(y.size());
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxy / sxx;
}

// Log-log slope of RMSE against passes over independent seeds, against the rule's prediction,
// with its standard error from the spread of the per-seed slopes. The bound separates the
// exponents: -1/3 (alpha 2/3), -1/4 (alpha 1/2) and -1/2 (kernels that never shrink).
void convergence_slope(furnace& f, double exact, solver_settings st, double alpha, const char* what) {
  const std::vector<int> passes = {8, 16, 32, 64, 128};
  const int seeds = 16;
  const double expected_slope = predicted_slope(alpha, passes);
  std::vector<double> slopes;
  std::vector<double> pooled(passes.size(), 0.0);
  for (int seed = 0; seed < seeds; ++seed) {
    std::vector<double> x, y;
    for (size_t i = 0; i < passes.size(); ++i) {
      st.passes = passes[i];
      st.seed = test::test_seed() + 1000 * uint64_t(seed) + uint64_t(i);
      const solver_output r = run_solver(f.s, st);
      double mse = 0.0;
      for (double v : test::values(r.cameras[0])) mse += (v - exact) * (v - exact);
      mse /= double(r.cameras[0].pixels.size());
      pooled[i] += mse / seeds;
      x.push_back(std::log(double(passes[i])));
      y.push_back(0.5 * std::log(mse));
    }
    const double mx = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
    const double my = std::accumulate(y.begin(), y.end(), 0.0) / y.size();
    double sxy = 0.0, sxx = 0.0;
    for (size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
    slopes.push_back(sxy / sxx);
  }
  const double mean = std::accumulate(slopes.begin(), slopes.end(), 0.0) / seeds;
  double var = 0.0;
  for (double s : slopes) var += (s - mean) * (s - mean);
  const double se = std::sqrt(var / (seeds - 1) / seeds);
  const double tol = t_bound(1, seeds) * se;
  std::printf("  %s: RMSE slope %.3f +- %.3f (rule %.3f, tolerance %.3f); RMSE", what, mean, se,
              expected_slope, tol);
  for (size_t i = 0; i < passes.size(); ++i) std::printf(" %d:%.4g", passes[i], std::sqrt(pooled[i]) / exact);
  std::printf(" (relative)\n");
  ::testing::Test::RecordProperty(std::string(what) + "_slope", std::to_string(mean));
  EXPECT_LT(tol, 0.06) << what << ": too few seeds to tell the exponents apart";
  EXPECT_NEAR(mean, expected_slope, tol) << what;
}

TEST(sppm, surface_kernel_rmse_falls_as_passes_to_minus_one_third) {
  const double a = 0.5;
  furnace f;
  make_furnace(f, make_lambertian(a), 100.0, 12);  // pixels apart by more than a kernel
  solver_settings st = base_settings(8, 2000);
  // A kernel well inside the sphere's facets, so its measure follows the rule from the start.
  st.initial_radius_mm = 3.0;
  convergence_slope(f, f.m_over_pi / (1.0 - a), st, st.alpha, "surface");
}

TEST(sppm, cone_kernel_rmse_falls_as_passes_to_minus_one_quarter) {
  const double R = 0.5;
  furnace f;
  make_furnace(f, make_mirror(R, 0.0), 100.0, 12);
  solver_settings st = base_settings(8, 2000);
  st.max_specular_depth = 1;
  st.initial_radius_mm = 6.0;  // a cone keeps a quarter of the photons: 4x the disc
  st.initial_cone_deg = 30.0;
  convergence_slope(f, f.m_over_pi / (1.0 - R), st, st.alpha_cone, "cone");
}

// --- The classic shrink rule -----------------------------------------------------------------

// Median over pixels of r_P^2 / r_0^2 (or its cone measure r^2 s) after P passes of the progressive
// rule r^2 <- r^2 (N + a M) / (N + M), N <- N + a M, simulated with Poisson counts M of mean
// m1 (r / r0)^2 per pass: the reference and its spread for one pixel.
std::pair<double, double> simulated_shrink(double m1, double alpha, int passes, bool cone) {
  std::mt19937_64 rng(test::test_seed());
  std::vector<double> out;
  for (int run = 0; run < 400; ++run) {
    double f = 1.0, n = 0.0;
    for (int p = 0; p < passes; ++p) {
      const double mean = m1 * f;  // photons in the kernel scale with its measure
      const double m = double(std::poisson_distribution<int>(mean)(rng));
      if (m <= 0.0) continue;
      f *= (n + alpha * m) / (n + m);
      n += alpha * m;
    }
    out.push_back(f);
  }
  const double mu = std::accumulate(out.begin(), out.end(), 0.0) / double(out.size());
  double var = 0.0;
  for (double v : out) var += (v - mu) * (v - mu) / double(out.size() - 1);
  return {mu, std::sqrt(var)};
}

TEST(sppm, classic_kernels_shrink_by_the_progressive_rule) {
  // Surface kernels in a diffuse furnace (r^2 shrinks by f), cone kernels in a mirror furnace
  // (r^2 and sin^2 each by sqrt f, their product by f): the measures after P passes against the
  // rule simulated with the expected photon counts. alpha = 1 would never shrink (ratio 1);
  // the ratios for alpha 2/3 and 1/2 at 48 passes are 0.19 and 0.07.
  const int passes = 48;
  const uint64_t photons = 20000;
  for (const bool cone : {false, true}) {
    const double alpha = cone ? 0.5 : 2.0 / 3.0, albedo = 0.5;
    furnace f;
    make_furnace(f, cone ? make_mirror(albedo, 0.0) : make_lambertian(albedo), 100.0);
    solver_settings st = base_settings(passes, photons);
    st.initial_radius_mm = 30.0;
    st.initial_cone_deg = 30.0;
    if (cone) st.max_specular_depth = 1;
    const solver_output r = run_solver(f.s, st);
    // Expected photons in the first kernel: the walls see 1 / (1 - albedo) hits per photon,
    // uniformly; a cone keeps the share pi sin^2 / pi of a cosine-distributed arrival.
    const double sphere = 4.0 * pi * 100.0 * 100.0;
    double m1 = double(photons) / (1.0 - albedo) * pi * 30.0 * 30.0 / sphere;
    if (cone) m1 *= std::pow(std::sin(deg_to_rad(30.0)), 2);
    const auto [want, spread] = simulated_shrink(m1, alpha, passes, cone);
    const double r2_ratio = std::pow(r.final_radius_mm / r.initial_radius_mm, 2);
    double measure = r2_ratio;
    if (cone) measure *= std::pow(std::sin(deg_to_rad(r.final_cone_deg)) / std::sin(deg_to_rad(r.initial_cone_deg)), 2);
    std::printf("  %s: r^2%s ratio after %d passes %.4f, rule %.4f +- %.4f (m1 %.0f photons)\n",
                cone ? "cone" : "surface", cone ? " sin^2" : "", passes, measure, want, spread, m1);
    // A pixel's ratio against the simulated one's spread (the median over pixels spreads less).
    EXPECT_NEAR(measure, want, test::z_bound(2) * spread + 1e-3 * want) << (cone ? "cone" : "surface");
    if (cone) EXPECT_NEAR(r2_ratio, std::sqrt(want), test::z_bound(2) * spread + 1e-3) << "even split";
  }
}

// --- Detectors: SPPM irradiance against the exact irradiance of a point source ---------------

using test::rect_solid_angle;

TEST(sppm, detector_irradiance_under_a_point_source_is_exact) {
  // E averaged over a cell is I * (solid angle of the cell) / (cell area): an analytic answer
  // for every cell, edge and corner cells included, where a kernel that is not clipped to the
  // detector would lose up to half (three quarters) of its measure.
  scene s;
  const irradiance_detector d = test::square_floor(400.0, 8);
  s.add_detector(d);
  const double flux = 1000.0, h = 100.0, I = flux / (4.0 * pi);
  s.add_source(make_point_source(flux, {0, 0, h}));
  s.commit();
  solver_settings st = base_settings(32, 50000);
  st.replicates = 16;
  const solver_output r = run_solver(s, st);
  const int cells = d.cell_count();
  const double bound = t_bound(cells + 1, st.replicates);
  double worst = 0.0, edge_dev = 0.0, edge_exact = 0.0;
  for (int k = 0; k < cells; ++k) {
    const int i = k % d.nx, j = k / d.nx;
    const double exact = test::point_source_cell_lux(d, k, I, h);
    const estimate& e = r.detectors[0].cells.pixels[size_t(k)];
    const double tol = bound * e.stderr_ + std::abs(e.bias);
    worst = std::max(worst, std::abs(e.value - exact) / tol);
    EXPECT_NEAR(e.value, exact, tol) << "cell " << k;
    if (i == 0 || j == 0 || i == d.nx - 1 || j == d.ny - 1) edge_dev += e.value - exact, edge_exact += exact;
  }
  const double exact_flux = I * rect_solid_angle(-200, 200, -200, 200, h);
  const estimate& f = r.detectors[0].flux_lm;
  const double ftol = test::t_bound(1, st.replicates) * f.stderr_ + std::abs(f.bias);
  std::printf("  detector: worst cell at %.2f of its tolerance; edge cells %+.2f%%; flux %.3f vs "
              "exact %.3f lm (tolerance %.3f)\n", worst, 100.0 * edge_dev / edge_exact, f.value,
              exact_flux, ftol);
  EXPECT_LT(ftol, 0.03 * exact_flux) << "too noisy to pin the flux";
  EXPECT_NEAR(f.value, exact_flux, ftol);
  EXPECT_TRUE(r.photons.ledger.closes());
}

TEST(sppm, detector_kernels_are_clipped_to_the_detector_edges) {
  // A collimated beam wider than the detector lights it uniformly: E = flux / beam area in every
  // cell. Kernels of 8 mm on 25 mm cells reach over the edges; measured only where they overlap
  // the detector, the edge cells and the flux stay exact (unclipped, the flux would be 3.4 % low
  // per axis).
  scene s;
  const irradiance_detector d = test::square_floor(100.0, 4);
  s.add_detector(d);
  const double flux = 100.0, beam = 75.0, E = flux / (pi * beam * beam * 1e-6);
  s.add_source(make_collimated_disc(flux, {0, 0, 50}, -vec3::UnitZ(), beam, 0.0));
  s.commit();
  solver_settings st = base_settings(32, 100000);
  st.replicates = 16;
  st.initial_radius_mm = 8.0;
  st.alpha = 0.98;
  const solver_output r = run_solver(s, st);
  const double bound = t_bound(d.cell_count() + 1, st.replicates);
  for (int k = 0; k < d.cell_count(); ++k) {
    const estimate& e = r.detectors[0].cells.pixels[size_t(k)];
    EXPECT_NEAR(e.value, E, bound * e.stderr_ + std::abs(e.bias) + 1e-9 * E) << "cell " << k;
  }
  const estimate& f = r.detectors[0].flux_lm;
  const double exact = E * d.width * d.height * 1e-6;
  const double tol = bound * f.stderr_ + std::abs(f.bias) + 1e-9 * exact;
  std::printf("  uniform beam: flux %.4f vs exact %.4f lm (tolerance %.4f)\n", f.value, exact, tol);
  EXPECT_LT(tol, 0.01 * exact) << "too noisy to see the edges";
  EXPECT_NEAR(f.value, exact, tol);
}

TEST(sppm, results_do_not_depend_on_thread_count) {
  furnace f;
  make_furnace(f, make_mirror(0.7, 0.2), 100.0);
  solver_settings st = base_settings(4, 5000);
  st.max_specular_depth = 3;
  st.threads = 1;
  const solver_output a = run_solver(f.s, st);
  for (int threads : {2, 3, 7}) {
    st.threads = threads;
    const solver_output b = run_solver(f.s, st);
    EXPECT_EQ(test::values(a.cameras[0]), test::values(b.cameras[0])) << threads << " threads";
    EXPECT_EQ(test::errors(a.cameras[0]), test::errors(b.cameras[0])) << threads << " threads";
    EXPECT_EQ(a.photons.ledger.emitted, b.photons.ledger.emitted);
    EXPECT_EQ(a.photons.ledger.absorbed_surface, b.photons.ledger.absorbed_surface);
  }
}

TEST(sppm, disc_rect_overlap_matches_closed_forms) {
  EXPECT_NEAR(disc_rect_overlap(0, 0, 1, -5, 5, -5, 5), pi, 1e-12);
  EXPECT_NEAR(disc_rect_overlap(0, 0, 1, 0, 5, -5, 5), 0.5 * pi, 1e-6);   // half disc
  EXPECT_NEAR(disc_rect_overlap(0, 0, 1, 0, 5, 0, 5), 0.25 * pi, 1e-6);   // quarter disc
  EXPECT_NEAR(disc_rect_overlap(0, 0, 2, -1, 1, -1, 1), 4.0, 1e-6);       // square inside disc
  // Circular segment: disc cut by the line x = 0.5.
  const double seg = std::acos(0.5) - 0.5 * std::sqrt(0.75);
  EXPECT_NEAR(disc_rect_overlap(0, 0, 1, 0.5, 5, -5, 5), seg, 1e-6);
  EXPECT_EQ(disc_rect_overlap(0, 0, 1, 2, 3, -5, 5), 0.0);
}

}  // namespace
}  // namespace lg
