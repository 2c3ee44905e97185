#include "analysis/uniformity.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace lg {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double ratio(double a, double b) {
  return b > 0.0 ? a / b : nan;
}

// Standard error of bootstrap replicates: sqrt(scale * sum of squared deviations).
double spread(const std::vector<double>& x, double scale) {
  if (x.size() < 2) return 0.0;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= double(x.size());
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return std::sqrt(ss * scale);
}

constexpr int split_partitions = 64;

// Mean over random partitions of the batches into g equal groups of per = floor(B / g) batches
// (a remainder left out) of the groups' sample variance of each metric times per / B: an
// estimate of Var(metric at n photons) * n / N for groups of n = N per / B photons. Partitions
// where a group's metric is undefined are skipped for that metric.
struct split_result {
  uniformity_values var;
  std::array<bool, uniformity_metric_count> all_zero;  // the metric was 0 in every group
};
split_result split_variance(const detector_counts& c, int nx, const cell_range& roi, int g,
                            std::mt19937_64& rng) {
  const int B = c.batches, per = B / g;
  std::vector<int> order(B);
  for (int b = 0; b < B; ++b) order[b] = b;
  std::array<double, uniformity_metric_count> sum{};
  std::array<int, uniformity_metric_count> used{};
  split_result r;
  r.all_zero.fill(true);
  std::vector<uniformity_values> m(g);
  std::vector<double> cells(c.cells);
  for (int p = 0; p < split_partitions; ++p) {
    std::shuffle(order.begin(), order.end(), rng);
    for (int k = 0; k < g; ++k) {
      std::fill(cells.begin(), cells.end(), 0.0);
      for (int j = k * per; j < (k + 1) * per; ++j)
        for (int q = 0; q < c.cells; ++q)
          cells[q] += double(c.counts[size_t(order[j]) * c.cells + q]);
      m[k] = uniformity_metrics(cells, nx, roi);
    }
    for (int i = 0; i < uniformity_metric_count; ++i) {
      double mean = 0.0, ss = 0.0;
      bool defined = true;
      for (const auto& x : m) {
        mean += x[i] / g;
        defined = defined && !std::isnan(x[i]);
        r.all_zero[i] = r.all_zero[i] && x[i] == 0.0;
      }
      if (!defined) continue;
      for (const auto& x : m) ss += (x[i] - mean) * (x[i] - mean);
      sum[i] += ss / (g - 1) * per / B;
      ++used[i];
    }
  }
  for (int i = 0; i < uniformity_metric_count; ++i) r.var[i] = used[i] ? sum[i] / used[i] : nan;
  return r;
}

}  // namespace

int uniformity_metric_index(const std::string& name) {
  for (int i = 0; i < uniformity_metric_count; ++i)
    if (name == uniformity_metric_names[i]) return i;
  return -1;
}

cell_range roi_cells(const irradiance_detector& d, double x_min, double y_min, double x_max,
                     double y_max) {
  cell_range r{d.nx, d.ny, 0, 0};
  for (int ix = 0; ix < d.nx; ++ix)
    if (d.cell_x(ix) >= x_min && d.cell_x(ix) <= x_max) {
      r.ix0 = std::min(r.ix0, ix);
      r.ix1 = std::max(r.ix1, ix + 1);
    }
  for (int iy = 0; iy < d.ny; ++iy)
    if (d.cell_y(iy) >= y_min && d.cell_y(iy) <= y_max) {
      r.iy0 = std::min(r.iy0, iy);
      r.iy1 = std::max(r.iy1, iy + 1);
    }
  if (r.ix1 <= r.ix0 || r.iy1 <= r.iy0) return {0, 0, 0, 0};
  return r;
}

std::array<std::array<int, 2>, 13> uniformity_points(const cell_range& roi) {
  const auto at = [](int lo, int n, double f) {
    return lo + std::clamp(int(std::floor(f * n)), 0, n - 1);
  };
  std::array<std::array<int, 2>, 13> p{};
  int k = 0;
  for (double fy : {1.0 / 6, 0.5, 5.0 / 6})
    for (double fx : {1.0 / 6, 0.5, 5.0 / 6})
      p[k++] = {at(roi.ix0, roi.nx(), fx), at(roi.iy0, roi.ny(), fy)};
  for (double fy : {1.0 / 12, 11.0 / 12})
    for (double fx : {1.0 / 12, 11.0 / 12})
      p[k++] = {at(roi.ix0, roi.nx(), fx), at(roi.iy0, roi.ny(), fy)};
  return p;
}

uniformity_values uniformity_metrics(const std::vector<double>& cells, int nx,
                                     const cell_range& roi) {
  uniformity_values m;
  m.fill(nan);
  if (roi.nx() <= 0 || roi.ny() <= 0) return m;
  double lo = HUGE_VAL, hi = -HUGE_VAL, sum = 0.0, sum2 = 0.0;
  for (int iy = roi.iy0; iy < roi.iy1; ++iy)
    for (int ix = roi.ix0; ix < roi.ix1; ++ix) {
      const double v = cells[size_t(iy) * nx + ix];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
      sum2 += v * v;
    }
  const double n = double(roi.nx()) * roi.ny();
  const double mean = sum / n;
  m[0] = ratio(lo, hi);
  m[1] = ratio(lo, mean);
  m[2] = ratio(std::sqrt(std::max(0.0, sum2 / n - mean * mean)), mean);
  const auto pts = uniformity_points(roi);
  double plo = HUGE_VAL, phi = -HUGE_VAL;
  for (int k = 0; k < 13; ++k) {
    const double v = cells[size_t(pts[k][1]) * nx + pts[k][0]];
    plo = std::min(plo, v);
    phi = std::max(phi, v);
    if (k == 8) m[3] = ratio(plo, phi);
  }
  m[4] = ratio(plo, phi);
  return m;
}

uniformity_result uniformity_from_batches(const detector_counts& c, int nx,
                                          const std::vector<uint64_t>& batch_photons,
                                          const cell_range& roi) {
  uniformity_result u;
  u.roi = roi;
  const int B = c.batches;
  std::vector<double> total(c.cells, 0.0);
  for (int b = 0; b < B; ++b)
    for (int k = 0; k < c.cells; ++k) total[k] += double(c.counts[size_t(b) * c.cells + k]);
  const uniformity_values full = uniformity_metrics(total, nx, roi);
  // Fixed seed: the partitions are part of the estimator, so results stay reproducible.
  std::mt19937_64 rng(0x9e3779b97f4a7c15ull);
  const split_result half = split_variance(c, nx, roi, 2, rng);
  const bool quarter_ok = B >= 4;
  const split_result quarter = quarter_ok ? split_variance(c, nx, roi, 4, rng) : half;
  u.uncertainty =
      quarter_ok
          ? "variance of independent half samples, extrapolated from quarter samples (" +
                std::to_string(split_partitions) + " random partitions of " + std::to_string(B) +
                " photon batches)"
          : "variance of independent half samples of " + std::to_string(B) + " photon batches";
  // Photons in the dimmest cell of the ROI and of each sample-point set.
  double n_min = HUGE_VAL, n_min9 = HUGE_VAL, n_min13 = HUGE_VAL;
  for (int iy = roi.iy0; iy < roi.iy1; ++iy)
    for (int ix = roi.ix0; ix < roi.ix1; ++ix) n_min = std::min(n_min, total[size_t(iy) * nx + ix]);
  if (roi.nx() > 0 && roi.ny() > 0) {
    const auto pts = uniformity_points(roi);
    for (int k = 0; k < 13; ++k) {
      n_min13 = std::min(n_min13, total[size_t(pts[k][1]) * nx + pts[k][0]]);
      if (k == 8) n_min9 = n_min13;
    }
  }
  const double dimmest[uniformity_metric_count] = {n_min, n_min, nan, n_min9, n_min13};
  for (int i = 0; i < uniformity_metric_count; ++i) {
    u.metrics[i].value = full[i];
    double v = half.var[i] + std::max(0.0, half.var[i] - quarter.var[i]);
    if (half.all_zero[i] && full[i] > 0.0 && dimmest[i] > 0.0) v = full[i] * full[i] / dimmest[i];
    u.metrics[i].stderr_ = std::isnan(full[i]) ? nan : std::sqrt(v);
  }
  if (n_min < low_count_photons)
    u.warning = "the dimmest cell holds " + std::to_string(uint64_t(n_min)) + " photons (< " +
                std::to_string(low_count_photons) +
                "): min-based metrics are noise-dominated and biased low; trace more photons";
  (void)batch_photons;  // the metrics are scale-free: group sums need no normalisation
  return u;
}

uniformity_result uniformity_from_cells(const std::vector<estimate>& cells, int nx,
                                        const cell_range& roi, uint64_t seed) {
  constexpr int replicates = 200;
  uniformity_result u;
  u.roi = roi;
  u.uncertainty = "parametric bootstrap from per-cell standard errors (" +
                  std::to_string(replicates) + " replicates, cells taken as independent)";
  std::vector<double> v(cells.size());
  for (size_t k = 0; k < cells.size(); ++k) v[k] = cells[k].value;
  const uniformity_values full = uniformity_metrics(v, nx, roi);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z;
  std::vector<std::vector<double>> reps(uniformity_metric_count);
  for (int r = 0; r < replicates; ++r) {
    for (size_t k = 0; k < cells.size(); ++k) v[k] = cells[k].value + cells[k].stderr_ * z(rng);
    const uniformity_values m = uniformity_metrics(v, nx, roi);
    for (int i = 0; i < uniformity_metric_count; ++i) reps[i].push_back(m[i]);
  }
  for (int i = 0; i < uniformity_metric_count; ++i) {
    u.metrics[i].value = full[i];
    u.metrics[i].stderr_ = std::isnan(full[i]) ? nan : spread(reps[i], 1.0 / (replicates - 1));
  }
  return u;
}

// NaN stays a number inside nlohmann::json; make it null so readers see "undefined".
nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

nlohmann::json uniformity_json(const uniformity_result& u, const nlohmann::json& targets) {
  nlohmann::json j = nlohmann::json::object();
  bool any_target = false, all_pass = true;
  for (int i = 0; i < uniformity_metric_count; ++i) {
    const char* name = uniformity_metric_names[i];
    const estimate& e = u.metrics[i];
    nlohmann::json m = {{"value", number_or_null(e.value)},
                        {"stderr", number_or_null(e.stderr_)},
                        {"bias", number_or_null(e.bias)},
                        {"error", number_or_null(e.error)}};
    // Every null says why: a reader must not have to guess whether a number went missing.
    const char* dark = i == 1 || i == 2
                           ? "undefined: the mean over the region is 0 (no light reached it)"
                           : "undefined: the brightest of its cells is 0 (no light reached them)";
    const char* spread = !std::isfinite(e.value) ? "undefined: so is the value"
                         : "undefined: the metric is undefined (no light) in every sub-sample or "
                           "replicate its spread is taken from; trace more photons";
    if (!std::isfinite(e.value)) m["value_reason"] = dark;
    if (!std::isfinite(e.stderr_)) m["stderr_reason"] = spread;
    if (!std::isfinite(e.bias)) m["bias_reason"] = spread;
    if (!std::isfinite(e.error)) m["error_reason"] = spread;
    if (targets.is_object() && targets.contains(name)) {
      const double t = targets[name].get<double>();
      const bool pass =
          !std::isnan(e.value) && (uniformity_lower_is_better(i) ? e.value <= t : e.value >= t);
      m["target"] = t;
      m["pass"] = pass;
      any_target = true;
      all_pass = all_pass && pass;
    }
    j[name] = m;
  }
  j["roi_cells"] = {u.roi.ix0, u.roi.iy0, u.roi.ix1, u.roi.iy1};
  j["uncertainty"] = u.uncertainty;
  if (any_target) j["pass"] = all_pass;
  if (!u.warning.empty()) j["warning"] = u.warning;
  return j;
}

nlohmann::json loss_breakdown_json(const photon_ledger& L,
                                   const std::vector<std::string>& materials,
                                   const std::vector<std::string>& media) {
  nlohmann::json j = nlohmann::json::object();
  if (L.emitted == 0) return j;
  const double n = double(L.emitted);
  const auto add = [&](const std::string& name, uint64_t count) {
    const double p = double(count) / n;
    j[name] = {{"fraction", p}, {"stderr", std::sqrt(p * (1.0 - p) / n)}};
  };
  add("detected", L.detected);
  for (size_t m = 0; m < L.absorbed_surface.size(); ++m)
    if (L.absorbed_surface[m]) add("surface:" + materials[m], L.absorbed_surface[m]);
  for (size_t m = 0; m < L.absorbed_bulk.size(); ++m)
    if (L.absorbed_bulk[m]) add("bulk:" + media[m], L.absorbed_bulk[m]);
  if (L.absorbed_detector_back) add("detector_back", L.absorbed_detector_back);
  add("escaped", L.escaped);
  add("returned", L.returned);
  add("terminated", L.terminated);
  return j;
}

}  // namespace lg
