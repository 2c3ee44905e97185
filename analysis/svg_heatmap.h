// SVG heatmap of a grid of values with a colour scale from 0 to a maximum, for report pages.
// Grids larger than 96 x 96 are block-averaged so the page stays small.
#pragma once

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

namespace lg {

// A dark-blue -> yellow ramp (viridis-like, 5 stops) at t in [0, 1], as "#rrggbb".
std::string heatmap_colour(double t);

// Writes <figure> with an <svg>: values row-major, w x h, row 0 drawn at the top. The colour
// scale runs from 0 to scale_max; NaN (the default) takes the grid's own maximum. Heatmaps
// drawn side by side share scale_max so their colours compare. side_px: the longer side of
// the map in CSS pixels.
void svg_heatmap(std::ostream& out, const std::string& title, const std::string& unit,
                 std::vector<double> values, int w, int h, double scale_max = NAN,
                 double side_px = 320);

}  // namespace lg
