// SVG charts for report pages: horizontal bars with error bars, and line charts with error
// bands or error bars. Plain SVG (no scripts or fonts), sized in CSS pixels. Labels are never
// cut: each bar's label has a line of its own above the bar, legends list one full name per
// line, and every SVG is as wide as its longest text (estimated at 7.5 px a character).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace lg {

// Axis ticks at a 1, 2, 2.5 or 5 (else 3, 4, 6 or 7.5) times a power of ten step, all printed with the same number
// of decimals (one number format per axis).
struct axis_ticks {
  std::vector<double> values;
  double step = 1.0;
  int decimals = 0;
  std::string label(double v) const;  // "%.*f" with the axis' decimals, "-0" printed as "0"
};
// Between min_count and max_count ticks inside [lo, hi] (5 preferred); lo == hi widens the
// range by 1 either side.
axis_ticks nice_ticks(double lo, double hi, int min_count = 4, int max_count = 6);

// The width in CSS pixels that a text of n characters takes at 11-12 px sans-serif, generously.
double text_width_px(const std::string& s);

struct chart_bar {
  std::string label;
  double value = 0.0;
  double error = 0.0;  // one standard error, drawn as a whisker of +-error; 0 draws none
};

// Horizontal bars from 0, one per row, scaled to the largest value + error (at least
// axis_max when given, e.g. 1 for fractions). NaN values are labelled "undefined" with no bar.
// percent: values are fractions, labelled in %. The value is printed right of the bar's
// whisker, so it never covers the error bar.
void svg_bar_chart(std::ostream& out, const std::string& title, const std::vector<chart_bar>& bars,
                   bool percent = false, double axis_max = 0.0);

struct chart_series {
  std::string name;
  std::vector<double> x, y, error;  // error: one standard error per point
  bool error_bars = false;          // error as whiskers at markers (a sweep) instead of a band
};

// Lines over a shared x range, each with a shaded +-1 standard error band (or error bars),
// axes with ticks, and a legend below the plot. Colours follow the series order. y_from_zero:
// the y axis starts at 0 (else at the data's lower end).
void svg_line_chart(std::ostream& out, const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<chart_series>& series,
                    bool y_from_zero = true);

// The colour of series k (a fixed qualitative palette, repeated).
const char* chart_colour(size_t k);

}  // namespace lg
