#include "analysis/report_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lg {
namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string fmt(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return "&ndash;";
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// A perceptually ordered dark-blue -> yellow ramp (viridis-like, 5 stops).
std::string colour(double t) {
  static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(3, int(t));
  const double f = t - i;
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", int(stops[i][0] + f * (stops[i + 1][0] - stops[i][0])),
                int(stops[i][1] + f * (stops[i + 1][1] - stops[i][1])),
                int(stops[i][2] + f * (stops[i + 1][2] - stops[i][2])));
  return b;
}

// Heatmap of a row-major grid whose row 0 is drawn at the top, with a colour scale.
void heatmap(std::ostringstream& h, const std::string& title, const std::string& unit,
             std::vector<double> v, int w, int hgt) {
  // Block-average large images so the page stays small.
  constexpr int max_side = 96;
  const int bx = (w + max_side - 1) / max_side, by = (hgt + max_side - 1) / max_side;
  if (bx > 1 || by > 1) {
    const int nw = (w + bx - 1) / bx, nh = (hgt + by - 1) / by;
    std::vector<double> s(size_t(nw) * nh, 0.0), n(s.size(), 0.0);
    for (int y = 0; y < hgt; ++y)
      for (int x = 0; x < w; ++x) {
        s[size_t(y / by) * nw + x / bx] += v[size_t(y) * w + x];
        n[size_t(y / by) * nw + x / bx] += 1.0;
      }
    for (size_t k = 0; k < s.size(); ++k) s[k] /= n[k];
    v = std::move(s);
    w = nw;
    hgt = nh;
  }
  const double hi = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  const double cell = std::max(2.0, std::min(320.0 / w, 320.0 / hgt));
  const double W = cell * w, H = cell * hgt;
  h << "<figure><figcaption>" << escape(title) << "</figcaption>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\""
    << W + 90 << "\" height=\"" << H + 10 << "\" shape-rendering=\"crispEdges\">\n";
  for (int y = 0; y < hgt; ++y)
    for (int x = 0; x < w; ++x)
      h << "<rect x=\"" << x * cell << "\" y=\"" << y * cell << "\" width=\"" << cell << "\" height=\""
        << cell << "\" fill=\"" << colour(hi > 0 ? v[size_t(y) * w + x] / hi : 0.0) << "\"/>";
  h << "\n";
  for (int k = 0; k < 32; ++k)
    h << "<rect x=\"" << W + 10 << "\" y=\"" << H * k / 32 << "\" width=\"14\" height=\"" << H / 32 + 0.5
      << "\" fill=\"" << colour(1.0 - k / 31.0) << "\"/>";
  h << "<text x=\"" << W + 28 << "\" y=\"10\" font-size=\"11\">" << fmt(hi) << "</text><text x=\"" << W + 28
    << "\" y=\"" << H << "\" font-size=\"11\">0 " << escape(unit) << "</text></svg></figure>\n";
}

}  // namespace

std::string report_html(const run_record& r, const run_report& rep) {
  std::ostringstream h;
  const auto& S = rep.summary;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escape(r.spec_name)
    << " &ndash; lightguide</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:70em}"
       "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 8px;text-align:right}"
       "th:first-child,td:first-child{text-align:left}figure{display:inline-block;margin:1em}"
       "pre{background:#f4f4f4;padding:1em;max-height:30em;overflow:auto}.fail{color:#b00}</style></head><body>\n";
  h << "<h1>" << escape(r.spec_name) << "</h1>\n<p>" << escape(r.spec_file) << " &middot; method "
    << escape(r.method) << " &middot; " << r.result.ledger.emitted << " photons &middot; seed " << r.seed
    << (r.result.complete ? "" : " &middot; <b class=\"fail\">INCOMPLETE</b>") << "</p>\n";

  // Ledger: table and bar chart of each channel's share.
  const auto& L = S["ledger"];
  if (!L.is_null()) {
    h << "<h2>Energy ledger</h2>\n<table><tr><th>channel</th><th>share of emitted</th><th>stderr</th></tr>\n";
    const auto& fr = L["fractions"];
    for (const auto& [k, v] : fr.items())
      h << "<tr><td>" << escape(k) << "</td><td>" << fmt(v["fraction"].get<double>()) << "</td><td>"
        << fmt(v["stderr"].get<double>()) << "</td></tr>\n";
    h << "</table>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"520\" height=\"" << 22 * fr.size() + 4 << "\">\n";
    int row = 0;
    for (const auto& [k, v] : fr.items()) {
      const double f = v["fraction"].get<double>();
      h << "<text x=\"0\" y=\"" << 22 * row + 15 << "\" font-size=\"12\">" << escape(k) << "</text><rect x=\"170\" y=\""
        << 22 * row + 3 << "\" width=\"" << 300 * f << "\" height=\"16\" fill=\"#3b528b\"/><text x=\"" << 175 + 300 * f
        << "\" y=\"" << 22 * row + 15 << "\" font-size=\"12\">" << fmt(100 * f, "%.2f") << " %</text>\n";
      ++row;
    }
    h << "</svg>\n";
  }

  // Detectors: metrics and heatmaps.
  if (!rep.detectors.empty()) {
    h << "<h2>Detectors</h2>\n<table><tr><th>detector</th><th>flux lm</th><th>efficiency</th>";
    for (const char* m : uniformity_metric_names) h << "<th>" << m << "</th>";
    h << "<th>pass</th></tr>\n";
    for (const auto& d : rep.detectors) {
      const auto& u = S["detectors"][d.id]["uniformity"];
      h << "<tr><td>" << escape(d.id) << "</td><td>" << fmt(d.flux_lm.value) << " &plusmn; " << fmt(d.flux_lm.stderr_)
        << "</td><td>" << fmt(d.efficiency.value) << " &plusmn; " << fmt(d.efficiency.stderr_) << "</td>";
      for (const char* m : uniformity_metric_names) {
        const auto& e = u[m];
        const bool fail = e.contains("pass") && !e["pass"].get<bool>();
        h << "<td" << (fail ? " class=\"fail\"" : "") << ">"
          << (e["value"].is_null() ? "&ndash;" : fmt(e["value"].get<double>()) + " &plusmn; " + fmt(e["stderr"].get<double>()))
          << (e.contains("target") ? " (target " + fmt(e["target"].get<double>()) + ")" : "") << "</td>";
      }
      h << "<td>" << (u.contains("pass") ? (u["pass"].get<bool>() ? "yes" : "<b class=\"fail\">no</b>") : "")
        << "</td></tr>\n";
    }
    h << "</table>\n<p>Standard errors: " << escape(rep.uniformity.empty() ? "" : rep.uniformity[0].uncertainty)
      << " (metrics); efficiency from independent batches or passes.</p>\n";
    for (size_t i = 0; i < rep.detectors.size(); ++i) {
      const irradiance_detector& d = r.detectors[i];
      std::vector<double> v(size_t(d.nx) * d.ny);
      for (int iy = 0; iy < d.ny; ++iy)  // top row = +y edge
        for (int ix = 0; ix < d.nx; ++ix)
          v[size_t(d.ny - 1 - iy) * d.nx + ix] = rep.detectors[i].cell_lux[size_t(iy) * d.nx + ix].value;
      heatmap(h, d.id + " (illuminance, lux)", "lux", v, d.nx, d.ny);
    }
  }
  for (const camera_stats& c : rep.cameras) {
    std::vector<double> v;
    for (const auto& p : c.pixels) v.push_back(p.value);
    heatmap(h, c.id + " (luminance, cd/m\u00b2)", "cd/m\u00b2", v, c.width, c.height);
  }
  h << "<h2>Resolved spec</h2>\n<pre>" << escape(r.resolved_spec.dump(2)) << "</pre>\n</body></html>\n";
  return h.str();
}

}  // namespace lg
