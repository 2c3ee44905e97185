#include "cli/optimize_combined_outputs.h"

#include <algorithm>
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

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string header(const optimize_settings& s) {
  std::string h = "run,photons";
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "," + string here.
  for (const optimize_parameter& q : s.parameters) h.append(",").append(csv_field(q.pointer));
  for (int i = 0; i < s.zones; ++i) h.append(",zone_").append(std::to_string(i));
  return h + ",metric,metric_stderr,efficiency,efficiency_stderr,feasible,point,step";
}

}  // namespace

std::string combined_history_csv(const optimize_settings& s, const std::vector<combined_row>& rows) {
  std::ostringstream o;
  o << header(s) << '\n';
  for (const combined_row& r : rows) {
    o << r.run << ',' << r.photons;
    for (double v : r.values) o << ',' << optimize_number(v);
    for (double v : r.density) o << ',' << optimize_number(v);
    o << ',' << optimize_number(r.metric) << ',' << optimize_number(r.metric_se) << ',' << optimize_number(r.eff)
      << ',' << optimize_number(r.eff_se) << ',' << (r.feasible ? "true" : "false") << ',' << r.point << ','
      << r.step << '\n';
  }
  return o.str();
}

std::vector<combined_row> read_combined_history(const std::string& file, const optimize_settings& s) {
  const history_rows h(file, header(s));  // every cell checked (cli/optimize_history.h)
  const size_t n = s.parameters.size(), z = size_t(s.zones);
  std::vector<combined_row> rows;
  for (size_t k = 0; k < h.size(); ++k) {
    combined_row r;
    r.run = h.run(k);
    r.photons = h.count(k, 1);
    for (size_t i = 0; i < n; ++i) r.values.push_back(h.number(k, 2 + i));
    for (size_t i = 0; i < z; ++i) r.density.push_back(h.number(k, 2 + n + i));
    const size_t m = 2 + n + z;
    r.metric = h.number(k, m), r.metric_se = h.number(k, m + 1), r.eff = h.number(k, m + 2), r.eff_se = h.number(k, m + 3);
    r.feasible = h.flag(k, m + 4);
    r.point = h.integer(k, m + 5, 0, 1'000'000), r.step = h.integer(k, m + 6, 0, 1'000'000);
    rows.push_back(r);
  }
  return rows;
}

int best_combined_row(const optimize_settings& s, const std::vector<combined_row>& rows) {
  uint64_t most = 0;
  for (const combined_row& r : rows) most = std::max(most, r.photons);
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

std::string combined_report_html(const plan& p, const std::string& algorithm, const std::vector<combined_row>& rows,
                                 int best, const std::filesystem::path& out) {
  const optimize_settings& s = p.s;
  std::ostringstream o;
  const std::string title = "lightguide optimize: " + p.spec.value("name", std::string("spec"));
  o << html_page_head(title) << "<h1>" << html_escape(title) << "</h1>\n";
  o << "<p>" << (s.maximize ? "maximise " : "minimise ") << html_escape(s.metric) << " on detector "
    << html_escape(s.detector) << ": " << html_escape(algorithm) << " over " << s.parameters.size()
    << " parameter(s), the pattern levelled at each point (up to " << s.runs_per_point << " runs); " << rows.size()
    << " runs; ";
  if (best >= 0) {
    const combined_row& b = rows[size_t(best)];
    o << "best run " << b.run << ": " << html_escape(s.metric) << " " << html_number(b.metric) << " &plusmn; "
      << html_number(b.metric_se) << ", efficiency " << html_number(b.eff) << (b.feasible ? "" : " (no run met the constraints)");
    for (size_t i = 0; i < s.parameters.size(); ++i)
      o << "; " << html_escape(s.parameters[i].pointer) << " = " << html_number(b.values[i], "%.6g");
  }
  o << "</p>\n";
  const auto err = [](double e) { return std::isfinite(e) ? e : 0.0; };
  chart_series m{s.metric, {}, {}, {}, true}, e{"efficiency", {}, {}, {}, true};
  for (const combined_row& r : rows) {
    m.x.push_back(r.run), m.y.push_back(r.metric), m.error.push_back(err(r.metric_se));
    e.x.push_back(r.run), e.y.push_back(r.eff), e.error.push_back(err(r.eff_se));
  }
  svg_line_chart(o, "convergence: " + s.metric + " per run", "run", s.metric, {m});
  svg_line_chart(o, "efficiency per run", "run", "efficiency", {e});
  // Each point's score (its best run) against each parameter.
  for (size_t i = 0; i < s.parameters.size(); ++i) {
    std::map<int, const combined_row*> by_point;
    for (const combined_row& r : rows) {
      const combined_row*& b = by_point[r.point];
      if (!b || optimize_better(s.maximize, r.metric, b->metric)) b = &r;
    }
    std::vector<const combined_row*> list;
    for (const auto& [k, r] : by_point) list.push_back(r);
    std::sort(list.begin(), list.end(), [&](auto* a, auto* b) { return a->values[i] < b->values[i]; });
    chart_series c{"best run of each point", {}, {}, {}, true};
    for (const combined_row* r : list) c.x.push_back(r->values[i]), c.y.push_back(r->metric), c.error.push_back(err(r->metric_se));
    if (!list.empty())
      svg_line_chart(o, s.metric + " against " + s.parameters[i].pointer + " (pattern levelled)", s.parameters[i].pointer,
                     s.metric, {c}, false);
  }
  if (best >= 0) {
    const std::string b0 = optimize_run_name(rows[0].run), bb = optimize_run_name(rows[size_t(best)].run);
    optimize_maps_html(o, s.detector, {{"initial (" + b0 + ")", out / b0}, {"best (" + bb + ")", out / bb}});
    std::vector<chart_series> prof;
    for (const auto& [label, name] : {std::make_pair("initial (" + b0 + ")", b0), std::make_pair("best (" + bb + ")", bb)})
      try {
        chart_series c{label, {}, {}, {}, false};
        for (const profile_point& q : read_profile(out / name, s.detector, p.axis))
          c.x.push_back(q.z), c.y.push_back(q.value), c.error.push_back(err(q.stderr_));
        prof.push_back(c);
      } catch (const std::exception&) {  // no profile (an interrupted run): left out
      }
    if (!prof.empty())
      svg_line_chart(o, "emission profile along the guide: initial vs best", "z along the guide (mm)", "illuminance (lux)", prof);
  }
  o << "<h2>history</h2>\n<table><tr><th>run</th><th>point</th><th>step</th><th>photons</th>";
  for (const optimize_parameter& q : s.parameters) o << "<th>" << html_escape(q.pointer) << "</th>";
  o << "<th>" << html_escape(s.metric) << "</th><th>efficiency</th><th>feasible</th></tr>\n";
  for (const combined_row& r : rows) {
    o << "<tr><td>" << r.run << "</td><td>" << r.point << "</td><td>" << r.step << "</td><td>" << r.photons << "</td>";
    for (double v : r.values) o << "<td>" << html_number(v, "%.6g") << "</td>";
    o << "<td>" << html_number(r.metric) << " &plusmn; " << html_number(r.metric_se) << "</td><td>" << html_number(r.eff)
      << " &plusmn; " << html_number(r.eff_se) << "</td><td>" << (r.feasible ? "yes" : "no") << "</td></tr>\n";
  }
  o << "</table>\n</body>\n</html>\n";
  return o.str();
}

}  // namespace lg
