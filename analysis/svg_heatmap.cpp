#include "analysis/svg_heatmap.h"

#include <algorithm>
#include <cmath>

#include "analysis/color_map.h"
#include "analysis/html_text.h"
#include "analysis/svg_chart.h"

namespace lg {

heatmap_outline rectangle_outline(const std::string& label, double x_min, double y_min,
                                  double x_max, double y_max) {
  return {label, {{x_min, y_min}, {x_max, y_min}, {x_max, y_max}, {x_min, y_max}}};
}

heatmap_outline circle_outline(const std::string& label, double cx, double cy, double radius) {
  heatmap_outline o{label, {}};
  constexpr int n = 96;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    o.points.push_back({cx + radius * std::cos(a), cy + radius * std::sin(a)});
  }
  return o;
}

double heatmap_long_side_px(double long_mm, double page_long_mm) {
  if (!(long_mm > 0) || !(page_long_mm > 0)) return 320;
  return std::clamp(480.0 * long_mm / page_long_mm, 200.0, 480.0);
}

void svg_heatmap(std::ostream& out, const heatmap_input& in) {
  const int nx = std::max(1, in.nx), ny = std::max(1, in.ny);
  const double span_x = in.x_max - in.x_min > 0 ? in.x_max - in.x_min : 1.0;
  const double span_y = in.y_max - in.y_min > 0 ? in.y_max - in.y_min : 1.0;
  // Real aspect ratio; a very thin map is made longer (up to 960 px) so its short side keeps
  // room for its ticks.
  double scale = in.long_side_px / std::max(span_x, span_y);
  if (std::min(span_x, span_y) * scale < 64)
    scale = std::min(64.0 / std::min(span_x, span_y), 960.0 / std::max(span_x, span_y));
  const double W = span_x * scale, H = span_y * scale;

  // Blocks of at most 96 per axis, each drawn at the extent of the cells it averages.
  constexpr int max_blocks = 96;
  const int bx = (nx + max_blocks - 1) / max_blocks, by = (ny + max_blocks - 1) / max_blocks;
  const int mx = (nx + bx - 1) / bx, my = (ny + by - 1) / by;
  std::vector<double> block(size_t(mx) * my, 0.0), count(block.size(), 0.0);
  bool undefined = false;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const double v = size_t(y) * nx + x < in.values.size() ? in.values[size_t(y) * nx + x] : NAN;
      block[size_t(y / by) * mx + x / bx] += v;  // a NaN cell leaves its block undefined
      count[size_t(y / by) * mx + x / bx] += 1.0;
    }
  double hi = in.scale_max;
  for (size_t k = 0; k < block.size(); ++k) {
    block[k] /= count[k];
    undefined |= !std::isfinite(block[k]);
    if (std::isnan(in.scale_max) && std::isfinite(block[k])) hi = std::isnan(hi) ? block[k] : std::max(hi, block[k]);
  }
  if (!(hi > 0)) hi = 1.0;  // an unlit (or undefined) map: the scale still reads 0 upwards

  const axis_ticks xt = nice_ticks(in.x_min, in.x_max), yt = nice_ticks(in.y_min, in.y_max);
  const axis_ticks ct = nice_ticks(0.0, hi);
  std::string widest_y;
  for (double v : yt.values) widest_y = std::max(widest_y, yt.label(v), [](auto& a, auto& b) { return a.size() < b.size(); });
  const double left = 26 + text_width_px(widest_y), top = 10;
  // x tick labels turn vertical when they would run into each other.
  double widest_x = 0;
  for (double v : xt.values) widest_x = std::max(widest_x, text_width_px(xt.label(v)));
  const bool vertical_x = xt.step * scale < widest_x + 4;
  const double bottom = (vertical_x ? widest_x + 12 : 20) + 22;
  const double bar_h = std::max(H, 150.0), bar_x = left + W + 18;
  double widest_c = text_width_px(in.unit);
  for (double v : ct.values) widest_c = std::max(widest_c, text_width_px(ct.label(v)) + 22);
  const double total_w = bar_x + widest_c + 8, total_h = top + std::max(H + bottom, bar_h + 26);
  const auto px = [&](double x) { return left + (x - in.x_min) * scale; };
  const auto py = [&](double y) { return in.y_up ? top + (in.y_max - y) * scale : top + (y - in.y_min) * scale; };

  // The note and caption wrap at the map's width, but no narrower than a readable column.
  out << "<figure class=\"heatmap\" style=\"max-width:" << std::ceil(std::max(total_w, 300.0)) << "px\"><figcaption>"
      << html_escape(in.title) << "</figcaption>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\""
      << std::ceil(total_w) << "\" height=\"" << std::ceil(total_h)
      << "\" font-size=\"11\">\n<g shape-rendering=\"crispEdges\">";
  // Cells: block (i, j) spans cells [i bx, min(nx, (i + 1) bx)), row 0 at the top.
  const double cw = W / nx, ch = H / ny;
  for (int j = 0; j < my; ++j)
    for (int i = 0; i < mx; ++i) {
      const double v = block[size_t(j) * mx + i];
      const double x0 = left + i * bx * cw, x1 = left + std::min(nx, (i + 1) * bx) * cw;
      const double y0 = top + j * by * ch, y1 = top + std::min(ny, (j + 1) * by) * ch;
      out << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << x1 - x0 << "\" height=\""
          << y1 - y0 << "\" fill=\"" << (std::isfinite(v) ? viridis_hex(v / hi) : "#bbbbbb") << "\"/>";
    }
  out << "</g>\n<rect class=\"map-frame\" x=\"" << left << "\" y=\"" << top << "\" width=\"" << W
      << "\" height=\"" << H << "\" fill=\"none\" stroke=\"#333\"/>\n";
  // Outlines (the ROI): light under dark dashes, visible on any colour of the map.
  for (const heatmap_outline& o : in.outlines) {
    if (o.points.size() < 2) continue;
    std::string pts;
    double lx = HUGE_VAL, ly = HUGE_VAL;
    for (const auto& p : o.points) {
      pts += std::to_string(px(p[0])) + "," + std::to_string(py(p[1])) + " ";
      lx = std::min(lx, px(p[0]));
      ly = std::min(ly, py(p[1]));
    }
    out << "<g class=\"outline\"><title>" << html_escape(o.label) << "</title><polygon points=\""
        << pts << "\" fill=\"none\" stroke=\"#fff\" stroke-width=\"2.5\"/><polygon points=\"" << pts
        << "\" fill=\"none\" stroke=\"#d6006f\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"/>"
        << "<text x=\"" << lx + 3 << "\" y=\"" << ly + 12 << "\" fill=\"#fff\" stroke=\"#000\" "
        << "stroke-width=\"0.3\">" << html_escape(o.label) << "</text></g>\n";
  }
  // Axes: ticks outside the frame.
  for (double v : xt.values) {
    const double x = px(v);
    out << "<path d=\"M" << x << ' ' << top + H << "v4\" stroke=\"#333\"/>";
    if (vertical_x)
      out << "<text class=\"x-tick\" transform=\"translate(" << x + 4 << ' ' << top + H + 7
          << ") rotate(-90)\" text-anchor=\"end\">" << xt.label(v) << "</text>\n";
    else
      out << "<text class=\"x-tick\" x=\"" << x << "\" y=\"" << top + H + 16
          << "\" text-anchor=\"middle\">" << xt.label(v) << "</text>\n";
  }
  for (double v : yt.values)
    out << "<path d=\"M" << left - 4 << ' ' << py(v) << "h4\" stroke=\"#333\"/><text class=\"y-tick\" x=\""
        << left - 6 << "\" y=\"" << py(v) + 4 << "\" text-anchor=\"end\">" << yt.label(v) << "</text>\n";
  const std::string u = in.axis_unit.empty() ? "" : " (" + in.axis_unit + ")";
  out << "<text class=\"x-label\" x=\"" << left + W / 2 << "\" y=\"" << top + H + bottom - 6
      << "\" text-anchor=\"middle\">" << html_escape(in.x_name + u) << "</text><text class=\"y-label\" "
      << "transform=\"translate(12 " << top + H / 2 << ") rotate(-90)\" text-anchor=\"middle\">"
      << html_escape(in.y_name + u) << "</text>\n";
  // Colour bar: all 256 entries of the table, 0 at the bottom.
  out << "<g class=\"colour-bar\" shape-rendering=\"crispEdges\">";
  for (int k = 0; k < 256; ++k)
    out << "<rect x=\"" << bar_x << "\" y=\"" << top + bar_h * (255 - k) / 256.0 << "\" width=\"14\" height=\""
        << bar_h / 256.0 + 0.3 << "\" fill=\"" << viridis_hex((k + 0.5) / 256.0) << "\"/>";
  out << "</g><rect x=\"" << bar_x << "\" y=\"" << top << "\" width=\"14\" height=\"" << bar_h
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
  for (double v : ct.values) {
    const double y = top + bar_h * (1.0 - v / hi);
    out << "<path d=\"M" << bar_x + 14 << ' ' << y << "h4\" stroke=\"#333\"/><text class=\"bar-tick\" x=\""
        << bar_x + 20 << "\" y=\"" << y + 4 << "\">" << ct.label(v) << "</text>\n";
  }
  out << "<text class=\"bar-unit\" x=\"" << bar_x << "\" y=\"" << top + bar_h + 16 << "\">"
      << html_escape(in.unit) << "</text>\n</svg>";
  std::string note = in.orientation;
  if (!in.outlines.empty()) note += (note.empty() ? "" : " ") + std::string("Dashed outline: the uniformity ROI.");
  if (undefined) note += (note.empty() ? "" : " ") + std::string("Grey: undefined cells.");
  if (bx > 1 || by > 1)
    note += (note.empty() ? "" : " ") + std::to_string(nx) + " x " + std::to_string(ny) +
            " cells drawn as " + std::to_string(mx) + " x " + std::to_string(my) + " block means.";
  if (!note.empty()) out << "<p class=\"orientation\">" << html_escape(note) << "</p>";
  out << "</figure>\n";
}

}  // namespace lg
