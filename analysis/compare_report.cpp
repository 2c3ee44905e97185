#include "analysis/compare_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "analysis/html_text.h"
#include "analysis/profile.h"
#include "analysis/svg_chart.h"
#include "analysis/svg_heatmap.h"
#include "analysis/uniformity.h"

namespace lg {
namespace {

double number(const nlohmann::json& v) {
  return v.is_number() ? v.get<double>() : NAN;
}

// "value ± stderr", or a dash for an undefined metric.
std::string with_error(const nlohmann::json& value, const nlohmann::json& error) {
  if (!value.is_number()) return "&ndash;";
  return html_number(value.get<double>()) + " &plusmn; " + html_number(number(error), "%.2g");
}

// Efficiency and each uniformity metric of one detector of one run: {value, stderr} json.
nlohmann::json metric(const nlohmann::json& det, int k) {
  if (k == 0) return {{"value", det["efficiency"]}, {"stderr", det["efficiency_stderr"]}};
  return det["uniformity"][uniformity_metric_names[k - 1]];
}
std::string metric_name(int k) {
  return k == 0 ? "efficiency" : uniformity_metric_names[k - 1];
}

}  // namespace

std::string compare_report_html(const std::string& title, const std::vector<compare_entry>& runs,
                                const std::vector<size_t>& order,
                                const std::vector<std::string>& detector_ids) {
  std::ostringstream h;
  h << html_page_head(title + " \u2013 lightguide compare");
  h << "<h1>" << html_escape(title) << "</h1>\n<p>" << runs.size()
    << " runs, ranked by efficiency on detector '"
    << html_escape(detector_ids.empty() ? "" : detector_ids[0])
    << "'. Each run's own report is in its directory (NAME/report.html).</p>\n";

  // Parameters of each variant.
  h << "<h2>Variants</h2>\n<table><tr><th>variant</th><th>parameters</th><th>method</"
       "th><th>photons</th>"
       "<th>seed</th><th>complete</th><th>runtime s</th><th>status</th></tr>\n";
  for (size_t i : order) {
    const compare_entry& r = runs[i];
    h << "<tr><td>" << html_escape(r.name) << "</td><td style=\"text-align:left\">"
      << html_escape(r.parameters) << "</td><td>" << html_escape(r.summary.value("method", ""))
      << "</td><td>" << r.summary.value("photons", uint64_t(0)) << "</td><td>"
      << r.summary.value("seed", uint64_t(0)) << "</td><td>"
      << (r.summary.value("complete", false) ? "yes" : "<b class=\"fail\">no</b>") << "</td><td>"
      << html_number(r.seconds, "%.2f") << "</td><td>"
      << (r.status == "ok" ? "ok" : "<b class=\"fail\">" + html_escape(r.status) + "</b>") << "</td></tr>\n";
  }
  h << "</table>\n";

  for (const std::string& id : detector_ids) {
    h << "<h2>Detector " << html_escape(id) << "</h2>\n";
    // Ranked metric table.
    h << "<table><tr><th>rank</th><th>variant</th>";
    for (int k = 0; k <= uniformity_metric_count; ++k) h << "<th>" << metric_name(k) << "</th>";
    h << "<th>pass</th></tr>\n";
    for (size_t rank = 0; rank < order.size(); ++rank) {
      const compare_entry& r = runs[order[rank]];
      h << "<tr><td>" << rank + 1 << "</td><td>" << html_escape(r.name) << "</td>";
      const auto& dets = r.summary["detectors"];
      if (!dets.contains(id)) {
        h << "<td colspan=\"" << uniformity_metric_count + 2 << "\">"
          << (r.status == "ok" ? "no such detector" : html_escape(r.status)) << "</td></tr>\n";
        continue;
      }
      const auto& d = dets[id];
      for (int k = 0; k <= uniformity_metric_count; ++k) {
        const nlohmann::json m = metric(d, k);
        const bool fail = m.contains("pass") && !m["pass"].get<bool>();
        h << "<td" << (fail ? " class=\"fail\"" : "") << ">" << with_error(m["value"], m["stderr"])
          << (m.contains("target") ? " (target " + html_number(m["target"].get<double>()) + ")"
                                   : "")
          << "</td>";
      }
      const auto& u = d["uniformity"];
      h << "<td>"
        << (u.contains("pass") ? (u["pass"].get<bool>() ? "yes" : "<b class=\"fail\">no</b>") : "")
        << "</td></tr>\n";
    }
    h << "</table>\n";

    // A bar chart per metric across the variants.
    h << "<div>\n";
    for (int k = 0; k <= uniformity_metric_count; ++k) {
      std::vector<chart_bar> bars;
      for (size_t i : order) {
        const auto& dets = runs[i].summary["detectors"];
        if (!dets.contains(id)) continue;
        const nlohmann::json m = metric(dets[id], k);
        bars.push_back({runs[i].name, number(m["value"]), number(m["stderr"])});
      }
      const bool lower = k > 0 && uniformity_lower_is_better(k - 1);
      svg_bar_chart(h, metric_name(k) + (lower ? " (lower is better)" : " (higher is better)"),
                    bars, false, k == 0 ? 0.0 : 1.0);
    }
    h << "</div>\n";

    // Heatmaps in a row on one colour scale.
    double hi = 0.0;
    for (const compare_entry& r : runs)
      if (r.maps.count(id))
        for (const estimate& e : r.maps.at(id).cells) hi = std::max(hi, e.value);
    h << "<p>Illuminance maps (lux), one colour scale from 0 to " << html_number(hi)
      << " lux across the row; top = the detector's +y edge.</p>\n<div class=\"row\">\n";
    for (size_t i : order)
      if (runs[i].maps.count(id)) {
        const grid_map& m = runs[i].maps.at(id);
        // Small enough that about five maps fit a 1200 px wide window.
        svg_heatmap(h, runs[i].name, "lux", m.top_down_values(), m.nx, m.ny, hi,
                    std::clamp(1000.0 / double(order.size()) - 110.0, 120.0, 320.0));
      }
    h << "</div>\n";

    // Profiles of every variant overlaid, per axis.
    std::vector<chart_series> along[2];
    std::string axis[2], across[2];
    for (size_t i : order)
      if (runs[i].maps.count(id)) {
        const auto p = grid_profiles(runs[i].maps.at(id));
        for (int a = 0; a < 2; ++a) {
          along[a].push_back(profile_series(runs[i].name, p[a].position, p[a].mean));
          axis[a] = p[a].axis;
          across[a] = p[a].across;
        }
      }
    if (!along[0].empty()) {
      h << "<div>\n";
      for (int a = 0; a < 2; ++a)
        svg_line_chart(
            h, id + " along " + axis[a] + " (mean over " + across[a] + ", bands +-1 stderr)",
            axis[a] + " (mm)", "illuminance (lux)", along[a]);
      h << "</div>\n";
    }
  }
  h << "</body></html>\n";
  return h.str();
}

}  // namespace lg
