// Uniformity of an irradiance detector over its grid or a region of interest (ROI), each
// metric with a Monte Carlo standard error.
//
// Metrics (all scale-free, so they are computed on raw counts or lux alike):
//   min_over_max    min / max over the ROI cells
//   min_over_mean   min / mean over the ROI cells
//   cv              sigma / mu over the ROI cells (population sigma); lower is better
//   nine_point      min / max over 9 sample points at 1/6, 1/2, 5/6 of the ROI width and height
//   thirteen_point  min / max over those 9 plus 4 near-corner points at 1/12 and 11/12
// A sample point takes the value of the ROI cell containing it: cell ix0 + floor(f * n), so on
// an even cell count the 1/2 point picks the cell just above the centre.
// A metric is NaN (null in JSON, with "value_reason") when its denominator is zero (an unlit
// ROI); a null stderr, bias or error carries "stderr_reason" etc. the same way.
//
// Uncertainties:
//   forward tracer: from independent sub-samples of the photon batches. Split the B batches
//     at random into two halves, compute each metric on each half (N/2 photons each, disjoint,
//     so independent): (m_a - m_b)^2 / 4 estimates Var(m at N/2) / 2, averaged over 64
//     partitions. Quarters (N/4 photons) give Var(m at N/4) / 4 the same way. Both equal
//     Var(m at N) when the metric's standard error scales as 1/sqrt(N), as it does for a
//     smooth metric and for a minimum over many equally lit cells; in between (a few cells
//     competing for the minimum, gaps comparable to the noise) fewer cells compete as N grows
//     and the scaled variance rises, so the estimate extrapolates one halving further:
//     var = v_half + max(0, v_half - v_quarter). With fewer than 4 batches, v_half alone.
//     Why not the delete-one-batch jackknife (used before): min and max are not smooth
//     functions of the cell means, and the jackknife overstated their errors up to 2x on
//     evenly lit or sparse grids (min over near-equal cells switching cell between
//     replicates), which tests/analysis/uniformity_test.cpp and tests/cli/uniformity_seeds_test.cpp
//     now check against the spread over seeds.
//     Few photons in the dimmest cell: below low_count_photons (25, i.e. a 20 % Poisson
//     error on that cell alone) the min-based metrics are noise-dominated and biased low; the
//     result carries a warning. When every sub-sample's dimmest cell is empty but the full
//     sample's is not, the split variance is 0 and a min-based metric's standard error is
//     taken as its value / sqrt(photons in its dimmest cell), that cell's Poisson error.
//   sppm / path: parametric bootstrap from the per-cell standard errors (cells drawn as
//     independent normals, fixed seed, 200 replicates). SPPM kernels share photons between
//     neighbouring cells, so this ignores their correlation.
// Targets: "uniformity_targets": {"min_over_max": 0.8, "cv": 0.1} on a detector: pass when the
// value is >= the target (cv: <= the target).
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/detector_stats.h"

namespace lg {

inline constexpr int uniformity_metric_count = 5;
inline constexpr int low_count_photons = 25;
inline constexpr std::array<const char*, uniformity_metric_count> uniformity_metric_names = {
    "min_over_max", "min_over_mean", "cv", "nine_point", "thirteen_point"};
// Index of a metric name, or -1.
int uniformity_metric_index(const std::string& name);
// cv is better when lower; every other metric when higher.
inline bool uniformity_lower_is_better(int metric) { return metric == 2; }

// Cell index range [ix0, ix1) x [iy0, iy1) of a row-major nx x ny grid.
struct cell_range {
  int ix0 = 0, iy0 = 0, ix1 = 0, iy1 = 0;
  int nx() const { return ix1 - ix0; }
  int ny() const { return iy1 - iy0; }
};
inline cell_range full_grid(int nx, int ny) { return {0, 0, nx, ny}; }
// Cells whose centres lie in [x_min, x_max] x [y_min, y_max] (mm, detector frame); the range
// is empty when none does.
cell_range roi_cells(const irradiance_detector& d, double x_min, double y_min, double x_max,
                     double y_max);

// The 13 sample points as (ix, iy) cells of the range; the first 9 are the 9-point set.
std::array<std::array<int, 2>, 13> uniformity_points(const cell_range& roi);

using uniformity_values = std::array<double, uniformity_metric_count>;
// Metrics of row-major cell values (nx columns) over roi.
uniformity_values uniformity_metrics(const std::vector<double>& cells, int nx, const cell_range& roi);

struct uniformity_result {
  cell_range roi;
  std::array<estimate, uniformity_metric_count> metrics;
  std::string uncertainty;  // how the standard errors were obtained
  std::string warning;      // set when the dimmest ROI cell holds too few photons (forward)
};

// Forward tracer: from per-batch cell counts (split-sample variance over batches).
uniformity_result uniformity_from_batches(const detector_counts& c, int nx,
                                          const std::vector<uint64_t>& batch_photons,
                                          const cell_range& roi);
// SPPM / path: from cell estimates with standard errors (parametric bootstrap).
uniformity_result uniformity_from_cells(const std::vector<estimate>& cells, int nx,
                                        const cell_range& roi, uint64_t seed = 1);

// summary.json object: {metric: {value, stderr, bias, error[, target, pass]}, roi_cells,
// uncertainty[, pass]
// [, warning]}.
// targets is the detector's "uniformity_targets" object (or null).
nlohmann::json uniformity_json(const uniformity_result& u, const nlohmann::json& targets);

// Loss breakdown: fraction of the emitted photons per ledger channel with its binomial
// standard error sqrt(p (1 - p) / N) (photons are independent). Channel names as in
// summary.json's absorbed_by, plus detected, escaped and terminated.
nlohmann::json loss_breakdown_json(const photon_ledger& L, const std::vector<std::string>& materials,
                                   const std::vector<std::string>& media);

}  // namespace lg
