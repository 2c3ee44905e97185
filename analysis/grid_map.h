// A detector's cell values as a grid with cell-centre coordinates: what the report pages and
// profiles need from any grid detector (an irradiance plane, or any nx x ny cell layout whose
// cell centres lie on axis-aligned coordinates, e.g. axial x azimuthal on a cylinder).
#pragma once

#include <string>
#include <vector>

#include "analysis/detector_stats.h"
#include "core/detector.h"

namespace lg {

struct grid_map {
  int nx = 0, ny = 0;
  std::vector<double> x, y;                // cell-centre coordinates, nx and ny of them (mm)
  std::string x_name = "x", y_name = "y";  // axis names for labels
  std::vector<estimate> cells;             // row-major, row iy = 0 at the low-y edge
  const estimate& at(int ix, int iy) const { return cells[size_t(iy) * nx + ix]; }
  // Values with the high-y row first, as a map is viewed (heatmaps, images).
  std::vector<double> top_down_values() const;
};

// Any detector shape: cells in its local frame (a cylinder unrolled: x axial, y arc length).
grid_map detector_map(const irradiance_detector& d, std::vector<estimate> cells);

// Parses a detector CSV as run writes it (a header, then rows of
// coord1,coord2,value,stderr with coord1 varying fastest) into an nx x ny map; axis names come
// from the header (`#` lines, as older runs wrote, are skipped). Throws std::runtime_error
// naming the file on a malformed table.
grid_map read_grid_csv(const std::string& path, int nx, int ny);

}  // namespace lg
