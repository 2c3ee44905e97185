#include "analysis/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/html_text.h"

namespace lg {

std::string axis_ticks::label(double v) const {
  if (std::abs(v) < 1e-9 * step) v = 0.0;  // no "-0" from rounding
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

axis_ticks nice_ticks(double lo, double hi, int min_count, int max_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0.0, hi = 1.0;
  if (hi < lo) std::swap(lo, hi);
  if (!(hi > lo)) lo -= 1.0, hi += 1.0;
  const double span = hi - lo;
  const int e0 = int(std::floor(std::log10(span))) - 2;
  axis_ticks best;
  int best_miss = 1 << 30;
  // Steps from small to large: 1, 2, 2.5 or 5 times 10^e first, 5 ticks best; 3, 4, 6 or 7.5
  // only when those give no 4 to 6 ticks (e.g. -150..150: 50 gives 7, 100 gives 3; 60 gives 5).
  for (int e = e0; e <= e0 + 3; ++e)
    for (double m : {1.0, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.5}) {
      const bool usual = m == 1.0 || m == 2.0 || m == 2.5 || m == 5.0;
      const double step = m * std::pow(10.0, e);
      const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
      const int n = int(last - first) + 1;
      const int miss = n < min_count ? min_count - n : n > max_count ? n - max_count : 0;
      const int score = miss * 10 + std::abs(n - 5) + (usual ? 0 : 2);
      if (score >= best_miss) continue;
      best_miss = score;
      best.values.clear();
      for (double k = first; k <= last; ++k) best.values.push_back(k * step);
      best.step = step;
      best.decimals = std::max(0, -int(std::floor(std::log10(step) + 1e-9)) + (m == 2.5 || m == 7.5 ? 1 : 0));
    }
  return best;
}

double text_width_px(const std::string& s) {
  size_t chars = 0;
  for (unsigned char c : s) chars += (c & 0xc0) != 0x80;  // UTF-8 code points
  return 7.5 * double(chars) + 4.0;
}

const char* chart_colour(size_t k) {
  static const char* palette[] = {"#3b528b", "#e66101", "#21918c", "#b2182b",
                                  "#5e3c99", "#8c6d31", "#1a9850", "#636363"};
  return palette[k % (sizeof palette / sizeof palette[0])];
}

void svg_bar_chart(std::ostream& out, const std::string& title, const std::vector<chart_bar>& bars,
                   bool percent, double axis_max) {
  constexpr double bar_x = 4, bar_w = 300, row_h = 38;
  double hi = axis_max;
  for (const chart_bar& b : bars)
    if (std::isfinite(b.value)) hi = std::max(hi, b.value + (std::isfinite(b.error) ? b.error : 0));
  if (!(hi > 0)) hi = 1.0;
  const double scale = bar_w / hi;
  struct row {
    std::string text;
    double text_x;
  };
  std::vector<row> rows;
  double width = bar_x + bar_w + 8;
  for (const chart_bar& b : bars) {
    width = std::max(width, bar_x + text_width_px(b.label));
    if (!std::isfinite(b.value)) {
      rows.push_back({"undefined", bar_x});
      continue;
    }
    double x = bar_x + std::max(0.0, b.value) * scale;
    if (b.error > 0 && std::isfinite(b.error)) x = bar_x + (b.value + b.error) * scale;
    std::string text = percent ? html_number(100 * b.value, "%.2f") + " %" : html_number(b.value);
    if (b.error > 0 && std::isfinite(b.error))
      text += " \u00b1 " + (percent ? html_number(100 * b.error, "%.2f") + " %" : html_number(b.error, "%.2g"));
    rows.push_back({text, x + 6});
    width = std::max(width, x + 6 + text_width_px(text));
  }
  out << "<figure class=\"bar-chart\"><figcaption>" << html_escape(title)
      << "</figcaption>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << std::ceil(width)
      << "\" height=\"" << row_h * double(bars.size()) + 4 << "\" font-size=\"12\">\n";
  for (size_t k = 0; k < bars.size(); ++k) {
    const chart_bar& b = bars[k];
    const double y = row_h * double(k);
    out << "<g class=\"bar\"><title>" << html_escape(b.label) << ": " << rows[k].text
        << "</title><text class=\"bar-label\" x=\"" << bar_x << "\" y=\"" << y + 12 << "\">"
        << html_escape(b.label) << "</text>";
    if (!std::isfinite(b.value)) {
      out << "<text class=\"bar-value\" x=\"" << bar_x << "\" y=\"" << y + 30
          << "\" fill=\"#b00\">undefined</text></g>\n";
      continue;
    }
    const double v = std::max(0.0, b.value);
    out << "<rect x=\"" << bar_x << "\" y=\"" << y + 17 << "\" width=\"" << v * scale
        << "\" height=\"16\" fill=\"" << chart_colour(0) << "\"/>";
    if (b.error > 0 && std::isfinite(b.error)) {
      const double x0 = bar_x + std::max(0.0, b.value - b.error) * scale;
      const double x1 = bar_x + (b.value + b.error) * scale;
      out << "<path class=\"error-bar\" d=\"M" << x0 << ' ' << y + 25 << "H" << x1 << "M" << x0
          << ' ' << y + 19 << "V" << y + 31 << "M" << x1 << ' ' << y + 19 << "V" << y + 31
          << "\" stroke=\"#111\" stroke-width=\"1.2\" fill=\"none\"/>";
    }
    out << "<text class=\"bar-value\" x=\"" << rows[k].text_x << "\" y=\"" << y + 30 << "\">"
        << rows[k].text << "</text></g>\n";
  }
  out << "</svg></figure>\n";
}

void svg_line_chart(std::ostream& out, const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<chart_series>& series,
                    bool y_from_zero) {
  constexpr double W = 520, H = 300, left = 70, right = 20, top = 12, bottom = 44, legend_h = 18;
  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = y_from_zero ? 0.0 : HUGE_VAL, y1 = -HUGE_VAL;
  for (const chart_series& s : series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      if (!std::isfinite(s.y[i])) continue;
      const double e = i < s.error.size() && std::isfinite(s.error[i]) ? s.error[i] : 0.0;
      y1 = std::max(y1, s.y[i] + e);
      y0 = std::min(y0, y_from_zero ? 0.0 : s.y[i] - e);
    }
  if (!std::isfinite(x0)) x0 = 0.0, x1 = 1.0;
  if (!(x1 > x0)) x0 -= 0.5, x1 += 0.5;
  if (!std::isfinite(y1)) y1 = 1.0;
  if (!std::isfinite(y0)) y0 = 0.0;
  if (!(y1 > y0)) y1 = y0 + (y0 != 0 ? std::abs(y0) : 1.0);
  const axis_ticks yt = nice_ticks(y0, y1), xt = nice_ticks(x0, x1);
  // The y axis ends on ticks so no point sits above the last label.
  if (yt.values.back() < y1) y1 = yt.values.back() + yt.step;
  if (!y_from_zero && yt.values.front() > y0) y0 = yt.values.front() - yt.step;
  double width = W;
  for (const chart_series& s : series) width = std::max(width, left + 18 + text_width_px(s.name));
  const double pw = W - left - right, ph = H - top - bottom;
  const auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  const auto py = [&](double y) { return top + ph - (y - y0) / (y1 - y0) * ph; };

  out << "<figure class=\"line-chart\"><figcaption>" << html_escape(title)
      << "</figcaption>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << std::ceil(width)
      << "\" height=\"" << H + legend_h * double(series.size()) << "\" font-size=\"11\">\n";
  out << "<path d=\"M" << left << ' ' << top << "V" << top + ph << "H" << left + pw
      << "\" stroke=\"#333\" fill=\"none\"/>\n";
  std::vector<double> yv = yt.values;
  if (yv.back() + 0.5 * yt.step <= y1) yv.push_back(yv.back() + yt.step);
  for (double y : yv)
    if (y >= y0 - 1e-9 * yt.step && y <= y1 + 1e-9 * yt.step)
      out << "<path d=\"M" << left - 4 << ' ' << py(y) << "H" << left + pw
          << "\" stroke=\"#ddd\"/><text class=\"y-tick\" x=\"" << left - 6 << "\" y=\"" << py(y) + 4
          << "\" text-anchor=\"end\">" << yt.label(y) << "</text>\n";
  for (double x : xt.values)
    out << "<path d=\"M" << px(x) << ' ' << top + ph << "V" << top + ph + 4
        << "\" stroke=\"#333\"/><text class=\"x-tick\" x=\"" << px(x) << "\" y=\"" << top + ph + 16
        << "\" text-anchor=\"middle\">" << xt.label(x) << "</text>\n";
  out << "<text x=\"" << left + pw / 2 << "\" y=\"" << top + ph + 34 << "\" text-anchor=\"middle\">"
      << html_escape(x_label) << "</text><text transform=\"translate(14 " << top + ph / 2
      << ") rotate(-90)\" text-anchor=\"middle\">" << html_escape(y_label) << "</text>\n";
  // Bands, then lines, markers and error bars on top.
  for (size_t k = 0; k < series.size(); ++k) {
    const chart_series& s = series[k];
    if (s.error_bars || s.error.size() != s.x.size() || s.x.empty()) continue;
    out << "<polygon fill=\"" << chart_colour(k) << "\" fill-opacity=\"0.2\" points=\"";
    for (size_t i = 0; i < s.x.size(); ++i)
      out << px(s.x[i]) << ',' << py(s.y[i] + s.error[i]) << ' ';
    for (size_t i = s.x.size(); i-- > 0;)
      out << px(s.x[i]) << ',' << py(std::max(y0, s.y[i] - s.error[i])) << ' ';
    out << "\"/>\n";
  }
  for (size_t k = 0; k < series.size(); ++k) {
    const chart_series& s = series[k];
    out << "<polyline fill=\"none\" stroke=\"" << chart_colour(k)
        << "\" stroke-width=\"1.6\" points=\"";
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.y[i])) out << px(s.x[i]) << ',' << py(s.y[i]) << ' ';
    out << "\"/>\n";
    if (s.error_bars)
      for (size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.y[i])) continue;
        const double e = i < s.error.size() && std::isfinite(s.error[i]) ? s.error[i] : 0.0;
        const double cx = px(s.x[i]);
        out << "<path class=\"error-bar\" d=\"M" << cx << ' ' << py(s.y[i] - e) << "V"
            << py(s.y[i] + e) << "M" << cx - 4 << ' ' << py(s.y[i] - e) << "h8M" << cx - 4 << ' '
            << py(s.y[i] + e) << "h8\" stroke=\"" << chart_colour(k)
            << "\" fill=\"none\"/><circle cx=\"" << cx << "\" cy=\"" << py(s.y[i])
            << "\" r=\"3\" fill=\"" << chart_colour(k) << "\"/>\n";
      }
    const double ly = H + legend_h * double(k);
    out << "<g class=\"legend\"><rect x=\"" << left << "\" y=\"" << ly - 9
        << "\" width=\"14\" height=\"10\" fill=\"" << chart_colour(k) << "\"/><text x=\""
        << left + 18 << "\" y=\"" << ly << "\">" << html_escape(s.name) << "</text></g>\n";
  }
  out << "</svg></figure>\n";
}

}  // namespace lg
