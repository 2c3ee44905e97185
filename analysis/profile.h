// Illuminance profiles of a grid detector along its two axes, what a designer reads off a
// goniometer-style line scan:
//   mean    per column (profile along x), the mean over all rows (the other axis); its
//           standard error sqrt(sum se_k^2) / n_rows takes the cells as independent (exact
//           up to the tiny multinomial covariance for the photon histogram; SPPM kernels share
//           photons between neighbours, so there it is a lower bound)
//   centre  the centre row: the middle row on an odd count, the mean of the two middle rows on
//           an even one (so the line runs through the detector centre either way)
// and the same along y with rows and columns swapped. Written as ID_profile.csv.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/grid_map.h"
#include "analysis/svg_chart.h"

namespace lg {

struct axis_profile {
  std::string axis;              // the map's axis name the profile runs along
  std::string across;            // the other axis
  std::vector<double> position;  // cell centres along the axis (mm)
  std::vector<estimate> mean;    // mean over the other axis
  std::vector<estimate> centre;  // centre line
};

// [0] along x (a value per column), [1] along y (a value per row).
std::array<axis_profile, 2> grid_profiles(const grid_map& m);

// A number for a results CSV (8 significant digits); "undefined" when not finite (e.g. the
// error of a run stopped after one pass), never nan or inf.
std::string csv_number(double v);

// The CSV, its header row first: axis,position_mm,illuminance_lux,stderr_lux,centre_lux,
// centre_stderr_lux (units and meanings in profile_csv_columns(), for its sidecar).
std::string profile_csv(const std::array<axis_profile, 2>& p);
// The columns of profile_csv: name, unit and meaning of each, in order.
nlohmann::json profile_csv_columns();

// A profile column as a chart line with its standard-error band.
chart_series profile_series(const std::string& name, const std::vector<double>& position,
                            const std::vector<estimate>& values);

}  // namespace lg
