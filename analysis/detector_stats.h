// Reductions of detector tallies into the numbers designers read: flux, efficiency, cell
// illuminance, each with a standard error from independent batches.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "core/detector.h"
#include "core/estimate.h"
#include "core/photon_tracer.h"

namespace lg {

// Mean and standard error of a quantity from per-batch counts, where batch b traced n_b
// photons of flux w_b = total_flux / n_b each: x_b = count_b * w_b * scale. Unbiased; the
// error bound is the Student-t interval of the batch means at `confidence`.
estimate batch_estimate(const std::vector<uint64_t>& batch_counts,
                        const std::vector<uint64_t>& batch_photons, double total_flux,
                        double scale, double confidence = 0.95);

struct detector_stats {
  std::string id;
  estimate flux_lm;
  estimate efficiency;  // flux / emitted flux
  double mean_lux = 0.0, min_lux = 0.0, max_lux = 0.0;
  std::vector<estimate> cell_lux;  // row-major, row iy = 0 at the detector's -y edge
};

// From histogram counts (forward tracer, or the SPPM photons as a cross-check).
detector_stats reduce_detector(const irradiance_detector& d, const detector_counts& c,
                               const trace_result& r, double total_flux_lm, double confidence = 0.95);
// From per-cell estimates (sppm, auto, path) and a flux estimate. With the detector, a surface
// receiver's cells that hold no face are undefined (NaN), and min, max and mean skip them.
detector_stats detector_from_cells(const std::string& id, std::vector<estimate> cells,
                                   estimate flux_lm, double total_flux_lm,
                                   const irradiance_detector* d = nullptr);
// A cell without a value (NaN throughout).
inline estimate undefined_cell() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {nan, nan, nan, nan};
}

}  // namespace lg
