// Uniformity metrics against hand-computed values on synthetic grids and integer arithmetic
// (point sets on every grid up to 64 x 64), the region of interest, the low-count warning, the
// split-sample estimator's formula on a case it gives exactly, and the Monte Carlo
// uncertainties against the spread over 600 repeated synthetic runs (ratio of reported to
// actual standard error, pooled over the metrics, with the power to reject errors scaled by
// 0.8 or 1.25) on smooth, evenly lit and sparse grids.
#include "analysis/uniformity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "core/rng.h"

#include "tests/core/stats.h"

namespace lg {
namespace {

std::vector<double> iota_grid(int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = i + 1;
  return v;
}

TEST(uniformity_metrics, three_by_three_ramp) {
  // Cells 1..9: min 1, max 9, mean 5, population sigma sqrt(285/9 - 25) = sqrt(20/3).
  const auto m = uniformity_metrics(iota_grid(9), 3, full_grid(3, 3));
  EXPECT_DOUBLE_EQ(m[0], 1.0 / 9);
  EXPECT_DOUBLE_EQ(m[1], 1.0 / 5);
  EXPECT_NEAR(m[2], std::sqrt(20.0 / 3) / 5, 1e-14);
  // On 3 x 3 the 9 points are all cells and the near-corner points the corners.
  EXPECT_DOUBLE_EQ(m[3], 1.0 / 9);
  EXPECT_DOUBLE_EQ(m[4], 1.0 / 9);
}

TEST(uniformity_metrics, point_sets_on_six_by_six) {
  // 9 points at cells 1, 3, 5; near-corner points at cells 0 and 5.
  const auto p = uniformity_points(full_grid(6, 6));
  EXPECT_EQ(p[0], (std::array<int, 2>{1, 1}));
  EXPECT_EQ(p[4], (std::array<int, 2>{3, 3}));
  EXPECT_EQ(p[8], (std::array<int, 2>{5, 5}));
  EXPECT_EQ(p[9], (std::array<int, 2>{0, 0}));
  EXPECT_EQ(p[12], (std::array<int, 2>{5, 5}));
  std::vector<double> v(36, 10.0);
  v[0] = 2.0;           // (0, 0): a near-corner point only
  v[3 * 6 + 3] = 20.0;  // (3, 3): the centre point
  v[2 * 6 + 2] = 1.0;   // (2, 2): no sample point
  const auto m = uniformity_metrics(v, 6, full_grid(6, 6));
  EXPECT_DOUBLE_EQ(m[0], 1.0 / 20);
  EXPECT_DOUBLE_EQ(m[1], 1.0 / ((33 * 10.0 + 2 + 20 + 1) / 36));
  EXPECT_DOUBLE_EQ(m[3], 10.0 / 20);
  EXPECT_DOUBLE_EQ(m[4], 2.0 / 20);
}

TEST(uniformity_metrics, region_of_interest) {
  irradiance_detector d;
  d.width = 100;
  d.height = 50;
  d.nx = 10;
  d.ny = 5;  // cell centres x = -45, -35, ..., 45; y = -20, ..., 20
  const cell_range r = roi_cells(d, -30, -10, 10, 10);
  EXPECT_EQ(r.ix0, 2);
  EXPECT_EQ(r.ix1, 6);  // cells -30..-20 to 0..10, wholly inside
  EXPECT_EQ(r.iy0, 1);
  EXPECT_EQ(r.iy1, 4);  // -15..-5 and 5..15 half inside, -5..5 wholly
  EXPECT_EQ(r.share_of(2, 1), 0.5);
  EXPECT_EQ(r.share_of(3, 2), 1.0);
  EXPECT_EQ(roi_cells(d, 50, -10, 60, 10).nx(), 0);  // beyond the grid
  // Only ROI cells count: a dark cell outside it changes nothing. The mean weighs the half
  // rows by 1/2: (4 * 8 + (8 - 4)) / 8 over the weight 4 (0.5 + 1 + 0.5) = 8.
  std::vector<double> v(50, 4.0);
  v[0] = 0.0;
  v[2 * 10 + 3] = 8.0;
  const auto m = uniformity_metrics(v, 10, r);
  EXPECT_DOUBLE_EQ(m[0], 0.5);
  EXPECT_DOUBLE_EQ(m[1], 4.0 / (36.0 / 8));
}

TEST(uniformity_metrics, point_sets_match_integer_arithmetic_on_every_grid_up_to_64) {
  // A point at the fraction k/d of n cells from lo takes the cell lo + floor(k n / d) (README:
  // "a point takes the cell containing it"), computed here in integers: 9 points at 1/6,
  // 1/2, 5/6 (rows outer, columns inner), then the near-corner points at 1/12 and 11/12.
  // On 3 x 3 and 6 x 6 alone floor(n / 5) = floor(n / 6) and floor(0.9 n) = floor(11 n / 12).
  const auto at = [](int lo, int n, int k, int d) { return lo + std::min(n - 1, k * n / d); };
  for (int nx = 1; nx <= 64; ++nx)
    for (int ny = 1; ny <= 64; ++ny) {
      const int ix0 = nx % 5, iy0 = ny % 3;  // a region of interest away from the grid origin
      const cell_range roi{ix0, iy0, ix0 + nx, iy0 + ny, {}, {}};
      const auto p = uniformity_points(roi);
      int k = 0;
      for (int fy : {1, 3, 5})
        for (int fx : {1, 3, 5}) {
          ASSERT_EQ(p[k], (std::array<int, 2>{at(ix0, nx, fx, 6), at(iy0, ny, fy, 6)}))
              << nx << " x " << ny << ", point " << k;
          ++k;
        }
      for (int fy : {1, 11})
        for (int fx : {1, 11}) {
          ASSERT_EQ(p[k], (std::array<int, 2>{at(ix0, nx, fx, 12), at(iy0, ny, fy, 12)}))
              << nx << " x " << ny << ", point " << k;
          ++k;
        }
    }
  // The metrics read those cells: distinct values, so min and max name the cells.
  for (int n = 1; n <= 64; ++n) {
    const int w = n + 3;  // grid columns; the ROI starts at column 2, row 1
    const cell_range roi{2, 1, 2 + n, 1 + n};
    std::vector<double> v(size_t(w) * (n + 2));
    for (size_t i = 0; i < v.size(); ++i) v[i] = 1.0 + double((i * 7919) % 10007);
    double lo9 = HUGE_VAL, hi9 = -HUGE_VAL, lo13 = HUGE_VAL, hi13 = -HUGE_VAL;
    const auto take = [&](int ix, int iy, bool nine) {
      const double x = v[size_t(iy) * w + ix];
      lo13 = std::min(lo13, x), hi13 = std::max(hi13, x);
      if (nine) lo9 = std::min(lo9, x), hi9 = std::max(hi9, x);
    };
    for (int fy : {1, 3, 5})
      for (int fx : {1, 3, 5}) take(at(2, n, fx, 6), at(1, n, fy, 6), true);
    for (int fy : {1, 11})
      for (int fx : {1, 11}) take(at(2, n, fx, 12), at(1, n, fy, 12), false);
    const auto m = uniformity_metrics(v, w, roi);
    EXPECT_DOUBLE_EQ(m[3], lo9 / hi9) << n;
    EXPECT_DOUBLE_EQ(m[4], lo13 / hi13) << n;
  }
}

TEST(uniformity_metrics, region_of_interest_edges_through_cell_centres_halve_those_cells) {
  irradiance_detector d;
  d.width = 100;
  d.height = 50;
  d.nx = 10;
  d.ny = 5;  // cell centres x = -45, -35, ..., 45; y = -20, ..., 20 (exact in binary)
  cell_range r = roi_cells(d, -25, -20, 25, 20);  // every edge on a row or column of centres
  EXPECT_EQ(r.ix0, 2);  // -30..-20, half inside
  EXPECT_EQ(r.ix1, 8);  // 20..30, half inside
  EXPECT_EQ(r.iy0, 0);
  EXPECT_EQ(r.iy1, 5);
  EXPECT_EQ(r.share_of(2, 2), 0.5);  // half cells count for the min-based metrics
  EXPECT_TRUE(r.counts(2, 2));
  EXPECT_EQ(r.share_of(2, 0), 0.25);  // a quarter: the corner cell does not
  EXPECT_FALSE(r.counts(2, 0));
  EXPECT_EQ(r.share_of(4, 2), 1.0);
  // A zero-width rectangle covers no area, so no cell.
  r = roi_cells(d, 15, -20, 15, 20);
  EXPECT_EQ(r.nx(), 0);
}

// Per-batch counts of a grid whose cell k holds total[k] photons, spread over the batches.
detector_counts spread_counts(const std::vector<uint64_t>& total, int batches) {
  detector_counts c;
  c.cells = int(total.size());
  c.batches = batches;
  c.counts.assign(size_t(batches) * total.size(), 0);
  for (size_t k = 0; k < total.size(); ++k)
    for (uint64_t i = 0; i < total[k]; ++i) ++c.counts[size_t((i + k) % batches) * total.size() + k];
  return c;
}

TEST(uniformity_batches, warns_when_the_dimmest_roi_cell_holds_under_25_photons) {
  // README: "a detector whose dimmest cell holds under 25 photons gets a warning".
  const std::vector<uint64_t> bp(16, 1000);
  for (uint64_t dim : {0, 1, 4, 5, 24, 25, 26, 400}) {
    std::vector<uint64_t> total(16, 1000);
    total[5] = dim;  // inside the 2 x 2 ROI of a 4 x 4 grid
    total[0] = 3;    // outside it: never counts
    const auto u = uniformity_from_batches(spread_counts(total, 16), 4, bp, {1, 1, 3, 3});
    if (dim == 0) {
      // Lit neighbours at 1000 photons: an empty cell is outside the light, not short of photons.
      EXPECT_NE(u.warning.find("outside the light"), std::string::npos) << u.warning;
      EXPECT_EQ(u.warning.find("trace more photons"), std::string::npos) << u.warning;
    } else if (dim < 25) {
      EXPECT_NE(u.warning.find("the dimmest cell holds " + std::to_string(dim) + " photons (< 25)"),
                std::string::npos) << dim << ": '" << u.warning << "'";
    } else {
      EXPECT_EQ(u.warning, "") << dim;
    }
  }
  // The whole grid: the dark corner cell is the dimmest.
  std::vector<uint64_t> total(16, 1000);
  total[0] = 24;
  EXPECT_NE(uniformity_from_batches(spread_counts(total, 16), 4, bp, full_grid(4, 4)).warning, "");
  total[0] = 25;
  EXPECT_EQ(uniformity_from_batches(spread_counts(total, 16), 4, bp, full_grid(4, 4)).warning, "");
}

TEST(uniformity_metrics, unlit_grid_is_nan_and_fails_targets) {
  const auto m = uniformity_metrics(std::vector<double>(4, 0.0), 2, full_grid(2, 2));
  for (double x : m) EXPECT_TRUE(std::isnan(x));
  uniformity_result u;
  for (int i = 0; i < uniformity_metric_count; ++i) u.metrics[i] = {m[i], m[i]};
  const auto j = uniformity_json(u, {{"min_over_max", 0.5}});
  EXPECT_FALSE(j["pass"].get<bool>());
  EXPECT_TRUE(j["min_over_max"]["value"].is_null());
}

TEST(uniformity_metrics, targets_pass_and_fail) {
  uniformity_result u;
  u.metrics[0] = {0.85, 0.01};
  u.metrics[2] = {0.12, 0.01};
  auto j = uniformity_json(u, {{"min_over_max", 0.8}, {"cv", 0.1}});
  EXPECT_TRUE(j["min_over_max"]["pass"].get<bool>());
  EXPECT_FALSE(j["cv"]["pass"].get<bool>());  // cv: lower is better
  EXPECT_FALSE(j["pass"].get<bool>());
  EXPECT_FALSE(j["nine_point"].contains("pass"));
  j = uniformity_json(u, {{"cv", 0.2}});
  EXPECT_TRUE(j["pass"].get<bool>());
  EXPECT_FALSE(uniformity_json(u, nullptr).contains("pass"));
}

TEST(uniformity_batches, identical_batches_have_no_spread) {
  detector_counts c;
  c.cells = 4;
  c.batches = 4;
  for (int b = 0; b < 4; ++b)
    for (uint64_t k : {5, 10, 20, 40}) c.counts.push_back(k);
  const auto u = uniformity_from_batches(c, 2, {100, 100, 100, 100}, full_grid(2, 2));
  EXPECT_DOUBLE_EQ(u.metrics[0].value, 5.0 / 40);
  for (const auto& e : u.metrics) EXPECT_NEAR(e.stderr_, 0.0, 1e-15);
}

TEST(loss_breakdown, fractions_with_binomial_errors) {
  photon_ledger L;
  L.emitted = 1000;
  L.detected = 600;
  L.absorbed_surface = {0, 300};
  L.absorbed_bulk = {100};
  const auto j = loss_breakdown_json(L, {"unused", "silver"}, {"pmma"});
  EXPECT_DOUBLE_EQ(j["detected"]["fraction"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j["detected"]["stderr"].get<double>(), std::sqrt(0.6 * 0.4 / 1000));
  EXPECT_DOUBLE_EQ(j["surface:silver"]["fraction"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j["bulk:pmma"]["fraction"].get<double>(), 0.1);
  EXPECT_FALSE(j.contains("surface:unused"));
  EXPECT_DOUBLE_EQ(j["escaped"]["fraction"].get<double>(), 0.0);
}

// A synthetic forward run: N photons binned on a grid with cell probabilities proportional
// to p, photon i in batch i % B -- the statistics of the forward tracer's histogram. Each
// batch's counts are multinomial, drawn as chained binomials (cells x batches draws instead
// of one draw per photon).
detector_counts synthetic_run(const std::vector<double>& p, uint64_t n, int batches,
                              std::mt19937_64& rng) {
  detector_counts c;
  c.cells = int(p.size());
  c.batches = batches;
  c.counts.assign(size_t(batches) * p.size(), 0);
  double total = 0.0;
  for (double x : p) total += x;
  for (int b = 0; b < batches; ++b) {
    uint64_t left = n / batches + (uint64_t(b) < n % batches ? 1 : 0);
    double rest = total;  // probability mass of the cells not drawn yet
    for (size_t k = 0; k < p.size() && left > 0; ++k) {
      uint64_t x = left;
      if (k + 1 < p.size())
        x = std::binomial_distribution<uint64_t>(left, std::min(1.0, p[k] / rest))(rng);
      c.counts[size_t(b) * p.size() + k] = x;
      left -= x;
      rest -= p[k];
    }
  }
  return c;
}

// Values and reported standard errors of every metric over repeated runs of one case.
struct metric_runs {
  std::vector<std::vector<double>> value, se2;
  metric_runs() : value(uniformity_metric_count), se2(uniformity_metric_count) {}
  void add(const uniformity_result& u) {
    for (int i = 0; i < uniformity_metric_count; ++i) {
      value[i].push_back(u.metrics[i].value);
      se2[i].push_back(u.metrics[i].stderr_ * u.metrics[i].stderr_);
    }
  }
};

// Calibration of reported standard errors against the spread over runs, as the log ratio
// L = log(reported / actual) = 0.5 log(mean se^2 / s^2) with its Monte Carlo standard error
// from the per-run influence values 0.5 (se_r^2 / mean se^2 - (v_r - mean)^2 / s^2) (delta
// method). This needs no normality: the fourth moment of a min-based metric and the noise
// of the reported errors (and their correlation with the value) are in the influence values.
struct calibration {
  double log_ratio = 0.0, sd = 0.0;
  double ratio() const { return std::exp(log_ratio); }
};
struct case_calibration {
  std::array<calibration, uniformity_metric_count> metric;
  calibration pooled;  // mean over the metrics, its sd from the per-run mean influence
};
case_calibration calibrate(const metric_runs& m) {
  case_calibration c;
  const size_t R = m.value[0].size();
  std::vector<double> pooled_influence(R, 0.0);
  for (int i = 0; i < uniformity_metric_count; ++i) {
    double mean = 0.0, b = 0.0;
    for (size_t r = 0; r < R; ++r) mean += m.value[i][r] / R, b += m.se2[i][r] / R;
    double a = 0.0;
    for (double v : m.value[i]) a += (v - mean) * (v - mean) / (R - 1);
    std::vector<double> d(R);
    double dm = 0.0, dv = 0.0;
    for (size_t r = 0; r < R; ++r) {
      d[r] = 0.5 * (m.se2[i][r] / b - (m.value[i][r] - mean) * (m.value[i][r] - mean) / a);
      dm += d[r] / R;
      pooled_influence[r] += d[r] / uniformity_metric_count;
    }
    for (double x : d) dv += (x - dm) * (x - dm) / (R - 1);
    c.metric[i] = {0.5 * std::log(b / a), std::sqrt(dv / R)};
    c.pooled.log_ratio += c.metric[i].log_ratio / uniformity_metric_count;
  }
  double pm = 0.0, pv = 0.0;
  for (double x : pooled_influence) pm += x / R;
  for (double x : pooled_influence) pv += (x - pm) * (x - pm) / (R - 1);
  c.pooled.sd = std::sqrt(pv / R);
  return c;
}

// Passes when the ratio reported / actual stderr is in [lo, hi] (the estimator's systematic
// range) up to Monte Carlo noise at z.
void expect_ratio_in(const calibration& c, double lo, double hi, double z, const std::string& what) {
  EXPECT_GE(c.log_ratio + z * c.sd, std::log(lo))
      << what << ": reported / actual stderr " << c.ratio() << " (Monte Carlo sd of its log "
      << c.sd << "), systematic range [" << lo << ", " << hi << "]";
  EXPECT_LE(c.log_ratio - z * c.sd, std::log(hi))
      << what << ": reported / actual stderr " << c.ratio() << " (Monte Carlo sd of its log "
      << c.sd << "), systematic range [" << lo << ", " << hi << "]";
}

// A grid with a gradient and a distinct dimmest and brightest cell, so the metrics are smooth
// functions of the cell means (min and max do not switch cells between runs).
std::vector<double> gradient_grid(int nx, int ny) {
  std::vector<double> p(size_t(nx) * ny);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) p[size_t(iy) * nx + ix] = 1.0 + 0.15 * ix + 0.1 * iy;
  p[0] = 0.6;
  p[p.size() - 1] = 3.0;
  return p;
}

// Cell probabilities of three regimes: smooth (gradient_grid); evenly lit (min and max over
// many equal cells: the jackknife overstated their errors ~2x here); a point source 100 mm
// over a 240 mm plane (four equal dim corners with about 30 photons each, a peaked centre).
struct grid_case {
  const char* name;
  int nx;
  uint64_t photons;
  std::vector<double> p;
};
std::vector<grid_case> grid_cases() {
  std::vector<double> point(144);
  for (int iy = 0; iy < 12; ++iy)
    for (int ix = 0; ix < 12; ++ix) {
      const double x = -110 + 20 * ix, y = -110 + 20 * iy;
      point[size_t(iy) * 12 + ix] = std::pow(x * x + y * y + 1e4, -1.5);  // cos / r^2
    }
  return {{"gradient", 6, 60000, gradient_grid(6, 6)},
          {"even", 10, 60000, std::vector<double>(100, 1.0)},
          {"point", 12, 15000, point}};
}

// Systematic ranges of reported / actual stderr. The split-sample estimate is conservative
// by design: max(0, v_half - v_quarter) adds the positive part of that difference's noise,
// -3 % to +13 % per metric on these grids (about +3 % pooled over the metrics, +1 % to +8 %
// by case over seeds); where a few cells compete for the minimum the extrapolation falls short
// by up to 10 %. Pooled over the five metrics a case is allowed [0.95, 1.12]: at 600 runs the
// Monte Carlo sd of the pooled log ratio is about 0.02, so errors scaled by 0.8 or 1.25 are
// rejected (by at least one case) with probability > 0.999. Each metric alone: [0.9, 1.15],
// sd about 0.04 (this only catches a single metric whose errors are off by 30 % or more).
constexpr double split_pooled_lo = 0.95, split_pooled_hi = 1.12;
constexpr double split_metric_lo = 0.9, split_metric_hi = 1.15;

TEST(uniformity_batches, split_sample_errors_are_calibrated_against_the_spread_over_runs) {
  const int runs = 600, batches = 16;
  const auto cases = grid_cases();
  const int checks = int(cases.size()) * (1 + uniformity_metric_count);
  for (const grid_case& g : cases) {
    SCOPED_TRACE(g.name);
    const int nx = g.nx, ny = int(g.p.size()) / nx;
    std::mt19937_64 rng(hash_combine(test::test_seed(), uint64_t(nx)));
    std::vector<uint64_t> bp(batches, g.photons / batches);
    metric_runs m;
    for (int r = 0; r < runs; ++r)
      m.add(uniformity_from_batches(synthetic_run(g.p, g.photons, batches, rng), nx, bp,
                                    full_grid(nx, ny)));
    const case_calibration c = calibrate(m);
    std::printf("  %-8s pooled %.3f (sd of log %.4f); per metric", g.name, c.pooled.ratio(), c.pooled.sd);
    for (const calibration& x : c.metric) std::printf(" %.3f", x.ratio());
    std::printf("\n");
    expect_ratio_in(c.pooled, split_pooled_lo, split_pooled_hi, test::z_bound(checks),
                    std::string(g.name) + " pooled");
    for (int i = 0; i < uniformity_metric_count; ++i)
      expect_ratio_in(c.metric[i], split_metric_lo, split_metric_hi, test::z_bound(checks),
                      std::string(g.name) + " " + uniformity_metric_names[i]);
  }
}

TEST(uniformity_batches, half_quarter_extrapolation_is_exact_on_four_batches) {
  // Two cells, four batches, chosen so that every partition gives the same answer and the
  // estimator is known exactly. Batches 1-3 hold (3, 6) photons, batch 4 holds (5, 4).
  // min_over_max of a sum of batches: 0.5 for batches from 1-3 alone, 0.8 for any group that
  // holds batch 4 (8/10 for a pair, 4/5 alone): the minimum switches cell.
  //   halves (every pairing puts batch 4 with one other): values 0.8 and 0.5, sample
  //     variance 0.045, times per / B = 1/2: v_half = 0.0225
  //   quarters (single batches): 0.5, 0.5, 0.5, 0.8, sample variance 0.0225, times 1/4:
  //     v_quarter = 0.005625
  //   var = v_half + max(0, v_half - v_quarter) = 0.039375
  detector_counts c;
  c.cells = 2;
  c.batches = 4;
  c.counts = {3, 6, 3, 6, 3, 6, 5, 4};
  const cell_range roi = full_grid(2, 1);
  const auto u = uniformity_from_batches(c, 2, {9, 9, 9, 9}, roi);
  EXPECT_DOUBLE_EQ(u.metrics[0].value, 14.0 / 22);  // (3 * 3 + 5) / (3 * 6 + 4)
  EXPECT_NEAR(u.metrics[0].stderr_, std::sqrt(0.039375), 1e-12);
  // nine_point and thirteen_point sample both cells of a 2 x 1 grid: the same metric.
  EXPECT_NEAR(u.metrics[3].stderr_, std::sqrt(0.039375), 1e-12);
  EXPECT_NEAR(u.metrics[4].stderr_, std::sqrt(0.039375), 1e-12);

  // Quarter variance above the half variance: no extrapolation (the max(0, .) clamp).
  // Batches 1-3 (1, 2), batch 4 (5, 1): 0.5 without batch 4, (6, 3) -> 0.5 for a pair with it,
  // 0.2 for batch 4 alone. v_half = 0, v_quarter = 0.09 / 16: var = 0.
  c.counts = {1, 2, 1, 2, 1, 2, 5, 1};
  const auto w = uniformity_from_batches(c, 2, {3, 3, 3, 3}, roi);
  EXPECT_DOUBLE_EQ(w.metrics[0].value, 7.0 / 8);  // (8, 7)
  EXPECT_NEAR(w.metrics[0].stderr_, 0.0, 1e-12);
}

TEST(uniformity_cells, bootstrap_errors_are_calibrated_against_the_spread_over_runs) {
  // Cells drawn as independent normals with known standard errors (as sppm and path cells
  // are, up to kernel correlations), the bootstrap's errors against the spread over runs.
  // Smooth metrics on two gradient grids (errors 2 % of the value, and Poisson-like errors
  // proportional to its square root), the dimmest and brightest cells well apart from the
  // next, so the bootstrap has no systematic error beyond its 200 replicates: range
  // [0.95, 1.05] pooled and [0.9, 1.1] per metric. At 600 runs the sd of the pooled log
  // ratio is about 0.02: errors scaled by 0.8 or 1.25 are rejected with probability > 0.999.
  const int runs = 600;
  struct cell_case {
    const char* name;
    int nx;
    std::vector<double> mean, sigma;
  };
  std::vector<cell_case> cases(2);
  cases[0] = {"gradient", 6, gradient_grid(6, 6), {}};
  for (double p : cases[0].mean) cases[0].sigma.push_back(0.02 * p);
  cases[1] = {"poisson", 8, gradient_grid(8, 8), {}};
  for (double p : cases[1].mean) cases[1].sigma.push_back(0.03 * std::sqrt(p));
  const int checks = int(cases.size()) * (1 + uniformity_metric_count);
  for (const cell_case& g : cases) {
    SCOPED_TRACE(g.name);
    std::mt19937_64 rng(hash_combine(test::test_seed(), uint64_t(g.nx)));
    std::normal_distribution<double> z;
    metric_runs m;
    for (int r = 0; r < runs; ++r) {
      std::vector<estimate> cells(g.mean.size());
      for (size_t k = 0; k < cells.size(); ++k)
        cells[k] = {g.mean[k] + g.sigma[k] * z(rng), g.sigma[k]};
      m.add(uniformity_from_cells(cells, g.nx, full_grid(g.nx, int(cells.size()) / g.nx),
                                  uint64_t(r) + 1));
    }
    const case_calibration c = calibrate(m);
    std::printf("  %-8s pooled %.3f (sd of log %.4f); per metric", g.name, c.pooled.ratio(), c.pooled.sd);
    for (const calibration& x : c.metric) std::printf(" %.3f", x.ratio());
    std::printf("\n");
    expect_ratio_in(c.pooled, 0.95, 1.05, test::z_bound(checks), std::string(g.name) + " pooled");
    for (int i = 0; i < uniformity_metric_count; ++i)
      expect_ratio_in(c.metric[i], 0.9, 1.1, test::z_bound(checks),
                      std::string(g.name) + " " + uniformity_metric_names[i]);
  }
}


// Rounding bound of a clipped area: each of the 4 corner terms of the circle formula (or each
// shoelace term of a clipped polygon) is a handful of correctly rounded operations on numbers
// up to `scale` (r^2, or the cell area), so 8 ulps per term, relative to the cell area.
double area_tolerance(int terms, double scale, double cell_area) {
  return terms * 8 * std::numeric_limits<double>::epsilon() * scale / cell_area;
}

TEST(roi_share, circle_against_closed_forms) {
  // A quarter disc: the unit circle about the cell's corner.
  EXPECT_NEAR(roi_share(roi_circle(0, 0, 1), 0, 0, 1, 1), pi / 4, area_tolerance(4, 1, 1));
  // Radius 1 < r < sqrt 2 about the corner of the unit cell: two triangles (0,0),(1,0),(1,s)
  // and (0,0),(s,1),(0,1) of area s / 2 each, s = sqrt(r^2 - 1), and the sector between
  // them, angle pi/2 - 2 atan(s): s + r^2 (pi/4 - atan s).
  for (double r : {1.05, 1.2, 1.4}) {
    const double t = std::sqrt(r * r - 1);
    EXPECT_NEAR(roi_share(roi_circle(0, 0, r), 0, 0, 1, 1), t + r * r * (pi / 4 - std::atan(t)),
                area_tolerance(4, r * r, 1)) << r;
  }
  // A circular segment: radius 2 about (1, -1) above the chord 1 mm from its centre, on an
  // 8 x 2 cell spanning the segment: r^2 acos(d / r) - d sqrt(r^2 - d^2) = 4 pi / 3 - sqrt 3.
  EXPECT_NEAR(roi_share(roi_circle(1, -1, 2), -3, 0, 5, 2) * 16, 4 * pi / 3 - std::sqrt(3.0),
              16 * area_tolerance(4, 4, 16));
  // A circle wholly inside the cell: its whole area; a cell wholly inside: 1; apart: 0.
  EXPECT_NEAR(roi_share(roi_circle(0.5, 0.5, 0.3), 0, 0, 1, 1), pi * 0.09, area_tolerance(4, 0.09, 1));
  EXPECT_EQ(roi_share(roi_circle(0, 0, 10), 1, 1, 2, 2), 1.0);
  EXPECT_EQ(roi_share(roi_circle(0, 0, 1), 0.8, 0.8, 2, 2), 0.0);  // (0.8, 0.8) lies 1.13 out
}

TEST(roi_share, polygons_against_closed_forms_in_either_orientation) {
  const auto both = [](std::vector<std::array<double, 2>> v, double x0, double y0, double x1,
                       double y1, double want, const char* what) {
    const double tol = area_tolerance(int(v.size()) + 4, 1, 1);
    EXPECT_NEAR(roi_share(roi_polygon(v), x0, y0, x1, y1), want, tol) << what << " ccw";
    std::reverse(v.begin(), v.end());
    EXPECT_NEAR(roi_share(roi_polygon(v), x0, y0, x1, y1), want, tol) << what << " cw";
  };
  // The triangle x, y >= 0, x + y <= 2 on the cell [0.5, 1.5] x [0, 1]: height 1 up to x = 1,
  // then 2 - x: 0.5 + integral of (2 - x) over [1, 1.5] = 0.5 + 0.375.
  both({{0, 0}, {2, 0}, {0, 2}}, 0.5, 0, 1.5, 1, 0.875, "triangle");
  // The unit triangle's diagonal through the unit cell: half of it.
  both({{0, 0}, {1, 0}, {0, 1}}, 0, 0, 1, 1, 0.5, "half cell");
  // A concave L: [0,2] x [0,1] and [0,1] x [1,2]; on [0.5,1.5]^2 it covers 0.5 + 0.25.
  both({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 0.5, 0.5, 1.5, 1.5, 0.75, "L");
  // Its notch alone: none.
  both({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 1.2, 1.2, 1.8, 1.8, 0.0, "notch");
  // A triangle inside the cell: its own area 1/2 * 0.4 * 0.3 over the cell's 1.
  both({{0.2, 0.2}, {0.6, 0.2}, {0.2, 0.5}}, 0, 0, 1, 1, 0.06, "inside");
}

TEST(roi_cells, a_square_polygon_is_the_rectangle_form) {
  irradiance_detector d;
  d.width = 90;
  d.height = 60;
  d.nx = 18;
  d.ny = 10;  // 5 x 6 mm cells; the square's edges cut cells at arbitrary shares
  const double x0 = -13.3, y0 = -7.1, x1 = 22.9, y1 = 17.4;
  const cell_range rect = roi_cells(d, x0, y0, x1, y1);
  for (bool ccw : {true, false}) {
    std::vector<std::array<double, 2>> v = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    if (!ccw) std::reverse(v.begin(), v.end());
    const cell_range poly = roi_cells(d, roi_polygon(v));
    ASSERT_EQ((std::array<int, 4>{poly.ix0, poly.iy0, poly.ix1, poly.iy1}),
              (std::array<int, 4>{rect.ix0, rect.iy0, rect.ix1, rect.iy1}));
    ASSERT_EQ(poly.share.size(), rect.share.size());
    for (size_t k = 0; k < rect.share.size(); ++k)
      EXPECT_NEAR(poly.share[k], rect.share[k], area_tolerance(8, 1, 1)) << k;
    EXPECT_EQ(uniformity_points(poly), uniformity_points(rect));
  }
  // The rectangle's shares are the products of its overlaps: cell (5, 3) spans x -20..-15
  // (wholly left of -13.3, share 0) and cell (6, 3) x -15..-10, y -12..-6: 3.3 / 5 * 1.1 / 6
  // (overlaps are differences of coordinates up to 45 and 30 mm, over 5 and 6 mm cells).
  EXPECT_EQ(rect.ix0, 6);
  EXPECT_EQ(rect.iy0, 3);
  EXPECT_NEAR(rect.share_of(6, 3), 3.3 / 5 * 1.1 / 6, area_tolerance(2, 45.0 * 30.0, 30.0));
  // Points at the fractions of the box: the centre (4.8, 5.15) lies in cell (9, 5) of 5 x 6 mm
  // cells counted from (-45, -30): x index floor(49.8 / 5) = 9, y floor(35.15 / 6) = 5.
  EXPECT_EQ(uniformity_points(rect)[4], (std::array<int, 2>{9, 5}));
}

TEST(roi_cells, sample_points_sit_at_the_standard_fractions_of_the_box) {
  // A rectangle over the whole of a 24 x 24 grid of 1 mm cells: the 9 points at 1/6, 1/2, 5/6
  // of the box (cells 4, 12, 20) and the 4 near-corner points at 1/12 and 11/12 (cells 2, 22),
  // as the cell-index form without a region places them.
  irradiance_detector d;
  d.width = d.height = 24;
  d.nx = d.ny = 24;
  const auto pts = uniformity_points(roi_cells(d, -12.0, -12.0, 12.0, 12.0));
  int k = 0;
  for (int y : {4, 12, 20})
    for (int x : {4, 12, 20}) EXPECT_EQ(pts[size_t(k++)], (std::array<int, 2>{x, y}));
  for (int y : {2, 22})
    for (int x : {2, 22}) EXPECT_EQ(pts[size_t(k++)], (std::array<int, 2>{x, y}));
  EXPECT_EQ(pts, uniformity_points(full_grid(24, 24)));
}

TEST(roi_cells, circle_shares_add_up_to_its_area_and_points_fall_inside) {
  irradiance_detector d;
  d.width = 24;
  d.height = 24;
  d.nx = 12;
  d.ny = 12;  // 2 mm cells
  const double r = 7.3;
  const cell_range c = roi_cells(d, roi_circle(1.1, -0.7, r));
  double area = 0.0;
  for (double s : c.share) area += 4.0 * s;
  EXPECT_NEAR(area, pi * r * r, area_tolerance(4 * int(c.share.size()), r * r, 1));
  // Every sample cell counts (at least half inside), though the 13-point set's near-corner
  // points (1/12 of the box from its corners, 5/6 r from the centre along each axis, so
  // 1.18 r away) lie outside the circle; the centre point takes the cell holding the centre.
  const auto pts = uniformity_points(c);
  for (const auto& p : pts) EXPECT_TRUE(c.counts(p[0], p[1])) << p[0] << ", " << p[1];
  EXPECT_EQ(pts[4], (std::array<int, 2>{6, 5}));  // (1.1 + 12) / 2, (-0.7 + 12) / 2
  // A near-corner point is clipped to the counted cell nearest it, on the circle's side.
  EXPECT_LT(pts[9][0], 6);
  EXPECT_LT(pts[9][1], 5);
}

TEST(uniformity_metrics, weights_by_share_against_hand_computed_values) {
  // Four 1 mm cells in a row over x -2..2; the ROI -1.25..1.25 holds them by 1/4, 1, 1, 1/4.
  irradiance_detector d;
  d.width = 4;
  d.height = 1;
  d.nx = 4;
  d.ny = 1;
  const cell_range r = roi_cells(d, -1.25, -0.5, 1.25, 0.5);
  ASSERT_EQ(r.share, (std::vector<double>{0.25, 1, 1, 0.25}));
  const std::vector<double> v = {1, 2, 4, 8};
  const auto m = uniformity_metrics(v, 4, r);
  // min / max over the counted cells 2 and 4 only; weighted mean (0.25 + 2 + 4 + 2) / 2.5 =
  // 3.3; weighted variance (0.25 * 2.3^2 + 1.3^2 + 0.7^2 + 0.25 * 4.7^2) / 2.5 = 3.61.
  EXPECT_DOUBLE_EQ(m[0], 0.5);
  EXPECT_DOUBLE_EQ(m[1], 2 / 3.3);
  // The variance is 14.5 - 10.89, each to a few ulps of 14.5; cv = sigma / mu moves by that
  // over 2 sigma mu.
  EXPECT_NEAR(m[2], 1.9 / 3.3, 8 * 14.5 * std::numeric_limits<double>::epsilon() / (2 * 1.9 * 3.3));
  // Points at x = -1.25 + 2.5 f: 1/12 (x = -1.04) falls in the quarter cell 1 and moves to
  // cell 2 next to it, 11/12 likewise to cell 3; 1/6, 1/2 (on an edge: the cell above) and 5/6
  // fall in cells 2, 3, 3. So the point sets see 2 and 4, never the outer cells' 1 and 8.
  EXPECT_DOUBLE_EQ(m[3], 0.5);
  EXPECT_DOUBLE_EQ(m[4], 0.5);
  // No cell at least half inside: the min-based metrics are undefined, cv still defined.
  const cell_range thin = roi_cells(d, -1.25, -0.5, -0.75, 0.5);  // 1/4 of two cells
  const auto t = uniformity_metrics(v, 4, thin);
  EXPECT_TRUE(std::isnan(t[0]) && std::isnan(t[1]) && std::isnan(t[3]) && std::isnan(t[4]));
  EXPECT_DOUBLE_EQ(t[2], 0.5 / 1.5);  // values 1, 2 equally weighted: sigma 0.5, mean 1.5
  uniformity_result u;
  u.roi = thin;
  for (int i = 0; i < uniformity_metric_count; ++i) u.metrics[i] = {t[i], 0.0};
  EXPECT_NE(uniformity_json(u, nullptr)["min_over_max"]["value_reason"].get<std::string>().find(
                "at least half inside"),
            std::string::npos);
}

TEST(uniformity_batches, no_warning_for_cells_outside_a_round_aperture) {
  // A 10 x 10 grid of 1 mm cells lit at 400 photons a cell inside a circle of radius 4, dark
  // outside (a round exit on a square detector).
  irradiance_detector d;
  d.width = d.height = 10;
  d.nx = d.ny = 10;
  const auto lit_counts = [&](uint64_t n) {
    std::vector<uint64_t> total(100, 0);
    for (int iy = 0; iy < 10; ++iy)
      for (int ix = 0; ix < 10; ++ix)
        if (std::hypot(d.cell_x(ix), d.cell_y(iy)) < 4.5) total[size_t(iy) * 10 + ix] = n;
    return total;
  };
  const std::vector<uint64_t> bp(16, 1000);
  const cell_range circle = roi_cells(d, roi_circle(0, 0, 4));
  // Every cell at least half inside the radius 4 circle has its centre within 4.5 of the centre.
  for (int iy = circle.iy0; iy < circle.iy1; ++iy)
    for (int ix = circle.ix0; ix < circle.ix1; ++ix)
      if (circle.counts(ix, iy)) {
        ASSERT_LT(std::hypot(d.cell_x(ix), d.cell_y(iy)), 4.5);
      }
  const auto in = uniformity_from_batches(spread_counts(lit_counts(400), 16), 10, bp, circle);
  EXPECT_EQ(in.warning, "");
  EXPECT_GT(in.metrics[0].value, 0.0);  // not 0 +- 0
  // The whole grid holds the dark corners: a warning, but not to trace more photons.
  const auto grid = uniformity_from_batches(spread_counts(lit_counts(400), 16), 10, bp, full_grid(10, 10));
  EXPECT_NE(grid.warning.find("outside the light"), std::string::npos) << grid.warning;
  EXPECT_EQ(grid.warning.find("trace more photons"), std::string::npos) << grid.warning;
  // Inside the aperture too few photons: then more photons would help, and it says so.
  const auto sparse = uniformity_from_batches(spread_counts(lit_counts(10), 16), 10, bp, circle);
  EXPECT_NE(sparse.warning.find("holds 10 photons (< 25)"), std::string::npos) << sparse.warning;
}

}  // namespace
}  // namespace lg
