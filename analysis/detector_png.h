// Colour PNG maps for a results directory: ID.png per irradiance detector (viridis, drawn at the
// detector's aspect ratio, with a colour bar, its tick labels and the unit) and ID.png per
// luminance camera (viridis at the camera's own pixel count). The scale also goes into the PNG's
// tEXt entries ("Title", "Scale"). Written atomically (a temporary, then renamed).
#pragma once

#include <string>
#include <vector>

#include "analysis/results.h"
#include "core/detector.h"
#include "core/estimate.h"

namespace lg {

// Where the map lies in the image, in pixels (the colour bar is right of it).
struct png_map_layout {
  int width = 0, height = 0;                       // the whole image
  int map_x = 0, map_y = 0, map_w = 0, map_h = 0;  // the map: its top-left and size
  double scale_max = 0.0;                          // value drawn as the top of the colour bar
};

// values: row-major nx x ny, row 0 at the top; x_mm x y_mm: the map's size. The longer side
// of the map is 512 px; each image pixel takes the cell under its centre; NaN cells are grey.
// The colour scale runs from 0 to the largest finite value.
png_map_layout write_map_png(const std::string& path, const std::vector<double>& values, int nx,
                             int ny, double x_mm, double y_mm, const std::string& unit,
                             const std::string& title);

// ID.png of an irradiance detector: cells as detector_stats::cell_lux (row-major, row 0 at the
// -y edge), drawn with the +y edge at the top.
png_map_layout write_detector_png(const std::string& path, const irradiance_detector& d,
                                  const std::vector<estimate>& cell_lux,
                                  const std::string& quantity = "illuminance", const std::string& unit = "lux");

// The top of a camera's colour scale: the 99th percentile of its positive pixel values (1 when
// none is positive), so a few bright pixels (a glint, a firefly) do not leave the rest dark.
double camera_scale_max(const camera_stats& c);

// ID.png of a luminance camera: one image pixel per camera pixel, 0 to the 99th percentile of
// the positive pixel values (brighter pixels take the top colour; the scale is in tEXt).
void write_camera_png(const std::string& path, const camera_stats& c);

}  // namespace lg
