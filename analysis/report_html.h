// report.html: one self-contained page per run (no external files, scripts or fonts): the
// ledger as a table and an SVG bar chart, an SVG heatmap per irradiance detector (lux) and
// camera (cd/m^2, block-averaged to at most 96 x 96) with a colour scale, the uniformity
// metric table with standard errors, and the resolved spec.
#pragma once

#include <string>

#include "analysis/results.h"

namespace lg {

std::string report_html(const run_record& r, const run_report& rep);

}  // namespace lg
