// Error bars from replicates (core/replicate_stats.h): the quantiles every bound rests on
// against table values, the weighted summary and the bias-aware error against hand
// computations, combinations that keep correlations, and a per-cell calibration with the power
// to reject errors reported 0.8x or 1.25x too large.
//
// The tests' own bounds (tests/core/solver_util.h t_bound) call the production
// student_t_quantile, so a bug there would move every bound with it: the references here are
// literal numbers (computed with mpmath to 15 digits), never the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "core/integrator.h"
#include "core/replicate_stats.h"
#include "tests/core/solver_util.h"

namespace lg {
namespace {

// --- Quantiles against tables -------------------------------------------------------------------

// The implementations claim 1e-12 (t: bisection on a continued fraction converged to 1e-14)
// and about 1e-12 (normal: Acklam's 1.2e-9 plus one Newton step); 1e-8 is far above both and
// far below any wrong formula (a one-tailed t CDF moves t(0.975, 7) by 20 %).
constexpr double quantile_rtol = 1e-8;

TEST(replicate_stats, student_t_quantile_matches_tables) {
  struct row {
    double p;
    int dof;
    double t;
  };
  const row rows[] = {
      {0.975, 1, 12.7062047361747},  {0.975, 7, 2.36462425159278},  {0.995, 3, 5.84090930973336},
      {0.975, 30, 2.04227245630124}, {1.0 - 5e-6, 7, 11.2148497964766}, {0.975, 1000, 1.96233908082641},
      {0.9, 2, 1.88561808316413},    {0.75, 7, 0.711141778081786},  {0.999, 15, 3.7328344253109},
  };
  for (const row& r : rows) {
    EXPECT_NEAR(student_t_quantile(r.p, r.dof), r.t, quantile_rtol * r.t) << "t(" << r.p << ", " << r.dof << ")";
    EXPECT_NEAR(student_t_quantile(1.0 - r.p, r.dof), -r.t, quantile_rtol * r.t)
        << "t(" << 1.0 - r.p << ", " << r.dof << ")";
  }
  EXPECT_EQ(student_t_quantile(0.5, 7), 0.0);
  EXPECT_TRUE(std::isnan(student_t_quantile(0.975, 0)));
}

TEST(replicate_stats, normal_quantile_matches_tables) {
  struct row {
    double p, z;
  };
  // Every branch of the rational approximation: central, upper and lower tail.
  const row rows[] = {{0.975, 1.95996398454005}, {1.0 - 1e-7, 5.19933758219282}, {1e-7, -5.19933758219282},
                      {0.01, -2.32634787404084},  {0.3, -0.524400512708041}};
  for (const row& r : rows) EXPECT_NEAR(normal_quantile(r.p), r.z, quantile_rtol * std::abs(r.z)) << "z(" << r.p << ")";
  EXPECT_EQ(normal_quantile(0.5), 0.0);
  EXPECT_EQ(normal_quantile(0.0), -HUGE_VAL);
  EXPECT_EQ(normal_quantile(1.0), HUGE_VAL);
}

// --- Summaries against hand computations ----------------------------------------------------------

// Arithmetic on a handful of numbers: exact to a few ulps, plus the quantile's 1e-12.
constexpr double hand_rtol = 1e-11;

void expect_rel(double got, double want, const char* what) {
  EXPECT_NEAR(got, want, hand_rtol * std::abs(want)) << what;
}

// Four replicates of weights 1, 3, 2, 2 (passes of different sample counts):
//   value  = sum W v / sum W = 36 / 8 = 4.5;  bias = sum W b / sum W = 4.5 / 8 = 0.5625
//   stderr = sqrt(sum W (v - 4.5)^2 / (3 x 8)) = sqrt(18 / 24)
//   corrected = sqrt(sum W ((v - b) - 3.9375)^2 / 24) = sqrt(8.59375 / 24)
//   error  = |bias| + t(0.975, 3) x corrected = 0.5625 + 3.18244630528371 x 0.598391942347711
TEST(replicate_stats, weighted_summary_and_bias_aware_error_match_hand_computation) {
  const estimate_summary s =
      summarize_replicates({2.0, 6.0, 3.0, 5.0}, {0.5, 1.5, -0.5, 0.25}, 0.95, {1.0, 3.0, 2.0, 2.0});
  EXPECT_EQ(s.replicates, 4);
  expect_rel(s.value, 4.5, "weighted mean");
  expect_rel(s.bias, 0.5625, "weighted bias");
  expect_rel(s.stderr_, std::sqrt(0.75), "stderr (noise only)");
  expect_rel(s.error, 2.46685022603602, "error = |bias| + t x stderr of (value - bias)");

  // Equal weights (none given), a negative bias and 99 %: t(0.995, 3) = 5.84090930973336,
  // mean 4, bias -0.4375, corrected stderr sqrt(sum ((v - b) - 4.4375)^2 / 12) = 1.20923098841095.
  const estimate_summary u = summarize_replicates({2.0, 6.0, 3.0, 5.0}, {-0.5, -1.5, 0.5, -0.25}, 0.99);
  expect_rel(u.value, 4.0, "mean");
  expect_rel(u.bias, -0.4375, "bias");
  expect_rel(u.stderr_, 0.912870929175277, "stderr");
  expect_rel(u.error, 0.4375 + 5.84090930973336 * 1.20923098841095, "error with |negative bias|");

  // Fewer than two replicates: no error bar.
  const estimate_summary one = summarize_replicates({3.0}, {0.0}, 0.95);
  EXPECT_EQ(one.value, 3.0);
  EXPECT_TRUE(std::isnan(one.stderr_) && std::isnan(one.error));
  EXPECT_EQ(summarize_replicates({}, {}, 0.95).replicates, 0);

  const estimate_summary ub = unbiased_summary(10.0, 2.0, 7, 0.95);
  expect_rel(ub.error, 2.0 * 2.36462425159278, "unbiased error = t(0.975, 7) x stderr");
  EXPECT_EQ(ub.replicates, 8);
}

// Replicate r holds the passes p with p mod R = r, each weighted by its group's pass weight:
// its mean is sum w v / sum w and it counts sum w in the summary.
TEST(replicate_stats, accumulates_weighted_passes_per_replicate) {
  replicate_stats st(2, 2, {0, 1});  // two groups of one quantity each
  // Group 0: replicate 0 gets v = 1 (w 1) and 3 (w 1): mean 2, weight 2;
  //          replicate 1 gets v = 5 (w 3) and 9 (w 1): mean 24 / 4 = 6, weight 4.
  const double v0[] = {1.0, 5.0, 3.0, 9.0}, w0[] = {1.0, 3.0, 1.0, 1.0};
  for (int p = 0; p < 4; ++p) {
    st.set_pass_weight(0, w0[p]);
    st.set_pass_weight(1, 1.0);
    st.add(0, p % 2, v0[p], 0.0);
    st.add(1, p % 2, 7.0, 0.5);
    st.finish_pass(p % 2);
  }
  std::vector<double> v, b, w;
  st.replicate_means(0, v, b, &w);
  ASSERT_EQ(v.size(), 2u);
  expect_rel(v[0], 2.0, "replicate 0 mean");
  expect_rel(v[1], 6.0, "replicate 1 mean");
  EXPECT_EQ(w[0], 2.0);
  EXPECT_EQ(w[1], 4.0);
  // Summary: mean (2 x 2 + 4 x 6) / 6 = 14/3, stderr sqrt((2 (2 - 14/3)^2 + 4 (6 - 14/3)^2) / 6)
  // = 1.88561808316413, error t(0.975, 1) x stderr.
  const estimate_summary s = st.summary(0, 0.95);
  expect_rel(s.value, 14.0 / 3.0, "weighted value");
  expect_rel(s.stderr_, 1.88561808316413, "weighted stderr");
  expect_rel(s.error, 12.7062047361747 * 1.88561808316413, "weighted error");
  expect_rel(st.mean(0), 28.0 / 6.0, "mean over all passes");
  expect_rel(st.effective_variance(0), 64.0 / 3.0, "per-pass variance: sum W (m - mean)^2 / (R - 1)");
  // Group 1 kept its own weights (1 per pass): a constant value, no spread, bias 0.5.
  const estimate_summary g1 = st.summary(1, 0.95);
  expect_rel(g1.value, 7.0, "group 1 value");
  EXPECT_EQ(g1.stderr_, 0.0);
  expect_rel(g1.error, 0.5, "group 1: error is the bias alone");

  // A replicate without passes is skipped.
  replicate_stats sparse(1, 3);
  sparse.add(0, 0, 1.0), sparse.finish_pass(0);
  sparse.add(0, 2, 3.0), sparse.finish_pass(2);
  EXPECT_EQ(sparse.summary(0, 0.95).replicates, 2);
  EXPECT_TRUE(std::isnan(replicate_stats(1, 3).effective_variance(0)));

  // Checkpoint state round trip, and a state that does not fit.
  replicate_stats copy(2, 2, {0, 1});
  copy.restore(st.state());
  expect_rel(copy.summary(0, 0.95).stderr_, s.stderr_, "restored stderr");
  EXPECT_THROW(copy.restore(std::vector<double>(3, 0.0)), std::invalid_argument);
}

// combination() summarises a weighted sum from the replicates' sums, so quantities that move
// together (pixels sharing photons) keep their correlation: q0 + q1 is constant although each
// varies, and the error of q0 - q1 is twice that of q0.
TEST(replicate_stats, combination_keeps_correlations) {
  const int R = 4;
  replicate_stats st(3, R);
  const double x[] = {1.0, 4.0, 2.0, 7.0, 3.0, 0.5, 6.0, 2.5};  // q0 per pass
  const double y[] = {0.3, -0.2, 0.1, 0.4, -0.1, 0.2, 0.0, -0.3};  // q2 = y, independent
  for (int p = 0; p < 8; ++p) {
    st.add(0, p % R, x[p], 0.1 * x[p]);
    st.add(1, p % R, 10.0 - x[p], 0.0);
    st.add(2, p % R, y[p], 0.0);
    st.finish_pass(p % R);
  }
  const double wt[] = {1.0, 1.0, 0.0};
  const estimate_summary sum01 = st.combination(0, 2, [&](size_t q) { return wt[q]; }, 0.95);
  const estimate_summary q0 = st.summary(0, 0.95);
  EXPECT_GT(q0.stderr_, 0.5);
  expect_rel(sum01.value, 10.0, "q0 + q1");
  EXPECT_LT(sum01.stderr_, 1e-12 * q0.stderr_) << "q0 + q1 is constant: its correlation was lost";
  expect_rel(sum01.bias, q0.bias, "bias of q0 + q1");

  const estimate_summary diff = st.combination(0, 2, [](size_t q) { return q == 0 ? 1.0 : -1.0; }, 0.95);
  expect_rel(diff.stderr_, 2.0 * q0.stderr_, "q0 - q1 = 2 q0 - 10");

  // Any weights: the summary of the per-replicate combinations, computed by hand here.
  const double w3[] = {2.0, -0.5, 3.0};
  std::vector<double> v(R, 0.0), b(R, 0.0);
  for (int p = 0; p < 8; ++p) {
    v[size_t(p % R)] += (w3[0] * x[p] + w3[1] * (10.0 - x[p]) + w3[2] * y[p]) / 2.0;  // 2 passes each
    b[size_t(p % R)] += w3[0] * 0.1 * x[p] / 2.0;
  }
  const estimate_summary want = summarize_replicates(v, b, 0.95);
  const estimate_summary got = st.combination(0, 3, [&](size_t q) { return w3[q]; }, 0.95);
  expect_rel(got.value, want.value, "combination value");
  expect_rel(got.stderr_, want.stderr_, "combination stderr");
  expect_rel(got.error, want.error, "combination error");
}

// --- Per-cell calibration -----------------------------------------------------------------------

// Solid angle (sr) of the rectangle [x0, x1] x [y0, y1] at height h below a point.
double rect_solid_angle(double x0, double x1, double y0, double y1, double h) {
  const auto corner = [h](double x, double y) { return std::atan(x * y / (h * std::sqrt(h * h + x * x + y * y))); };
  return corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0);
}

// A point source over a 64 x 64-cell detector, method path: every cell's exact mean
// irradiance is I Omega / A, and every cell draws its own sample streams, so the K = 4096 cells
// are independent. With R = 8 replicates, u = (value - exact) / stderr follows Student's t
// with 7 dof, whose median |u| is m = t(0.75, 7) = 0.711141778081786: the count of cells with
// |u| < m is Binomial(K, 1/2), exactly, whatever the t distribution's tails. Bound:
// |count - K/2| <= z sqrt(K) / 2 (z for false_alarm over the two checks); in median terms,
// about m +- 0.061. Errors reported 0.8x the true ones make P(|u| < m) = P(|t7| < 0.8 m) =
// 0.4128 (357 cells fewer, 11 sigma), 1.25x make it 0.5964 (395 more): both are rejected.
// The `error` field (t(0.975, 7) x stderr, no bias for path) is checked the same way with
// u = |value - exact| / (error / 2.36462425159278): this pins the program's t quantile too.
TEST(replicate_stats, path_cell_errors_are_calibrated) {
  constexpr double t7_median = 0.711141778081786;  // t(0.75, 7)
  constexpr double t7_975 = 2.36462425159278;      // t(0.975, 7)
  scene s;
  irradiance_detector d;
  d.id = "floor";
  d.width = d.height = 200.0;
  d.nx = d.ny = 64;
  s.add_detector(d);
  const double flux = 1000.0, h = 100.0;
  s.add_source(make_point_source(flux, {0, 0, h}));
  s.commit();
  solver_settings st = test::solver(solver_method::path, 128, 0);
  st.replicates = 8;
  const solver_output r = run_solver(s, st);
  const image_estimate& cells = r.detectors[0].cells;
  ASSERT_EQ(cells.pixels.size(), 4096u);
  const double I = flux / (4.0 * pi), cw = d.width / d.nx;
  std::vector<double> u_se, u_err;
  double dev = 0.0, var = 0.0;
  for (int k = 0; k < d.nx * d.ny; ++k) {
    const estimate& e = cells.pixels[size_t(k)];
    // Symmetric about the source, so the detector's axis directions do not matter.
    const double x0 = -0.5 * d.width + (k % d.nx) * cw, y0 = -0.5 * d.height + (k / d.nx) * cw;
    const double exact = I * rect_solid_angle(x0, x0 + cw, y0, y0 + cw, h) / (cw * cw * 1e-6);
    ASSERT_GT(e.stderr_, 0.0);
    u_se.push_back(std::abs(e.value - exact) / e.stderr_);
    u_err.push_back(std::abs(e.value - exact) / (e.error / t7_975));
    dev += e.value - exact;
    var += e.stderr_ * e.stderr_;
  }
  const double K = double(u_se.size());
  const double half = test::z_bound(3) * std::sqrt(K) / 2.0;
  const auto below = [&](const std::vector<double>& u, double scale) {
    return double(std::count_if(u.begin(), u.end(), [&](double x) { return x * scale < t7_median; }));
  };
  const auto median = [](std::vector<double> u) {
    std::nth_element(u.begin(), u.begin() + long(u.size() / 2), u.end());
    return u[u.size() / 2];
  };
  for (const auto& [u, what] : {std::pair{&u_se, "stderr"}, std::pair{&u_err, "error / t(0.975, 7)"}}) {
    const double n = below(*u, 1.0);
    std::printf("  %s: median |u| %.4f (t7: %.4f); %g of %g cells below it (bound %g +- %.0f)\n", what,
                median(*u), t7_median, n, K, K / 2, half);
    EXPECT_NEAR(n, K / 2, half) << what << " is not calibrated";
    // The same data with errors rescaled by 0.8 or 1.25 must fall outside the band (power).
    EXPECT_GT(std::abs(below(*u, 1.0 / 0.8) - K / 2), half) << what << ": cannot reject 0.8x errors";
    EXPECT_GT(std::abs(below(*u, 1.0 / 1.25) - K / 2), half) << what << ": cannot reject 1.25x errors";
  }
  // The values themselves: the pooled deviation over all cells against its standard error.
  const double z = dev / std::sqrt(var);
  std::printf("  pooled deviation %.2f sigma (bound %.2f)\n", z, test::z_bound(3));
  EXPECT_LE(std::abs(z), test::z_bound(3));
}

}  // namespace
}  // namespace lg
