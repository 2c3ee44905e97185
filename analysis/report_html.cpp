#include "analysis/report_html.h"

#include <cmath>
#include <sstream>

#include "analysis/grid_map.h"
#include "analysis/html_text.h"
#include "analysis/profile.h"
#include "analysis/svg_chart.h"
#include "analysis/svg_heatmap.h"

namespace lg {

std::string report_html(const run_record& r, const run_report& rep) {
  std::ostringstream h;
  const auto& S = rep.summary;
  h << html_page_head(r.spec_name + " \u2013 lightguide");
  h << "<h1>" << html_escape(r.spec_name) << "</h1>\n<p>" << html_escape(r.spec_file) << " &middot; method "
    << html_escape(r.method) << " &middot; " << r.out.photons.ledger.emitted << " photons &middot; "
    << r.out.passes_done << " passes &middot; seed " << r.seed
    << (r.out.complete ? "" : " &middot; <b class=\"fail\">INCOMPLETE</b>") << "</p>\n";
  const std::string conf = html_number(100.0 * r.confidence) + " %";

  // Ledger: table and bar chart of each channel's share.
  const auto& L = S["ledger"];
  if (!L.is_null()) {
    h << "<h2>Energy ledger</h2>\n<table><tr><th>channel</th><th>share of emitted</th><th>stderr</th></tr>\n";
    const auto& fr = L["fractions"];
    for (const auto& [k, v] : fr.items())
      h << "<tr><td>" << html_escape(k) << "</td><td>" << html_number(v["fraction"].get<double>()) << "</td><td>"
        << html_number(v["stderr"].get<double>()) << "</td></tr>\n";
    h << "</table>\n";
    std::vector<chart_bar> bars;
    for (const auto& [k, v] : fr.items())
      bars.push_back({k, v["fraction"].get<double>(), v["stderr"].get<double>()});
    svg_bar_chart(h, "share of the emitted flux (bars: +-1 standard error)", bars, true, 1.0);
  }

  // Detectors: metrics and heatmaps.
  if (!rep.detectors.empty()) {
    h << "<h2>Detectors</h2>\n<table><tr><th>detector</th><th>flux lm</th><th>efficiency</th>"
      << "<th>efficiency error bound (" << conf << ")</th>";
    for (const char* m : uniformity_metric_names) h << "<th>" << m << "</th>";
    h << "<th>pass</th></tr>\n";
    for (const auto& d : rep.detectors) {
      const auto& u = S["detectors"][d.id]["uniformity"];
      h << "<tr><td>" << html_escape(d.id) << "</td><td>" << html_number(d.flux_lm.value) << " &plusmn; " << html_number(d.flux_lm.stderr_)
        << "</td><td>" << html_number(d.efficiency.value) << " &plusmn; " << html_number(d.efficiency.stderr_) << "</td><td>"
        << (std::isfinite(d.efficiency.error) ? html_number(d.efficiency.error) : "&ndash;")
        << (d.efficiency.bias != 0.0 ? " (bias " + html_number(d.efficiency.bias) + ")" : "") << "</td>";
      for (const char* m : uniformity_metric_names) {
        const auto& e = u[m];
        const bool fail = e.contains("pass") && !e["pass"].get<bool>();
        h << "<td" << (fail ? " class=\"fail\"" : "") << ">"
          << (!e["value"].is_number() ? "&ndash;"
                                      : html_number(e["value"].get<double>()) + " &plusmn; " +
                                            (e["stderr"].is_number() ? html_number(e["stderr"].get<double>()) : "&ndash;"))
          << (e.contains("target") ? " (target " + html_number(e["target"].get<double>()) + ")" : "") << "</td>";
      }
      h << "<td>" << (u.contains("pass") ? (u["pass"].get<bool>() ? "yes" : "<b class=\"fail\">no</b>") : "")
        << "</td></tr>\n";
    }
    h << "</table>\n<p>Standard errors: " << html_escape(rep.uniformity.empty() ? "" : rep.uniformity[0].uncertainty)
      << " (metrics); efficiency from independent batches or passes.</p>\n";
    for (const auto& d : rep.detectors) {
      const auto& u = S["detectors"][d.id]["uniformity"];
      if (u.contains("warning"))
        h << "<p class=\"fail\">" << html_escape(d.id) << ": " << html_escape(u["warning"].get<std::string>())
          << "</p>\n";
    }
    for (size_t i = 0; i < rep.detectors.size(); ++i) {
      const irradiance_detector& d = r.detectors[i];
      const grid_map m = detector_map(d, rep.detectors[i].cell_lux);
      svg_heatmap(h, d.id + " (illuminance, lux)", "lux", m.top_down_values(), m.nx, m.ny);
    }
    h << "<h2>Profiles</h2>\n<p>Illuminance along each detector axis: the mean over the other "
         "axis and the centre line, bands &plusmn;1 standard error (also in ID_profile.csv).</p>\n";
    for (size_t i = 0; i < rep.detectors.size(); ++i) {
      const auto p = grid_profiles(detector_map(r.detectors[i], rep.detectors[i].cell_lux));
      for (const axis_profile& a : p)
        svg_line_chart(h, r.detectors[i].id + " along " + a.axis, a.axis + " (mm)", "illuminance (lux)",
                       {profile_series("mean over " + a.across, a.position, a.mean),
                        profile_series("centre line", a.position, a.centre)});
    }
  }
  if (!rep.cameras.empty()) {
    h << "<h2>Cameras and meters</h2>\n<table><tr><th>id</th><th>mean cd/m&sup2;</th><th>stderr</th>"
         "<th>estimated bias</th><th>error bound (" << conf << ")</th></tr>\n";
    for (const camera_stats& c : rep.cameras)
      h << "<tr><td>" << html_escape(c.id) << (c.meter ? " (meter)" : "") << "</td><td>" << html_number(c.mean.value)
        << "</td><td>" << html_number(c.mean.stderr_) << "</td><td>" << html_number(c.mean.bias) << "</td><td>"
        << (std::isfinite(c.mean.error) ? html_number(c.mean.error) : "&ndash;") << "</td></tr>\n";
    h << "</table>\n";
  }
  for (const camera_stats& c : rep.cameras) {
    if (c.meter) continue;
    std::vector<double> v;
    for (const auto& p : c.pixels) v.push_back(p.value);
    svg_heatmap(h, c.id + " (luminance, cd/m\u00b2)", "cd/m\u00b2", v, c.width, c.height);
  }
  h << "<h2>Resolved spec</h2>\n<pre>" << html_escape(r.resolved_spec.dump(2)) << "</pre>\n</body></html>\n";
  return h.str();
}

}  // namespace lg
