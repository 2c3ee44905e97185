#include "analysis/svg_heatmap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/html_text.h"

namespace lg {

std::string heatmap_colour(double t) {
  static const double stops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(3, int(t));
  const double f = t - i;
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x",
                int(stops[i][0] + f * (stops[i + 1][0] - stops[i][0])),
                int(stops[i][1] + f * (stops[i + 1][1] - stops[i][1])),
                int(stops[i][2] + f * (stops[i + 1][2] - stops[i][2])));
  return b;
}

void svg_heatmap(std::ostream& out, const std::string& title, const std::string& unit,
                 std::vector<double> v, int w, int hgt, double scale_max, double side_px) {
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
  double hi = scale_max;
  if (std::isnan(hi)) hi = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  const double cell = std::max(1.0, std::min(side_px / w, side_px / hgt));
  const double W = cell * w, H = cell * hgt;
  out << "<figure><figcaption>" << html_escape(title)
      << "</figcaption>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W + 90
      << "\" height=\"" << H + 10 << "\" shape-rendering=\"crispEdges\">\n";
  for (int y = 0; y < hgt; ++y)
    for (int x = 0; x < w; ++x)
      out << "<rect x=\"" << x * cell << "\" y=\"" << y * cell << "\" width=\"" << cell
          << "\" height=\"" << cell << "\" fill=\""
          << heatmap_colour(hi > 0 ? v[size_t(y) * w + x] / hi : 0.0) << "\"/>";
  out << "\n";
  for (int k = 0; k < 32; ++k)
    out << "<rect x=\"" << W + 10 << "\" y=\"" << H * k / 32 << "\" width=\"14\" height=\""
        << H / 32 + 0.5 << "\" fill=\"" << heatmap_colour(1.0 - k / 31.0) << "\"/>";
  out << "<text x=\"" << W + 28 << "\" y=\"10\" font-size=\"11\">" << html_number(hi)
      << "</text><text x=\"" << W + 28 << "\" y=\"" << H << "\" font-size=\"11\">0 "
      << html_escape(unit) << "</text></svg></figure>\n";
}

}  // namespace lg
