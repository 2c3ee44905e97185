// The light a guide emits along its length, from a cylinder_surface detector: flux per unit
// length (lm/m) in each axial band of cells, summed around the circumference. This is the
// figure a side-emitting pipe or a perforated bar is specified by.
//   forward tracer  from the per-batch counts of each band, so its standard error keeps the
//                   correlation of the band's cells (batch_estimate)
//   sppm / path     summed from the cell estimates, their errors added in quadrature (cells
//                   treated as independent)
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "analysis/detector_stats.h"

namespace lg {

struct axial_emission {
  std::vector<double> x_mm;          // band centres along the axis, from its middle
  std::vector<estimate> lm_per_m;
};

axial_emission axial_emission_from_counts(const irradiance_detector& d, const detector_counts& c,
                                          const trace_result& r, double total_flux_lm);
axial_emission axial_emission_from_cells(const irradiance_detector& d,
                                         const std::vector<estimate>& cell_lux);
nlohmann::json to_json(const axial_emission& a);

}  // namespace lg
