#include "cli/optimize_scalar_outputs.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "analysis/html_text.h"
#include "analysis/svg_chart.h"
#include "cli/optimize_history.h"
#include "cli/optimize_maps.h"
#include "cli/optimize_run.h"
#include "lightguide/spec_node.h"

namespace lg {
namespace {

// A pointer as a CSV field: quoted when it holds a comma or a quote.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string header(const optimize_settings& s) {
  std::string h = "run,photons";
  for (const optimize_parameter& q : s.parameters) h += "," + csv_field(q.pointer);
  return h + ",metric,metric_stderr,efficiency,efficiency_stderr,feasible";
}

}  // namespace

std::string scalar_history_csv(const optimize_settings& s, const std::vector<scalar_row>& rows) {
  std::ostringstream o;
  o << header(s) << '\n';
  for (const scalar_row& r : rows) {
    o << r.run << ',' << r.photons;
    for (double v : r.values) o << ',' << optimize_number(v);
    o << ',' << optimize_number(r.metric) << ',' << optimize_number(r.metric_se) << ',' << optimize_number(r.eff)
      << ',' << optimize_number(r.eff_se) << ',' << (r.feasible ? "true" : "false") << '\n';
  }
  return o.str();
}

std::vector<scalar_row> read_scalar_history(const std::string& file, const optimize_settings& s) {
  const history_rows h(file, header(s));  // every cell checked (cli/optimize_history.h)
  const size_t n = s.parameters.size();
  std::vector<scalar_row> rows;
  for (size_t k = 0; k < h.size(); ++k) {
    scalar_row r;
    r.run = h.run(k);
    r.photons = h.count(k, 1);
    for (size_t i = 0; i < n; ++i) r.values.push_back(h.number(k, 2 + i));
    r.metric = h.number(k, n + 2);
    r.metric_se = h.number(k, n + 3);
    r.eff = h.number(k, n + 4);
    r.eff_se = h.number(k, n + 5);
    r.feasible = h.flag(k, n + 6);
    rows.push_back(r);
  }
  return rows;
}

int best_scalar_row(const optimize_settings& s, const std::vector<scalar_row>& rows) {
  uint64_t most = 0;
  for (const scalar_row& r : rows) most = std::max(most, r.photons);
  for (bool feasible_only : {true, false}) {
    int b = -1;
    for (size_t k = 0; k < rows.size(); ++k)
      if (rows[k].photons == most && (!feasible_only || rows[k].feasible) &&
          (b < 0 || optimize_better(s.maximize, rows[k].metric, rows[size_t(b)].metric)))
        b = int(k);
    if (b >= 0) return b;
  }
  return -1;
}

std::string scalar_report_html(const std::string& name, const optimize_settings& s, const std::string& algorithm,
                               const std::vector<scalar_row>& rows, int best,
                               const std::filesystem::path& out) {
  std::ostringstream o;
  const std::string title = "lightguide optimize: " + name;
  o << html_page_head(title) << "<h1>" << html_escape(title) << "</h1>\n";
  o << "<p>" << (s.maximize ? "maximise " : "minimise ") << html_escape(s.metric) << " on detector "
    << html_escape(s.detector) << " over " << s.parameters.size() << " parameter(s) with " << html_escape(algorithm)
    << "; " << rows.size() << " runs; ";
  if (best >= 0) {
    const scalar_row& b = rows[size_t(best)];
    o << "best run " << b.run << ": " << html_escape(s.metric) << " " << html_number(b.metric) << " &plusmn; "
      << html_number(b.metric_se) << ", efficiency " << html_number(b.eff) << " at " << b.photons << " photons"
      << (b.feasible ? "" : " (no run met the constraints)");
    for (size_t i = 0; i < s.parameters.size(); ++i)
      o << "; " << html_escape(s.parameters[i].pointer) << " = " << html_number(b.values[i], "%.6g");
  }
  o << "</p>\n";
  // Convergence.
  const auto err = [](double e) { return std::isfinite(e) ? e : 0.0; };
  chart_series m{s.metric, {}, {}, {}, true}, e{"efficiency", {}, {}, {}, true};
  for (const scalar_row& r : rows) {
    m.x.push_back(r.run), m.y.push_back(r.metric), m.error.push_back(err(r.metric_se));
    e.x.push_back(r.run), e.y.push_back(r.eff), e.error.push_back(err(r.eff_se));
  }
  svg_line_chart(o, "convergence: " + s.metric + " per run", "run", s.metric, {m});
  svg_line_chart(o, "efficiency per run", "run", "efficiency", {e});
  // The metric against each parameter: one series per photon count, in parameter order.
  for (size_t i = 0; i < s.parameters.size(); ++i) {
    std::map<uint64_t, std::vector<const scalar_row*>> by_photons;
    for (const scalar_row& r : rows) by_photons[r.photons].push_back(&r);
    std::vector<chart_series> series;
    for (auto& [n, list] : by_photons) {
      std::sort(list.begin(), list.end(), [&](const scalar_row* a, const scalar_row* b) { return a->values[i] < b->values[i]; });
      chart_series c{std::to_string(n) + " photons", {}, {}, {}, true};
      for (const scalar_row* r : list) c.x.push_back(r->values[i]), c.y.push_back(r->metric), c.error.push_back(err(r->metric_se));
      series.push_back(c);
    }
    if (!series.empty())
      svg_line_chart(o, s.metric + " against " + s.parameters[i].pointer, s.parameters[i].pointer, s.metric, series, false);
  }
  if (best >= 0)
    optimize_maps_html(o, s.detector, {{"initial (" + optimize_run_name(rows[0].run) + ")", out / optimize_run_name(rows[0].run)},
                                       {"best (" + optimize_run_name(rows[size_t(best)].run) + ")", out / optimize_run_name(rows[size_t(best)].run)}});
  o << "<h2>history</h2>\n<table><tr><th>run</th><th>photons</th>";
  for (const optimize_parameter& q : s.parameters) o << "<th>" << html_escape(q.pointer) << "</th>";
  o << "<th>" << html_escape(s.metric) << "</th><th>efficiency</th><th>feasible</th></tr>\n";
  for (const scalar_row& r : rows) {
    o << "<tr><td>" << r.run << "</td><td>" << r.photons << "</td>";
    for (double v : r.values) o << "<td>" << html_number(v, "%.6g") << "</td>";
    o << "<td>" << html_number(r.metric) << " &plusmn; " << html_number(r.metric_se) << "</td><td>" << html_number(r.eff)
      << " &plusmn; " << html_number(r.eff_se) << "</td><td>" << (r.feasible ? "yes" : "no") << "</td></tr>\n";
  }
  o << "</table>\n</body>\n</html>\n";
  return o.str();
}

}  // namespace lg
