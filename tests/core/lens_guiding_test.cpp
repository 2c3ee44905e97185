// Guided lens sampling (core/primary_guide.h): the guide's densities against their definition
// (chi-square of warped points, the density a warped point reports, the uniform share, the
// pooling over neighbours, the pixels it must leave uniform, its saved state), and guided camera
// runs of a small emitter seen out of focus through a thin lens against the exact image mean,
// with errors from independent runs: unbiased, less noisy than uniform lens samples, and the
// same for any thread count and after a resume.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/integrator.h"
#include "core/primary_guide.h"
#include "core/rng.h"
#include "core/shapes.h"
#include "tests/core/solver_util.h"

namespace lg {
namespace {

constexpr int G = 16;  // bins per axis for images of up to 16384 pixels
constexpr int n_cells = G * G;

// Records `hits` samples of value v in cell c and `misses` samples of value 0 at pixel k.
void feed(primary_guide& g, size_t k, int cell, double v, int hits, int misses) {
  for (int i = 0; i < hits; ++i) g.record(k, cell, v);
  for (int i = 0; i < misses; ++i) g.record(k, 0, 0.0);
}

// The density the header defines for pooled sums s (cells) from `hits` samples that found light.
std::vector<double> expected_cells(const std::vector<double>& s, double hits) {
  std::vector<double> b(n_cells, 0.0);
  double total = 0.0;
  for (int y = 0; y < G; ++y)
    for (int x = 0; x < G; ++x) {
      double v = s[size_t(y * G + x)];
      if (x > 0) v += s[size_t(y * G + x - 1)];
      if (x + 1 < G) v += s[size_t(y * G + x + 1)];
      if (y > 0) v += s[size_t((y - 1) * G + x)];
      if (y + 1 < G) v += s[size_t((y + 1) * G + x)];
      b[size_t(y * G + x)] = v;
      total += v;
    }
  const double a = std::max(primary_guide::a_min, primary_guide::hits_half / (primary_guide::hits_half + hits));
  for (double& v : b) v = a / n_cells + (1.0 - a) * v / total;
  return b;
}

TEST(primary_guide, warped_points_follow_the_defined_density) {
  primary_guide g({{1, 1}});
  ASSERT_TRUE(g.active());
  ASSERT_EQ(g.bins(), G);
  // Two spots of different brightness, 40 of 1000 samples lit.
  std::vector<double> s(n_cells, 0.0);
  feed(g, 0, 5 * G + 7, 2.0, 30, 0);
  feed(g, 0, 12 * G + 0, 5.0, 10, 960);
  s[5 * G + 7] = 60.0;
  s[12 * G + 0] = 50.0;
  g.rebuild();
  ASSERT_TRUE(g.guided(0));
  const std::vector<double> p = expected_cells(s, 40.0);
  // i.i.d. uniform inputs: cell counts (chi-square over 256 cells), the reported density and
  // cell of every point, and the position inside the cell (uniform: chi-square of quarters).
  pcg32 rng(7, 11);
  const int N = 400000;
  std::vector<double> count(n_cells, 0.0), quarter(4, 0.0);
  double inv_pdf = 0.0, inv_pdf2 = 0.0;
  for (int i = 0; i < N; ++i) {
    const primary_guide::warped w = g.warp(0, rng.uniform(), rng.uniform());
    const int cx = int(w.a * G), cy = int(w.b * G);
    ASSERT_EQ(w.cell, cy * G + cx);
    ASSERT_NEAR(w.pdf, p[size_t(w.cell)] * n_cells, 1e-5 * w.pdf);
    count[size_t(w.cell)] += 1.0;
    const double fx = w.a * G - cx, fy = w.b * G - cy;
    quarter[size_t((fx < 0.5 ? 0 : 1) + (fy < 0.5 ? 0 : 2))] += 1.0;
    inv_pdf += 1.0 / w.pdf;
    inv_pdf2 += 1.0 / (w.pdf * w.pdf);
  }
  double chi2 = 0.0;
  for (int c = 0; c < n_cells; ++c) chi2 += std::pow(count[size_t(c)] - N * p[size_t(c)], 2) / (N * p[size_t(c)]);
  // 255 dof: mean 255, sd 22.6; 6 sd.
  EXPECT_LT(chi2, 255.0 + 6.0 * 22.6) << "cell counts do not follow the density";
  double chi2q = 0.0;
  for (double q : quarter) chi2q += std::pow(q - N / 4.0, 2) / (N / 4.0);
  EXPECT_LT(chi2q, 25.0) << "points are not uniform inside their cells (3 dof)";
  // E[1/p] = 1: the reported density integrates to one.
  const double m = inv_pdf / N, sd = std::sqrt((inv_pdf2 / N - m * m) / N);
  EXPECT_NEAR(m, 1.0, 5.0 * sd);
}

TEST(primary_guide, never_gives_a_cell_less_than_the_uniform_share) {
  primary_guide g({{1, 1}});
  feed(g, 0, 100, 1.0, 5000, 100000);  // a sure spot: the uniform share is a_min
  g.rebuild();
  pcg32 rng(3, 5);
  double lowest = 1e300;
  for (int i = 0; i < 200000; ++i) lowest = std::min(lowest, g.warp(0, rng.uniform(), rng.uniform()).pdf);
  EXPECT_NEAR(lowest, primary_guide::a_min, 1e-6);
  // Far from the spot every cell has exactly the uniform share.
  EXPECT_NEAR(g.warp(0, 0.01, 0.99).pdf, primary_guide::a_min, 1e-6);
}

TEST(primary_guide, pixels_pool_their_neighbours_light_only) {
  // 5 x 5 pixels; light only at pixel (1, 1). Its neighbours (0..2, 0..2) are guided towards
  // the same spot, pixels two away are not; the share of hits is that of the pooled samples.
  primary_guide g({{5, 5}});
  for (size_t k = 0; k < 25; ++k) feed(g, k, 0, 0.0, 0, 100);
  feed(g, 1 * 5 + 1, 9 * G + 9, 1.0, 50, 0);
  g.rebuild();
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) {
      const size_t k = size_t(y * 5 + x);
      const bool near = x <= 2 && y <= 2;
      EXPECT_EQ(g.guided(k), near) << "pixel " << x << "," << y;
      if (near) {
        // The pooled sums hold pixel (1, 1)'s spot alone; its 50 hits are under a quarter of
        // the pooled samples (at least 4 pixels x 100 misses).
        std::vector<double> s(n_cells, 0.0);
        s[9 * G + 9] = 50.0;
        const std::vector<double> p = expected_cells(s, 50.0);
        EXPECT_NEAR(g.warp(k, (9 + 0.5) / G, (9 + 0.5) / G).pdf, p[9 * G + 9] * n_cells, 1e-4);
      } else {
        EXPECT_EQ(g.warp(k, 0.3, 0.7).pdf, 1.0);
        EXPECT_EQ(g.warp(k, 0.3, 0.7).a, 0.3);
      }
    }
}

TEST(primary_guide, leaves_pixels_that_mostly_find_light_uniform) {
  // A quarter of the samples lit: guiding could gain at most 4x; the density stays uniform,
  // and a pixel guided before becomes uniform again.
  primary_guide g({{2, 1}});
  feed(g, 0, 17, 1.0, 25, 75);
  feed(g, 1, 17, 1.0, 25, 75);  // pooled over both pixels: 50 of 200
  g.rebuild();
  EXPECT_FALSE(g.guided(0));
  EXPECT_FALSE(g.guided(1));
  primary_guide h({{1, 1}});
  feed(h, 0, 17, 1.0, 24, 76);  // 24 %: guided
  h.rebuild();
  EXPECT_TRUE(h.guided(0));
  feed(h, 0, 17, 1.0, 100, 0);  // now 124 of 200
  h.rebuild();
  EXPECT_FALSE(h.guided(0));
  EXPECT_EQ(h.warp(0, 0.25, 0.5).pdf, 1.0);
  // A pixel that never found light keeps the uniform density.
  primary_guide dark({{1, 1}});
  feed(dark, 0, 0, 0.0, 0, 1000);
  dark.rebuild();
  EXPECT_FALSE(dark.guided(0));
}

TEST(primary_guide, state_round_trips_and_refuses_damage) {
  primary_guide g({{3, 2}});
  feed(g, 4, 33, 2.5, 10, 200);
  g.rebuild();
  feed(g, 4, 34, 1.5, 3, 50);
  primary_guide h({{3, 2}});
  h.restore(g.state());
  EXPECT_EQ(h.state(), g.state());
  for (double a : {0.1, 0.5, 0.9}) {
    EXPECT_EQ(h.warp(4, a, 0.2).pdf, g.warp(4, a, 0.2).pdf);
    EXPECT_EQ(h.warp(4, a, 0.2).a, g.warp(4, a, 0.2).a);
  }
  primary_guide other({{2, 2}});
  EXPECT_THROW(other.restore(g.state()), std::invalid_argument);
  std::vector<double> bad = g.state();
  bad[3 + 4 * n_cells + 33] = -1.0;  // a negative sum (after the size, next rebuild and epoch)
  EXPECT_THROW(h.restore(bad), std::invalid_argument);
  bad = g.state();
  bad.back() = 7.0;  // a row probability above one
  EXPECT_THROW(h.restore(bad), std::invalid_argument);
  // Too many pixels for the memory budget: nothing is guided, warps are the identity.
  primary_guide huge({{1024, 1024}});
  EXPECT_FALSE(huge.active());
  EXPECT_EQ(huge.warp(0, 0.4, 0.6).pdf, 1.0);
}

TEST(primary_guide, rebuilds_when_the_samples_double_with_a_new_scramble_each_time) {
  primary_guide g({{1, 1}});
  feed(g, 0, 40, 1.0, 5, 95);
  const uint64_t seed = 77;
  EXPECT_EQ(g.epoch_seed(seed), seed) << "before any density, the samples' own sequence";
  EXPECT_FALSE(g.rebuild_if_due(double(primary_guide_first) - 1.0));
  EXPECT_FALSE(g.guided(0));
  EXPECT_TRUE(g.rebuild_if_due(double(primary_guide_first)));
  EXPECT_TRUE(g.guided(0));
  const uint64_t first = g.epoch_seed(seed);
  EXPECT_NE(first, seed);
  EXPECT_FALSE(g.rebuild_if_due(2.0 * primary_guide_first - 1.0));
  EXPECT_EQ(g.epoch_seed(seed), first);
  EXPECT_TRUE(g.rebuild_if_due(2.0 * primary_guide_first));
  EXPECT_NE(g.epoch_seed(seed), first);
  EXPECT_NE(g.epoch_seed(seed), seed);
  // The schedule is part of the state.
  primary_guide h({{1, 1}});
  h.restore(g.state());
  EXPECT_EQ(h.epoch_seed(seed), g.epoch_seed(seed));
  EXPECT_FALSE(h.rebuild_if_due(4.0 * primary_guide_first - 1.0));
  EXPECT_TRUE(h.rebuild_if_due(4.0 * primary_guide_first));
}

// --- Guided camera runs ----------------------------------------------------------------------------

// A disc emitter of radius R at z, a camera at the origin with a lens of radius L focused at f:
// a lens point u and focus point F reach P = u + (F - u) z / f, so the focus points that see
// the emitter from u form a disc of radius R f / z. Every lens point sees it whole inside the
// field, so the image mean is exactly Le pi (R f / z)^2 / (2 f tan(fov / 2))^2. A pixel sees it
// through a disc of radius R f / (z - f) of its lens (R = 2: 4 % of the lens).
struct lens_scene {
  static constexpr double R = 2.0, z = 300.0, lens = 5.0, focus = 100.0, fov = 6.0;
  static constexpr int pixels = 16;
  scene s;
  double Le = 0.0, exact_mean = 0.0;
  lens_scene() {
    s.add_source(make_lambertian_disc(1.0, {0, 0, z}, -vec3::UnitZ(), R));
    luminance_camera c;
    c.id = "cam";
    c.look_at = vec3::UnitZ();
    c.fov_deg = fov;
    c.width = c.height = pixels;
    c.aperture_radius_mm = lens;
    c.focus_distance_mm = focus;
    s.add_camera(c);
    s.commit();
    Le = s.sources()[0]->luminance_cd_m2();
    const double field = 2.0 * focus * std::tan(0.5 * deg_to_rad(fov));
    exact_mean = Le * pi * std::pow(R * focus / z, 2) / (field * field);
  }
};

solver_settings lens_settings(solver_method m, bool guiding, uint64_t seed) {
  solver_settings st = test::solver(m, 32, 0);  // auto: photons adapted by the program
  st.samples_per_pass = 32;  // path: 1024 samples per pixel
  st.guiding = guiding;
  st.seed = seed;
  return st;
}

TEST(lens_guiding, guided_images_are_unbiased_and_less_noisy) {
  const lens_scene L;
  ASSERT_GT(L.exact_mean, 0.0);
  for (const solver_method m : {solver_method::path, solver_method::automatic}) {
    const std::string what = method_name(m);
    const int runs = 16;
    std::vector<double> mean(2, 0.0), mean2(2, 0.0), pixel_var(2, 0.0);
    std::vector<std::vector<double>> sum(2), sum2(2);
    for (int guided = 0; guided < 2; ++guided) {
      sum[size_t(guided)].assign(size_t(lens_scene::pixels * lens_scene::pixels), 0.0);
      sum2[size_t(guided)] = sum[size_t(guided)];
      for (int i = 0; i < runs; ++i) {
        const solver_output r = run_solver(L.s, lens_settings(m, guided != 0, test::test_seed() + 1000 * uint64_t(i)));
        const double v = r.cameras[0].mean.value;
        mean[size_t(guided)] += v / runs;
        mean2[size_t(guided)] += v * v / runs;
        for (size_t k = 0; k < r.cameras[0].pixels.size(); ++k) {
          sum[size_t(guided)][k] += r.cameras[0].pixels[k].value;
          sum2[size_t(guided)][k] += std::pow(r.cameras[0].pixels[k].value, 2);
        }
      }
      for (size_t k = 0; k < sum[size_t(guided)].size(); ++k) {
        const double mk = sum[size_t(guided)][k] / runs;
        pixel_var[size_t(guided)] += (sum2[size_t(guided)][k] / runs - mk * mk) * runs / (runs - 1);
      }
    }
    for (int guided = 0; guided < 2; ++guided) {
      const double m0 = mean[size_t(guided)];
      const double sd = std::sqrt((mean2[size_t(guided)] - m0 * m0) * runs / (runs - 1) / runs);
      const double z = (m0 - L.exact_mean) / sd;
      std::printf("  %s %s: image mean %.5f +- %.5f (exact %.5f, %+.2f sigma); summed pixel variance %.4g\n",
                  what.c_str(), guided ? "guided" : "uniform", m0, sd, L.exact_mean, z,
                  pixel_var[size_t(guided)]);
      // Student t, 15 dof, two-sided 1e-4 (about 5.2).
      EXPECT_LT(std::abs(z), test::t_bound(1, runs)) << what << (guided ? " guided" : " uniform");
    }
    // The guide must earn its place: measured 0.57 (path, 1024 samples) and 0.53 (auto).
    EXPECT_LT(pixel_var[1], 0.7 * pixel_var[0]) << what << ": guiding does not reduce the noise";
  }
}

// The rod of examples/bench/rod_small_led_lens.json (a 1 mm LED behind a 500 mm PMMA rod seen
// through a lens of radius 2 mm): each pixel sees the LED through about six spots of its lens,
// a fraction of a millimetre across. Guided and uniform image means from independent runs
// agree. (Guided samples drawn from the stratified sequence that taught the guide, instead of
// a new scramble, came out 1-2 % high here: a stratified point avoids where earlier ones fell.)
TEST(lens_guiding, guided_rod_images_agree_with_uniform_ones) {
  scene s;
  const int pmma = s.add_material("pmma", make_dielectric(1.49, 0.0));
  scene_object o;
  o.id = "rod";
  o.mesh = make_box({0, 0, 250}, {5, 5, 500});
  o.role_material.assign(o.mesh.roles.size(), pmma);
  o.medium = pmma;
  s.add_object(std::move(o));
  s.add_source(make_lambertian_disc(0.0024674011, {0, 0, 500.2}, -vec3::UnitZ(), 0.5));
  luminance_camera c;
  c.id = "eye";
  c.position = {0, 0, -100};
  c.look_at = vec3::Zero();
  c.fov_deg = 4.0;
  c.width = c.height = 32;
  c.aperture_radius_mm = 2.0;
  c.focus_distance_mm = 100.0;
  s.add_camera(c);
  s.commit();
  const int runs = 8;
  double m[2] = {0, 0}, m2[2] = {0, 0};
  for (int guided = 0; guided < 2; ++guided)
    for (int i = 0; i < runs; ++i) {
      solver_settings st = test::solver(solver_method::path, 128, 0);
      st.samples_per_pass = 2;
      st.guiding = guided != 0;
      st.seed = test::test_seed() + 7919 * uint64_t(i);
      const double v = run_solver(s, st).cameras[0].mean.value;
      m[guided] += v / runs;
      m2[guided] += v * v / runs;
    }
  const double var0 = (m2[0] - m[0] * m[0]) / (runs - 1), var1 = (m2[1] - m[1] * m[1]) / (runs - 1);
  const double z = (m[1] - m[0]) / std::sqrt(var0 + var1);
  std::printf("  rod through a lens: uniform %.4f, guided %.4f cd/m^2 (%+.2f sigma; run sd %.4f, %.4f)\n",
              m[0], m[1], z, std::sqrt(var0 * runs), std::sqrt(var1 * runs));
  // Welch with about 14 dof; two-sided 1e-4.
  EXPECT_LT(std::abs(z), test::t_bound(1, 15));
}

// One pixel, no neighbours to pool: its guide learns from its own stratified sequences only,
// where drawing guided samples from the sequence that taught the guide biases them most (by
// +0.5 % here, 2 sigma of this test: the statistics cannot pin that down cheaply). The mean of
// many guided runs against that of as many uniform ones. (This single compact spot is where
// guiding costs: stratified uniform samples resolve it, and the guided runs spread 1.4x more.)
TEST(lens_guiding, a_lone_pixel_guided_by_its_own_samples_stays_unbiased) {
  scene s;
  s.add_source(make_lambertian_disc(1.0, {0, 0, 300}, -vec3::UnitZ(), 2.0));
  luminance_camera c;
  c.id = "cam";
  c.look_at = vec3::UnitZ();
  c.fov_deg = 1.0;
  c.width = c.height = 1;
  c.aperture_radius_mm = 5.0;
  c.focus_distance_mm = 100.0;
  s.add_camera(c);
  s.commit();
  const int runs = 128;
  double m[2] = {0, 0}, m2[2] = {0, 0};
  for (int guided = 0; guided < 2; ++guided)
    for (int i = 0; i < runs; ++i) {
      solver_settings st = test::solver(solver_method::path, 256, 0);
      st.samples_per_pass = 16;
      st.replicates = 2;
      st.threads = 1;
      st.guiding = guided != 0;
      st.seed = test::test_seed() + 104729 * uint64_t(i);
      const double v = run_solver(s, st).cameras[0].mean.value;
      m[guided] += v / runs;
      m2[guided] += v * v / runs;
    }
  const double var0 = (m2[0] - m[0] * m[0]) / (runs - 1), var1 = (m2[1] - m[1] * m[1]) / (runs - 1);
  const double z = (m[1] - m[0]) / std::sqrt(var0 + var1);
  std::printf("  lone pixel: uniform %.4f, guided %.4f cd/m^2 (%+.2f sigma; run sd %.4f, %.4f)\n", m[0],
              m[1], z, std::sqrt(var0 * runs), std::sqrt(var1 * runs));
  EXPECT_LT(std::abs(z), test::t_bound(1, 128));
}

TEST(lens_guiding, guided_runs_resume_exactly_and_ignore_the_thread_count) {
  const lens_scene L;
  for (const solver_method m : {solver_method::path, solver_method::automatic}) {
    const std::string what = method_name(m);
    solver_settings st = lens_settings(m, true, test::test_seed());
    st.passes = 24;
    st.replicates = 4;
    std::vector<std::pair<int, std::string>> saved;
    run_control c;
    c.checkpoint_every = 16;  // after the guide's first densities
    c.checkpoint = [&](const std::string& state, int done) { saved.emplace_back(done, state); };
    const solver_output whole = make_integrator(L.s, st)->run(c);
    ASSERT_EQ(saved.size(), 1u) << what;
    auto resumed = make_integrator(L.s, st);
    resumed->restore(saved[0].second);
    const solver_output rest = resumed->run(run_control{});
    solver_settings one = st;
    one.threads = 1;
    const solver_output single = run_solver(L.s, one);
    one.threads = 3;
    const solver_output three = run_solver(L.s, one);
    for (size_t k = 0; k < whole.cameras[0].pixels.size(); ++k) {
      EXPECT_EQ(rest.cameras[0].pixels[k].value, whole.cameras[0].pixels[k].value) << what << " resumed, pixel " << k;
      EXPECT_EQ(single.cameras[0].pixels[k].value, whole.cameras[0].pixels[k].value) << what << " 1 thread, pixel " << k;
      EXPECT_EQ(three.cameras[0].pixels[k].value, whole.cameras[0].pixels[k].value) << what << " 3 threads, pixel " << k;
    }
    // Guiding changed the samples (else the test above says nothing about its state).
    solver_settings plain = st;
    plain.guiding = false;
    const solver_output u = run_solver(L.s, plain);
    int differ = 0;
    for (size_t k = 0; k < u.cameras[0].pixels.size(); ++k)
      differ += u.cameras[0].pixels[k].value != whole.cameras[0].pixels[k].value;
    EXPECT_GT(differ, 50) << what;
  }
}

}  // namespace
}  // namespace lg
