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
// Region of interest (spec key uniformity_roi_mm, detector frame, mm): a rectangle
// [x_min, y_min, x_max, y_max], a circle {"circle": {"center": [x, y], "radius": r}} or a simple
// polygon {"polygon": [[x, y], ...]} (>= 3 vertices, either orientation). Each cell carries its
// share s in [0, 1] of its area inside the region (exact: the cell clipped by the rectangle,
// circle or polygon). The mean and cv weight each cell by s (an area average over the region).
// The min-based metrics (min_over_max, min_over_mean, the point sets) use the cells at least
// half inside (s >= min_cell_share): a cell mostly outside reads mostly the light outside,
// and a grid cell cut by a round aperture reads low in proportion to its share. The 9 and 13
// points sit at the fractions above of the region's bounding box (mm) and take the cell at
// least half inside that is nearest the point (the cell containing it when that one counts),
// so points outside a circle or polygon are clipped to it. Without a region (or for a region on
// cell edges) all this reduces to whole cells and the cell-index rule above.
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
//     result carries a warning to trace more photons. Only cells counted by the min-based
//     metrics (at least half inside the ROI) are considered. Cells with no photon while every
//     lit counted cell holds >= 25 are taken as outside the light (a step from >= 25 photons
//     to none is no Poisson fluctuation of a smooth field): more photons would not light them,
//     so the warning says the region reaches past the light instead. When every sub-sample's dimmest cell is empty but the full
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

// A cell counts for the min-based metrics when at least this share of it lies inside the ROI.
inline constexpr double min_cell_share = 0.5;

// Cell index range [ix0, ix1) x [iy0, iy1) of a row-major nx x ny grid, with each cell's share
// inside the ROI (row-major over the range; empty: every cell wholly inside) and, for a shaped
// ROI, its 13 sample cells (else they follow from the range, see uniformity_points).
struct cell_range {
  int ix0 = 0, iy0 = 0, ix1 = 0, iy1 = 0;
  std::vector<double> share{};
  std::optional<std::array<std::array<int, 2>, 13>> points{};
  int nx() const { return ix1 - ix0; }
  int ny() const { return iy1 - iy0; }
  // Share of grid cell (ix, iy), which must lie in the range.
  double share_of(int ix, int iy) const {
    return share.empty() ? 1.0 : share[size_t(iy - iy0) * size_t(nx()) + size_t(ix - ix0)];
  }
  bool counts(int ix, int iy) const { return share_of(ix, iy) >= min_cell_share; }
};
inline cell_range full_grid(int nx, int ny) {
  cell_range r;
  r.ix1 = nx;
  r.iy1 = ny;
  return r;
}

// A region of interest in the detector frame (mm), see the top of this file.
struct roi_shape {
  enum class kind { rectangle, circle, polygon };
  kind type = kind::rectangle;
  std::array<double, 4> box{};                  // rectangle: x_min, y_min, x_max, y_max
  std::array<double, 2> center{};               // circle
  double radius = 0.0;                          // circle
  std::vector<std::array<double, 2>> vertices;  // polygon
  // Bounding box [x_min, y_min, x_max, y_max].
  std::array<double, 4> bounds() const;
};
roi_shape roi_rectangle(double x_min, double y_min, double x_max, double y_max);
roi_shape roi_circle(double cx, double cy, double radius);
roi_shape roi_polygon(std::vector<std::array<double, 2>> vertices);
// A uniformity_roi_mm value as the spec reader accepted it (lightguide/spec_detectors.cpp).
roi_shape roi_from_json(const nlohmann::json& roi_mm);
// Exact share of the cell [x0, x1] x [y0, y1] (x0 < x1, y0 < y1) inside the region.
double roi_share(const roi_shape& roi, double x0, double y0, double x1, double y1);

// The cells overlapping the region with their shares and sample points; the range is empty
// when no cell overlaps it.
cell_range roi_cells(const irradiance_detector& d, const roi_shape& roi);
cell_range roi_cells(const irradiance_detector& d, const nlohmann::json& roi_mm);
cell_range roi_cells(const irradiance_detector& d, double x_min, double y_min, double x_max,
                     double y_max);

// The 13 sample points as (ix, iy) cells of the range; the first 9 are the 9-point set.
std::array<std::array<int, 2>, 13> uniformity_points(const cell_range& roi);

// A surface receiver's region: each cell's share further scaled by the part of it its faces
// cover (a cell without faces counts for nothing; one under half covered is out of the
// min-based metrics), and sample points on cells that count. Other detectors: roi as it is.
cell_range receiver_roi(const irradiance_detector& d, cell_range roi);

using uniformity_values = std::array<double, uniformity_metric_count>;
// Metrics of row-major cell values (nx columns) over roi.
uniformity_values uniformity_metrics(const std::vector<double>& cells, int nx, const cell_range& roi);

struct uniformity_result {
  cell_range roi;
  std::array<estimate, uniformity_metric_count> metrics;
  std::string uncertainty;  // how the standard errors were obtained
  std::string warning;      // set when the dimmest ROI cell holds too few photons (forward)
};

// Forward tracer: from per-batch cell counts (split-sample variance over batches). The metrics
// are scale-free, so counts serve as illuminance when every cell has one area; cell_scale
// (row-major over the grid, e.g. a receiver's lux per lumen of each cell) turns them into
// illuminance otherwise.
uniformity_result uniformity_from_batches(const detector_counts& c, int nx,
                                          const std::vector<uint64_t>& batch_photons,
                                          const cell_range& roi,
                                          const std::vector<double>& cell_scale = {});
// SPPM / path: from cell estimates with standard errors (parametric bootstrap).
uniformity_result uniformity_from_cells(const std::vector<estimate>& cells, int nx,
                                        const cell_range& roi, uint64_t seed = 1);

// summary.json object: {metric: {value, stderr, bias, error[, target, pass]}, roi_cells,
// uncertainty[, pass]
// [, warning]}.
// targets is the detector's "uniformity_targets" object (or null).
nlohmann::json uniformity_json(const uniformity_result& u, const nlohmann::json& targets);

// The ledger by place, largest first: absorbed at each surface (its "object/role" name), in each
// medium ("bulk:" + its object), at detectors' backs ("detector_back"); escaped after the
// last surface each photon met ("none": it met none); returned through each entrance port.
// Standard errors binomial, sqrt(p (1 - p) / N) of the fraction p of N emitted photons.
struct ledger_place {
  std::string channel;  // "absorbed", "escaped" or "returned"
  std::string where;
  double photons = 0.0;
  double fraction = 0.0, stderr_fraction = 0.0;
};
struct ledger_places {
  std::vector<ledger_place> entries;  // nonzero ones, largest first (ties: channel, name)
};
ledger_places ledger_by_place(const photon_ledger& L, const std::vector<std::string>& surfaces,
                              const std::vector<std::string>& media,
                              const std::vector<std::string>& entrances);

// Loss breakdown: fraction of the emitted photons per ledger channel with its binomial
// standard error sqrt(p (1 - p) / N) (photons are independent). Channel names as in
// summary.json's absorbed_by, plus detected, escaped and terminated.
nlohmann::json loss_breakdown_json(const photon_ledger& L, const std::vector<std::string>& materials,
                                   const std::vector<std::string>& media);

}  // namespace lg
