// Density-estimation kernels (core/kernel_estimate.h) and their clipping to surface patches
// (core/surface_regions.h), as pure functions against exact answers: the nested bins and their
// measures, the bias factor from the order of the bias, the adaptive bandwidth rule (its
// envelope, its bounded steps and the bias-variance balance), the classic rule, and the area of
// a kernel disc clipped to a patch against closed forms.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "core/kernel_estimate.h"
#include "core/surface_regions.h"

namespace lg {
namespace {

// --- Nested bins and their measures -------------------------------------------------------------

TEST(kernel_estimate, nested_bins_split_at_half_and_double_the_bandwidth) {
  const double r2 = 4.0, s = 0.01;
  struct row {
    double f;  // d2 / r2 (or sin2 / s)
    int level; // -1: outside the outer kernel
  };
  const row rows[] = {{0.0, 0}, {0.49, 0}, {0.5, 1}, {0.75, 1}, {0.99, 1}, {1.0, 2},
                      {1.1, 2}, {1.3, 2},  {1.6, 2}, {1.99, 2}, {2.0, -1}, {3.0, -1}};
  for (const row& r : rows) {
    int j = -7, k = -7;
    // Spatial level, the angle in the innermost cone; then the angular level at d2 = 0.
    const bool in_s = kernel_bin(r.f * r2, r2, 0.0, s, j, k);
    EXPECT_EQ(in_s, r.level >= 0) << "d2 = " << r.f << " r2";
    if (in_s) {
      EXPECT_EQ(j, r.level) << "spatial level at d2 = " << r.f << " r2";
      EXPECT_EQ(k, 0);
    }
    const bool in_a = kernel_bin(0.0, r2, r.f * s, s, j, k);
    EXPECT_EQ(in_a, r.level >= 0) << "sin2 = " << r.f << " s";
    if (in_a) {
      EXPECT_EQ(k, r.level) << "angular level at sin2 = " << r.f << " s";
      EXPECT_EQ(j, 0);
    }
  }
  EXPECT_EQ(kernel_level_factor(0), 0.5);
  EXPECT_EQ(kernel_level_factor(1), 1.0);
  EXPECT_EQ(kernel_level_factor(2), 2.0);
}

TEST(kernel_estimate, tally_sums_bins_and_measures_kernels_relative_to_the_middle_one) {
  double bin[kernel_levels][kernel_levels];
  for (int j = 0; j < kernel_levels; ++j)
    for (int k = 0; k < kernel_levels; ++k) bin[j][k] = std::ldexp(1.0, 3 * j + k);  // distinct bits
  kernel_tally t;
  t.accumulate_bins(bin);
  for (int J = 0; J < kernel_levels; ++J)
    for (int K = 0; K < kernel_levels; ++K) {
      double want = 0.0;
      for (int j = 0; j <= J; ++j)
        for (int k = 0; k <= K; ++k) want += std::ldexp(1.0, 3 * j + k);
      EXPECT_EQ(t.c[J][K], want) << J << K;
    }
  // Discs of r^2 / 2, r^2, 2 r^2, the first two whole and the outer one clipped (areas 1, 2, 3):
  // cone kernels also scale with the cone level (s/2, s, 2s), surface kernels do not.
  const double area[kernel_levels] = {1.0, 2.0, 3.0};
  const double level[kernel_levels] = {0.5, 1.0, 2.0};
  t.set_measures(area, true);
  for (int J = 0; J < kernel_levels; ++J)
    for (int K = 0; K < kernel_levels; ++K) EXPECT_DOUBLE_EQ(t.m[J][K], area[J] / 2.0 * level[K]) << J << K;
  t.set_measures(area, false);
  for (int J = 0; J < kernel_levels; ++J)
    for (int K = 0; K < kernel_levels; ++K) EXPECT_DOUBLE_EQ(t.m[J][K], area[J] / 2.0) << J << K;
}

// --- The bias factor ------------------------------------------------------------------------------

// bias = kappa [L(2x) - L(x)], kappa = 1 / (2^q - 1) with outer / inner = 2^q, q in [1/2, 3/2],
// once both summed differences exceed 2 sigma (sigma^2 = the sum of their squares).
double factor_after(int passes, double outer, double inner, int dim = 0) {
  kernel_state k;
  for (int p = 0; p < passes; ++p) {
    // Each pass's differences vary (0.5x to 1.5x), their ratio does not.
    const double w = 0.5 + double(p % 5) / 4.0;
    k.add_differences(dim, w * outer, w * inner);
  }
  return k.bias_factor(dim);
}

TEST(kernel_estimate, bias_factor_follows_the_order_of_the_bias) {
  // The ratio of the summed differences is the ratio asked for up to rounding (1e-16), which
  // moves kappa by a few 1e-16.
  const auto expect_factor = [](double got, double want, const char* what) {
    EXPECT_NEAR(got, want, 1e-12 * want) << what;
  };
  const double edge = 1.0 / (std::sqrt(2.0) - 1.0);  // q = 1/2: 2.41421356
  expect_factor(factor_after(64, 2.0, 1.0), 1.0, "smooth radiance, q = 1");
  expect_factor(factor_after(64, std::sqrt(2.0), 1.0), edge, "an edge, q = 1/2");
  expect_factor(factor_after(64, std::pow(2.0, 0.75), 1.0), 1.0 / (std::pow(2.0, 0.75) - 1.0), "q = 3/4");
  expect_factor(factor_after(64, -std::sqrt(2.0), -1.0), edge, "negative bias, q = 1/2");
  expect_factor(factor_after(64, 4.0, 1.0), 1.0 / (std::pow(2.0, 1.5) - 1.0), "q clamped to 3/2");
  expect_factor(factor_after(64, 0.25, 1.0), edge, "inner larger: q clamped to 1/2");
  expect_factor(factor_after(64, -1.0, 1.0), edge, "opposite signs, significant inner");
  expect_factor(factor_after(64, 1.0, -1.0), edge, "opposite signs, significant inner");
  expect_factor(factor_after(64, std::sqrt(2.0), 1.0, 1), edge, "angular dimension");
  EXPECT_EQ(factor_after(0, 1.0, 1.0), 1.0) << "no passes";
  // The dimensions are independent: an edge in angle leaves the spatial factor at 1.
  kernel_state both;
  for (int p = 0; p < 64; ++p) both.add_differences(1, std::sqrt(2.0), 1.0), both.add_differences(0, 2.0, 1.0);
  expect_factor(both.bias_factor(0), 1.0, "spatial, next to an angular edge");
  expect_factor(both.bias_factor(1), edge, "angular edge, next to a smooth spatial bias");

  // Significance: n equal differences v sum to n v against 2 sqrt(n) v: significant for n > 4.
  kernel_state k;
  for (int p = 0; p < 4; ++p) k.add_differences(0, std::sqrt(2.0), 1.0);
  EXPECT_EQ(k.bias_factor(0), 1.0) << "4 passes: not significant";
  EXPECT_EQ(k.bias_factor(1), 1.0) << "the other dimension holds nothing";
  k.add_differences(0, std::sqrt(2.0), 1.0);
  EXPECT_NEAR(k.bias_factor(0), edge, 1e-12 * edge) << "5 passes: significant";

  // Each difference is judged on its own: 38 passes of +1 and 26 of -1 sum to 12, 1.5 sigma
  // (sqrt 64 = 8), against a clear other difference: not significant, so the factor stays 1
  // (at a 1-sigma threshold the ratio 2 / (12 / 64) would clamp q to 3/2: 0.547).
  for (const int weak_dim : {0, 1}) {  // 0: the inner difference is the weak one, 1: the outer
    kernel_state w;
    for (int p = 0; p < 64; ++p) {
      const double noisy = p < 38 ? 1.0 : -1.0;
      w.add_differences(0, weak_dim == 1 ? 2.0 * noisy : 2.0, weak_dim == 0 ? noisy : 1.0);
    }
    EXPECT_EQ(w.bias_factor(0), 1.0) << (weak_dim == 0 ? "inner" : "outer") << " difference at 1.5 sigma";
  }

  // Noise only: differences of alternating sign sum to about zero.
  kernel_state noise;
  for (int p = 0; p < 64; ++p) noise.add_differences(0, p % 2 ? 1.0 : -1.0, p % 3 ? 1.0 : -1.2);
  EXPECT_EQ(noise.bias_factor(0), 1.0);
  // Opposite signs but an insignificant inner difference: 1.
  kernel_state weak;
  for (int p = 0; p < 64; ++p) weak.add_differences(0, -2.0, p % 2 ? 1.0 : -0.9);
  EXPECT_EQ(weak.bias_factor(0), 1.0);

  // The 20 doubles of a checkpoint carry the orders.
  double saved[kernel_state::size];
  k.save(saved);
  kernel_state back;
  back.load(saved);
  EXPECT_NEAR(back.bias_factor(0), edge, 1e-12 * edge);
}

// --- The adaptive rule ----------------------------------------------------------------------------

// One pass's tally for photons spread uniformly over the kernels (no bias in either dimension):
// D photons per unit measure, with measure r2 (surface) or r2 s (cone) for the middle kernel.
kernel_tally uniform_tally(double D, double r2, double s, bool cone) {
  kernel_tally t;
  const double area[kernel_levels] = {0.5, 1.0, 2.0};
  t.set_measures(area, cone);
  const double middle = D * r2 * (cone ? s : 1.0);
  for (int J = 0; J < kernel_levels; ++J)
    for (int K = 0; K < kernel_levels; ++K) t.c[J][K] = middle * t.m[J][K];
  t.clip = 1.0;
  return t;
}

// Without a detectable bias the kernels grow (at most 2x per pass) until the envelope
// r2_max P^(-1/6), s_max P^(-1/6) after P passes holds them, and then shrink with it: the
// estimate stays consistent.
TEST(kernel_estimate, adaptive_kernels_without_bias_follow_the_envelope) {
  kernel_limits lim;
  lim.r2_max = 1.0;
  lim.s_max = 0.25;
  for (const bool cone : {false, true}) {
    kernel_state k;
    k.r2 = 1e-3;
    k.s = cone ? 1e-3 : 0.0;
    int first_on = -1, on_envelope = 0, over_envelope = 0, big_steps = 0;
    const int passes = 200;
    for (int p = 0; p < passes; ++p) {
      const double r2 = k.r2, s = k.s;
      adapt_kernel(k, uniform_tally(1e5, r2, cone ? s : 1.0, cone), cone, p, lim);
      const double env = std::pow(double(p + 1), -1.0 / 6.0);
      const double tol = 1.0 + 1e-15;
      over_envelope += k.r2 > lim.r2_max * env * tol || (cone && k.s > lim.s_max * env * tol);
      big_steps += k.r2 > 2.0 * r2 * tol || k.r2 < 0.5 * r2 / tol;
      if (cone) big_steps += k.s > 2.0 * s * tol || k.s < 0.5 * s / tol;
      const bool on = k.r2 == lim.r2_max * env && (!cone || k.s == lim.s_max * env);
      if (on && first_on < 0) first_on = p;
      on_envelope += on;
    }
    const char* what = cone ? "cone" : "surface";
    std::printf("  %s: on the envelope from pass %d\n", what, first_on);
    EXPECT_EQ(over_envelope, 0) << what << ": passes above the envelope";
    EXPECT_EQ(big_steps, 0) << what << ": steps beyond 2x";
    // The noise-only optimum lies above the current kernel whatever the photon density (the
    // density cancels from the balance), so the kernel keeps growing until the envelope holds it.
    ASSERT_GE(first_on, 0) << what << ": never reached the envelope";
    EXPECT_LT(first_on, passes / 2) << what;
    EXPECT_EQ(on_envelope, passes - first_on) << what << ": left the envelope once on it";
    EXPECT_DOUBLE_EQ(k.r2, lim.r2_max * std::pow(double(passes), -1.0 / 6.0)) << (cone ? "cone" : "surface");
    if (cone) {
      EXPECT_DOUBLE_EQ(k.s, lim.s_max * std::pow(double(passes), -1.0 / 6.0));
    }
  }
}

// A surface kernel with a significant bias: r2 minimises (A x)^2 + K / x, A = rho_s the
// relative bias per mm^2 and K = 1 / (P D) the relative variance times x, at the root of
// 2 A^2 x^3 = K, inside the step bounds [r2 / 2, 2 r2].
TEST(kernel_estimate, adaptive_surface_kernel_balances_bias_and_noise) {
  kernel_limits lim;
  lim.r2_max = 4.0;
  // One pass with r2 = 1: n = 1e4 photons in the middle disc, 2n + 2e in the outer one
  // (measure 2): the outer estimate exceeds the middle one by e = 100 photons, so the
  // relative bias estimate is rho = e r2 / (n r2^2) = 0.01 per mm^2.
  const double n = 1e4, e = 100.0;
  kernel_tally t;
  const double area[kernel_levels] = {0.5, 1.0, 2.0};
  t.set_measures(area, false);
  for (int K = 0; K < kernel_levels; ++K) t.c[0][K] = 0.5 * n, t.c[1][K] = n, t.c[2][K] = 2.0 * n + 2.0 * e;
  kernel_state k;
  k.r2 = 1.0;
  adapt_kernel(k, t, false, 0, lim);
  const kernel_bias_model m = bias_model(k, false);
  // The model: rho^2 less its noise variance (outer ring and middle photons: (n + 2e)/4 + n/4
  // photons r2^2, over (n r2^2)^2), plus a sixteenth of that variance.
  const double var = ((n + 2.0 * e) / 4.0 + n / 4.0) / (n * n);
  const double rho = e / n;
  EXPECT_NEAR(m.rho_s, std::sqrt(rho * rho - var + var / 16.0), 1e-12 * rho);
  EXPECT_DOUBLE_EQ(m.density, n);  // photons per pass per mm^2
  const double K = 1.0 / (1.0 * m.density);
  const double root = std::cbrt(K / (2.0 * m.rho_s * m.rho_s));
  ASSERT_GT(root, 0.55);
  ASSERT_LT(root, 1.8);  // inside [0.5, 2]: the balance decides, not the bounds
  // Newton steps stop below 1e-9 x; they converge quadratically, so the rest is far smaller.
  EXPECT_NEAR(k.r2, root, 1e-9 * root);

  // A bias 10x larger wants r2 ~ 0.2: the step bound keeps it at r2 / 2. A bias ten times
  // smaller than its noise (insignificant) lets the kernel grow by the full 2x.
  for (const auto& [excess, want] : {std::pair{1000.0, 0.5}, std::pair{5.0, 2.0}}) {
    kernel_tally u = t;
    for (int K = 0; K < kernel_levels; ++K) u.c[2][K] = 2.0 * n + 2.0 * excess;
    kernel_state q;
    q.r2 = 1.0;
    adapt_kernel(q, u, false, 0, lim);
    EXPECT_DOUBLE_EQ(q.r2, want) << "ring excess " << excess;
  }

  // No photons: the kernel grows by 2x (up to the envelope).
  kernel_state empty;
  empty.r2 = 1.0;
  adapt_kernel(empty, kernel_tally{}, false, 0, lim);
  EXPECT_DOUBLE_EQ(empty.r2, 2.0);
  // A disc already clipped to its patch (the outer disc only 1.5x the middle one) stops growing.
  kernel_tally clipped;
  const double carea[kernel_levels] = {0.5, 1.0, 1.5};
  clipped.set_measures(carea, false);
  for (int K = 0; K < kernel_levels; ++K) clipped.c[0][K] = 0.5 * n, clipped.c[1][K] = n, clipped.c[2][K] = 1.5 * n;
  kernel_state c;
  c.r2 = 1.0;
  adapt_kernel(c, clipped, false, 0, lim);
  EXPECT_DOUBLE_EQ(c.r2, 1.0);
}

// The classic rule: the kernel volume shrinks by (N + alpha M) / (N + M) with N <- N + alpha M;
// cones split the factor evenly between r^2 and s.
TEST(kernel_estimate, classic_rule_shrinks_by_the_progressive_factor) {
  const double alpha = 2.0 / 3.0;
  for (const bool cone : {false, true}) {
    kernel_state k;
    k.r2 = 9.0;
    k.s = cone ? 0.04 : 0.0;
    double N = 0.0, volume = 1.0;
    for (const double M : {90.0, 30.0, 0.0, 60.0}) {
      kernel_tally t;  // M photons in the middle kernel (cone: c[1][1], surface: c[1][2])
      for (int J = 1; J < kernel_levels; ++J)
        for (int K = 1; K < kernel_levels; ++K) t.c[J][K] = M;
      classic_kernel(k, t, cone, alpha);
      if (M > 0.0) {
        volume *= (N + alpha * M) / (N + M);
        N += alpha * M;
      }
      if (cone) {
        EXPECT_NEAR(k.r2, 9.0 * std::sqrt(volume), 1e-12 * 9.0) << "M = " << M;
        EXPECT_NEAR(k.s, 0.04 * std::sqrt(volume), 1e-12 * 0.04) << "M = " << M;
      } else {
        EXPECT_NEAR(k.r2, 9.0 * volume, 1e-12 * 9.0) << "M = " << M;
      }
    }
    EXPECT_NEAR(k.counts, N, 1e-12 * N);
    EXPECT_EQ(k.passes, 4.0);
  }
}

// --- Kernel discs clipped to surface patches --------------------------------------------------

// Area of the part 0 <= y <= a (a <= r) of the disc of radius r centred at the origin: the
// integral of its chord 2 sqrt(r^2 - y^2).
double band(double r, double a) { return a * std::sqrt(r * r - a * a) + r * r * std::asin(a / r); }
// Area of the disc of radius r (centre at the origin) in the quadrant x >= a, y >= b
// (a, b >= 0; empty unless a^2 + b^2 < r^2): the integral over x in [a, sqrt(r^2 - b^2)] of sqrt(r^2 - x^2) - b.
double quadrant(double r, double a, double b) {
  const auto G = [r](double x) { return 0.5 * (x * std::sqrt(r * r - x * x) + r * r * std::asin(x / r)); };
  if (a * a + b * b >= r * r) return 0.0;
  const double xm = std::sqrt(r * r - b * b);
  return G(xm) - G(a) - b * (xm - a);
}

struct mesh {
  std::vector<vec3f> v;
  std::vector<std::array<uint32_t, 3>> t;
  std::vector<int32_t> surface;
  // The rectangle [x0, x1] x [y0, y1] in z = 0, wound counter-clockwise seen from +z, by its
  // corner vertices (shared with neighbours at equal positions).
  void rect(double x0, double x1, double y0, double y1, int32_t id) {
    const auto vertex = [&](double x, double y) {
      for (uint32_t i = 0; i < v.size(); ++i)
        if (v[i] == vec3f(float(x), float(y), 0.0f)) return i;
      v.emplace_back(float(x), float(y), 0.0f);
      return uint32_t(v.size() - 1);
    };
    const uint32_t a = vertex(x0, y0), b = vertex(x1, y0), c = vertex(x1, y1), d = vertex(x0, y1);
    t.push_back({a, b, c});
    t.push_back({a, c, d});
    surface.push_back(id);
    surface.push_back(id);
  }
};

// Vertices are exact in float, so the areas are exact up to double rounding.
constexpr double area_rtol = 1e-10;

TEST(surface_regions, disc_on_a_strip_keeps_the_band_inside_it) {
  mesh m;
  m.rect(-100, 100, -2.5, 2.5, 0);  // a 5 mm wide wall, 200 mm long
  surface_regions g;
  g.add_mesh(m.v, m.t, m.surface);
  g.finish();
  ASSERT_EQ(g.region_count(), 1u);
  EXPECT_EQ(g.boundary_edge_count(), 4u);
  const int region = g.region(0, 0);
  EXPECT_EQ(g.region(0, 1), region);
  const double r[3] = {6.0 / std::sqrt(2.0), 6.0, 6.0 * std::sqrt(2.0)};
  double area[3];
  // Centred: the band |y| <= 2.5 of each disc. A 6 mm disc keeps 58.2 of 113.1 mm^2.
  g.clipped_disc_areas(region, vec3(0, 0, 0), vec3::UnitZ(), r, 3, area);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(area[i], 2.0 * band(r[i], 2.5), area_rtol * pi * r[i] * r[i]) << "r = " << r[i];
  EXPECT_NEAR(area[1], 58.21, 0.01);
  // Off centre (1 mm up): 1.5 mm above, 3.5 mm below.
  g.clipped_disc_areas(region, vec3(30, 1, 0), vec3::UnitZ(), r, 3, area);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(area[i], band(r[i], 1.5) + band(r[i], 3.5), area_rtol * pi * r[i] * r[i]) << "r = " << r[i];
  // Near the end of the strip too: the end edge at x = 100 cuts the band at 2 mm.
  const double small[2] = {2.0, 2.4};
  g.clipped_disc_areas(region, vec3(-50, 0, 0), vec3::UnitZ(), small, 2, area);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(area[i], pi * small[i] * small[i], area_rtol * pi * small[i] * small[i]);
  // A disc through the end: the quadrant pieces of the band left of x = 100 (centre 98, 0).
  const double re[1] = {3.0};
  g.clipped_disc_areas(region, vec3(98, 0, 0), vec3::UnitZ(), re, 1, area);
  // Relative to the centre: |y| <= 2.5 and x <= 2; the part x >= 2 lies within |y| <= sqrt 5.
  EXPECT_NEAR(area[0], 2.0 * band(3.0, 2.5) - 2.0 * quadrant(3.0, 2.0, 0.0), area_rtol * pi * 9.0);
}

TEST(surface_regions, disc_at_an_l_corner) {
  // An L: three 20 mm squares around the reflex corner at the origin (the quadrant x > 0,
  // y > 0 is missing), triangulated so that their corners are shared.
  mesh m;
  m.rect(-20, 0, -20, 0, 0);
  m.rect(0, 20, -20, 0, 0);
  m.rect(-20, 0, 0, 20, 0);
  surface_regions g;
  g.add_mesh(m.v, m.t, m.surface);
  g.finish();
  ASSERT_EQ(g.region_count(), 1u);
  EXPECT_EQ(g.boundary_edge_count(), 8u);
  const int region = g.region(0, 0);
  const double r[3] = {3.0, 5.0, 7.0};
  double area[3];
  // At the reflex corner: three quarters of the disc. The centres keep 1 um off the boundary:
  // a centre exactly on a boundary edge or vertex is a degenerate case of the circle-polygon
  // sum (an edge through it subtends +-pi by the sign of a zero cross product; at a vertex the
  // two edges subtend nothing), which ray hits reach with probability zero.
  const double e = 1e-3;
  g.clipped_disc_areas(region, vec3(-e, -e, 0), vec3::UnitZ(), r, 3, area);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(area[i], pi * r[i] * r[i] - quadrant(r[i], e, e), area_rtol * pi * r[i] * r[i]) << "reflex corner";
  // Off the corner at (-2, -1): the disc less its part in x >= 2, y >= 1 (relative to the centre).
  g.clipped_disc_areas(region, vec3(-2, -1, 0), vec3::UnitZ(), r, 3, area);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(area[i], pi * r[i] * r[i] - quadrant(r[i], 2.0, 1.0), area_rtol * pi * r[i] * r[i]) << "near the corner";
  // Inside the convex corner (20, -20) by d = 1 um and 1 mm: the part x <= d, y >= -d of the
  // disc (relative to its centre) = whole - (x >= d) - (y <= -d) + (x >= d, y <= -d).
  for (const double d : {e, 1.0}) {
    g.clipped_disc_areas(region, vec3(20 - d, -20 + d, 0), vec3::UnitZ(), r, 3, area);
    for (int i = 0; i < 3; ++i) {
      const double R2 = r[i] * r[i];
      const double beyond = 0.5 * pi * R2 - band(r[i], d);
      EXPECT_NEAR(area[i], pi * R2 - 2.0 * beyond + quadrant(r[i], d, d), area_rtol * pi * R2) << "convex corner, d = " << d;
    }
  }
  // Far from every edge: the whole disc.
  const double r1[1] = {4.0};
  g.clipped_disc_areas(region, vec3(-10, -10, 0), vec3::UnitZ(), r1, 1, area);
  EXPECT_NEAR(area[0], 16.0 * pi, area_rtol * 16.0 * pi);
}

TEST(surface_regions, patches_of_other_surfaces_and_tilted_planes) {
  // Two surfaces side by side: their common edge x = 0 bounds both, so a disc centred 1 um from
  // it, on either one (a visible point lies on its own patch), keeps half of itself plus the
  // band of 1 um.
  mesh m;
  m.rect(-20, 0, -20, 20, 0);
  m.rect(0, 20, -20, 20, 1);
  surface_regions g;
  g.add_mesh(m.v, m.t, m.surface);
  g.finish();
  ASSERT_EQ(g.region_count(), 2u);
  const double r[1] = {5.0};
  double area[1];
  const double e = 1e-3;
  for (unsigned f : {0u, 2u}) {
    g.clipped_disc_areas(g.region(0, f), vec3(f == 0 ? -e : e, 3, 0), vec3::UnitZ(), r, 1, area);
    EXPECT_NEAR(area[0], 12.5 * pi + band(5.0, e), area_rtol * 25.0 * pi) << "face " << f;
  }
  // Off the common edge by 2 mm into surface 1: surface 1 keeps the disc less the band x <= -2.
  g.clipped_disc_areas(g.region(0, 2), vec3(2, 0, 0), vec3::UnitZ(), r, 1, area);
  EXPECT_NEAR(area[0], 25.0 * pi - (0.5 * 25.0 * pi - band(5.0, 2.0)), area_rtol * 25.0 * pi);

  // The strip of the first test, turned to the plane of normal (0, -0.6, 0.8) and shifted:
  // the same band. Float vertices of size ~100 mm are off by up to 100 x 2^-24 mm, which moves
  // the area by at most that times the length of the edges inside the disc (4 r).
  mesh w;
  w.rect(-100, 100, -2.5, 2.5, 0);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(std::acos(0.8), vec3::UnitX()).toRotationMatrix();
  const vec3 shift(10, 20, 30);
  for (vec3f& v : w.v) v = (rot * v.cast<double>() + shift).cast<float>();
  surface_regions t;
  t.add_mesh(w.v, w.t, w.surface);
  t.finish();
  const vec3 n = rot * vec3::UnitZ();
  ASSERT_NEAR(n.y(), -0.6, 1e-12);
  const double r6[1] = {6.0};
  t.clipped_disc_areas(t.region(0, 0), rot * vec3(5, 0, 0) + shift, n, r6, 1, area);
  EXPECT_NEAR(area[0], 2.0 * band(6.0, 2.5), 4.0 * 6.0 * 100.0 * std::ldexp(1.0, -24));
}

TEST(surface_regions, disc_triangle_area_is_the_signed_circle_polygon_piece) {
  // Triangle (0, a, b) inside the disc: its own area; outside: the sector; reversed: negated.
  const Eigen::Vector2d a(1, 0), b(0, 1);
  EXPECT_NEAR(disc_triangle_area(a, b, 10.0), 0.5, 1e-14);
  EXPECT_NEAR(disc_triangle_area(b, a, 10.0), -0.5, 1e-14);
  EXPECT_NEAR(disc_triangle_area(10.0 * a, 10.0 * b, 1.0), 0.25 * pi, 1e-14);
  // Edge x = 1 from y = -5 to 5 with r = 2: the piece |y| <= sqrt 3 is inside (a triangle of
  // area sqrt 3), the two outer pieces each subtend atan 5 - pi/3 (sectors of r^2 / 2 that).
  const double want = std::sqrt(3.0) + 0.5 * 4.0 * (2.0 * std::atan2(5.0, 1.0) - 2.0 * pi / 3.0);
  EXPECT_NEAR(disc_triangle_area({1, -5}, {1, 5}, 2.0), want, 1e-13);
}

}  // namespace
}  // namespace lg
