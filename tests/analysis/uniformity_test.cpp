// Uniformity metrics against hand-computed values on synthetic grids, and their Monte Carlo
// uncertainties against the spread over repeated synthetic runs (a chi-square test on the
// variance ratio, Bonferroni over the metrics), on smooth, evenly lit and sparse grids.
#include "analysis/uniformity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
  EXPECT_EQ(r.ix1, 6);  // centres -25, -15, -5, 5
  EXPECT_EQ(r.iy0, 1);
  EXPECT_EQ(r.iy1, 4);  // -10, 0, 10 (boundaries inclusive)
  EXPECT_EQ(roi_cells(d, 46, -10, 49, 10).nx(), 0);
  // Only ROI cells count: a dark cell outside it changes nothing.
  std::vector<double> v(50, 4.0);
  v[0] = 0.0;
  v[2 * 10 + 3] = 8.0;
  const auto m = uniformity_metrics(v, 10, r);
  EXPECT_DOUBLE_EQ(m[0], 0.5);
  EXPECT_DOUBLE_EQ(m[1], 4.0 / ((11 * 4.0 + 8) / 12));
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

// A synthetic forward run: N photons binned on an nx x ny grid with cell probabilities p,
// photon i in batch i % B -- the statistics of the forward tracer's histogram.
detector_counts synthetic_run(const std::vector<double>& p, uint64_t n, int batches,
                              std::mt19937_64& rng) {
  detector_counts c;
  c.cells = int(p.size());
  c.batches = batches;
  c.counts.assign(size_t(batches) * p.size(), 0);
  std::discrete_distribution<int> cell(p.begin(), p.end());
  for (uint64_t i = 0; i < n; ++i) ++c.counts[(i % batches) * p.size() + cell(rng)];
  return c;
}

// Variance-ratio check: s^2 / sigma^2 ~ chi2(R-1) when sigma is the true standard error.
// cases: how many such checks the test function makes (Bonferroni).
void expect_spread_matches(const std::vector<std::vector<double>>& values,
                           const std::vector<std::vector<double>>& stderrs, int cases = 1) {
  const int metrics = int(values.size());
  const double alpha = test::false_alarm / (metrics * cases);
  for (int i = 0; i < metrics; ++i) {
    const double R = double(values[i].size());
    double mean = 0.0, se2 = 0.0;
    for (size_t r = 0; r < values[i].size(); ++r) {
      mean += values[i][r] / R;
      se2 += stderrs[i][r] * stderrs[i][r] / R;
    }
    double ss = 0.0;
    for (double v : values[i]) ss += (v - mean) * (v - mean);
    const double chi2 = ss / se2;
    const double p_upper = test::chi_square_p_value(chi2, int(R) - 1);
    const double p_two = 2.0 * std::min(p_upper, 1.0 - p_upper);
    EXPECT_GT(p_two, alpha) << uniformity_metric_names[i] << ": spread over runs "
                            << std::sqrt(ss / (R - 1)) << ", mean reported stderr "
                            << std::sqrt(se2) << " (chi2 " << chi2 << ", dof " << R - 1 << ")";
  }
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
// over a 400 mm plane (four equal dim corners with few photons each, a peaked centre).
struct grid_case {
  const char* name;
  int nx;
  uint64_t photons;
  std::vector<double> p;
};
std::vector<grid_case> grid_cases() {
  std::vector<double> point(400);
  for (int iy = 0; iy < 20; ++iy)
    for (int ix = 0; ix < 20; ++ix) {
      const double x = -190 + 20 * ix, y = -190 + 20 * iy;
      point[size_t(iy) * 20 + ix] = std::pow(x * x + y * y + 1e4, -1.5);  // cos / r^2
    }
  return {{"gradient", 6, 60000, gradient_grid(6, 6)},
          {"even", 10, 60000, std::vector<double>(100, 1.0)},
          {"point", 20, 15000, point}};
}

TEST(uniformity_batches, split_sample_errors_match_spread_over_seeds) {
  const int runs = 100, batches = 16;
  const auto cases = grid_cases();
  for (const grid_case& g : cases) {
    SCOPED_TRACE(g.name);
    const int nx = g.nx, ny = int(g.p.size()) / nx;
    std::mt19937_64 rng(test::test_seed());
    std::vector<std::vector<double>> v(uniformity_metric_count), se(uniformity_metric_count);
    std::vector<uint64_t> bp(batches, g.photons / batches);
    for (int r = 0; r < runs; ++r) {
      const auto u = uniformity_from_batches(synthetic_run(g.p, g.photons, batches, rng), nx, bp,
                                             full_grid(nx, ny));
      for (int i = 0; i < uniformity_metric_count; ++i) {
        v[i].push_back(u.metrics[i].value);
        se[i].push_back(u.metrics[i].stderr_);
      }
    }
    expect_spread_matches(v, se, int(cases.size()));
  }
}

TEST(uniformity_cells, bootstrap_errors_match_spread_over_seeds) {
  const int nx = 6, ny = 6, runs = 100;
  const auto p = gradient_grid(nx, ny);
  std::mt19937_64 rng(test::test_seed());
  std::normal_distribution<double> z;
  std::vector<std::vector<double>> v(uniformity_metric_count), se(uniformity_metric_count);
  for (int r = 0; r < runs; ++r) {
    std::vector<estimate> cells(p.size());
    for (size_t k = 0; k < p.size(); ++k) {
      const double sigma = 0.02 * p[k];
      cells[k] = {p[k] + sigma * z(rng), sigma};
    }
    const auto u = uniformity_from_cells(cells, nx, full_grid(nx, ny), uint64_t(r) + 1);
    for (int i = 0; i < uniformity_metric_count; ++i) {
      v[i].push_back(u.metrics[i].value);
      se[i].push_back(u.metrics[i].stderr_);
    }
  }
  expect_spread_matches(v, se);
}

}  // namespace
}  // namespace lg
