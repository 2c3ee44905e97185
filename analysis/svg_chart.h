// SVG charts for report pages: horizontal bars with error bars, and line charts with error
// bands. Plain SVG (no scripts or fonts), sized in CSS pixels.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace lg {

struct chart_bar {
  std::string label;
  double value = 0.0;
  double error = 0.0;  // one standard error, drawn as a whisker of +-error; 0 draws none
};

// Horizontal bars from 0, one per row, scaled to the largest value + error (at least
// axis_max when given, e.g. 1 for fractions). NaN values are labelled "undefined" with no bar.
// percent: values are fractions, labelled in %.
void svg_bar_chart(std::ostream& out, const std::string& title, const std::vector<chart_bar>& bars,
                   bool percent = false, double axis_max = 0.0);

struct chart_series {
  std::string name;
  std::vector<double> x, y, error;  // error: one standard error per point (band y +- error)
};

// Lines over a shared x range with a shaded +-1 standard error band each, axes with ticks,
// and a legend. Colours follow the series order.
void svg_line_chart(std::ostream& out, const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<chart_series>& series);

// The colour of series k (a fixed qualitative palette, repeated).
const char* chart_colour(size_t k);

}  // namespace lg
