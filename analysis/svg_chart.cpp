#include "analysis/svg_chart.h"

#include <algorithm>
#include <cmath>

#include "analysis/html_text.h"

namespace lg {
namespace {

// Tick step of about `count` intervals over span: 1, 2 or 5 times a power of ten.
double nice_step(double span, int count) {
  if (!(span > 0)) return 1.0;
  const double raw = span / count, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

}  // namespace

const char* chart_colour(size_t k) {
  static const char* palette[] = {"#3b528b", "#e66101", "#21918c", "#b2182b",
                                  "#5e3c99", "#8c6d31", "#1a9850", "#636363"};
  return palette[k % (sizeof palette / sizeof palette[0])];
}

void svg_bar_chart(std::ostream& out, const std::string& title, const std::vector<chart_bar>& bars,
                   bool percent, double axis_max) {
  constexpr double label_w = 130, bar_w = 240, row_h = 22;
  double hi = axis_max;
  for (const chart_bar& b : bars)
    if (std::isfinite(b.value)) hi = std::max(hi, b.value + (std::isfinite(b.error) ? b.error : 0));
  if (!(hi > 0)) hi = 1.0;
  const double scale = bar_w / hi;
  out << "<figure><figcaption>" << html_escape(title)
      << "</figcaption>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\""
      << label_w + bar_w + 150 << "\" height=\"" << row_h * bars.size() + 4 << "\">\n";
  for (size_t k = 0; k < bars.size(); ++k) {
    const chart_bar& b = bars[k];
    const double y = row_h * k;
    out << "<text x=\"0\" y=\"" << y + 15 << "\" font-size=\"12\">" << html_escape(b.label)
        << "</text>";
    if (!std::isfinite(b.value)) {
      out << "<text x=\"" << label_w << "\" y=\"" << y + 15
          << "\" font-size=\"12\" fill=\"#b00\">undefined</text>\n";
      continue;
    }
    const double v = std::max(0.0, b.value);
    out << "<rect x=\"" << label_w << "\" y=\"" << y + 3 << "\" width=\"" << v * scale
        << "\" height=\"16\" fill=\"" << chart_colour(0) << "\"/>";
    double text_x = label_w + v * scale + 5;
    if (b.error > 0 && std::isfinite(b.error)) {
      const double x0 = label_w + std::max(0.0, b.value - b.error) * scale;
      const double x1 = label_w + (b.value + b.error) * scale;
      out << "<path d=\"M" << x0 << ' ' << y + 11 << "H" << x1 << "M" << x0 << ' ' << y + 6 << "V"
          << y + 16 << "M" << x1 << ' ' << y + 6 << "V" << y + 16
          << "\" stroke=\"#111\" stroke-width=\"1.2\" fill=\"none\"/>";
      text_x = x1 + 5;
    }
    const std::string value =
        percent ? html_number(100 * b.value, "%.2f") + " %" : html_number(b.value);
    const std::string error = b.error > 0
                                  ? " &plusmn; " + (percent ? html_number(100 * b.error, "%.2f")
                                                            : html_number(b.error, "%.2g"))
                                  : "";
    out << "<text x=\"" << text_x << "\" y=\"" << y + 15 << "\" font-size=\"12\">" << value << error
        << "</text>\n";
  }
  out << "</svg></figure>\n";
}

void svg_line_chart(std::ostream& out, const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<chart_series>& series) {
  constexpr double W = 520, H = 300, left = 64, right = 16, top = 12, bottom = 44;
  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = 0.0;
  for (const chart_series& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      if (std::isfinite(s.y[i]))
        y1 = std::max(y1, s.y[i] + (i < s.error.size() ? s.error[i] : 0.0));
    }
  if (!(x1 > x0)) {
    x0 -= 0.5;
    x1 += 0.5;
  }
  if (!(y1 > 0)) y1 = 1.0;
  const double ystep = nice_step(y1, 5);
  y1 = std::ceil(y1 / ystep) * ystep;
  const double pw = W - left - right, ph = H - top - bottom;
  const auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  const auto py = [&](double y) { return top + ph - y / y1 * ph; };

  out << "<figure><figcaption>" << html_escape(title)
      << "</figcaption>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\""
      << H + 18 * ((series.size() + 2) / 3) << "\" font-size=\"11\">\n";
  // Axes and ticks.
  out << "<path d=\"M" << left << ' ' << top << "V" << top + ph << "H" << left + pw
      << "\" stroke=\"#333\" fill=\"none\"/>\n";
  for (double y = 0; y <= y1 * (1 + 1e-9); y += ystep)
    out << "<path d=\"M" << left - 4 << ' ' << py(y) << "H" << left + pw
        << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\"" << py(y) + 4
        << "\" text-anchor=\"end\">" << html_number(y, "%.6g") << "</text>\n";
  const double xstep = nice_step(x1 - x0, 6);
  for (double x = std::ceil(x0 / xstep) * xstep; x <= x1 + 1e-9 * (x1 - x0); x += xstep)
    out << "<path d=\"M" << px(x) << ' ' << top + ph << "V" << top + ph + 4
        << "\" stroke=\"#333\"/><text x=\"" << px(x) << "\" y=\"" << top + ph + 16
        << "\" text-anchor=\"middle\">" << html_number(std::abs(x) < 1e-9 * xstep ? 0.0 : x, "%.6g")
        << "</text>\n";
  out << "<text x=\"" << left + pw / 2 << "\" y=\"" << top + ph + 34 << "\" text-anchor=\"middle\">"
      << html_escape(x_label) << "</text><text transform=\"translate(14 " << top + ph / 2
      << ") rotate(-90)\" text-anchor=\"middle\">" << html_escape(y_label) << "</text>\n";
  // Bands, then lines on top.
  for (size_t k = 0; k < series.size(); ++k) {
    const chart_series& s = series[k];
    if (s.error.size() != s.x.size() || s.x.empty()) continue;
    out << "<polygon fill=\"" << chart_colour(k) << "\" fill-opacity=\"0.2\" points=\"";
    for (size_t i = 0; i < s.x.size(); ++i)
      out << px(s.x[i]) << ',' << py(s.y[i] + s.error[i]) << ' ';
    for (size_t i = s.x.size(); i-- > 0;)
      out << px(s.x[i]) << ',' << py(std::max(0.0, s.y[i] - s.error[i])) << ' ';
    out << "\"/>\n";
  }
  for (size_t k = 0; k < series.size(); ++k) {
    const chart_series& s = series[k];
    out << "<polyline fill=\"none\" stroke=\"" << chart_colour(k)
        << "\" stroke-width=\"1.6\" points=\"";
    for (size_t i = 0; i < s.x.size(); ++i) out << px(s.x[i]) << ',' << py(s.y[i]) << ' ';
    out << "\"/>\n";
    const double lx = left + (k % 3) * (pw / 3), ly = H + 18 * (k / 3);
    out << "<rect x=\"" << lx << "\" y=\"" << ly - 9 << "\" width=\"14\" height=\"10\" fill=\""
        << chart_colour(k) << "\"/><text x=\"" << lx + 18 << "\" y=\"" << ly << "\">"
        << html_escape(s.name) << "</text>\n";
  }
  out << "</svg></figure>\n";
}

}  // namespace lg
