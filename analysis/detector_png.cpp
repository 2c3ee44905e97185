#include "analysis/detector_png.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "analysis/color_map.h"
#include "analysis/grid_map.h"
#include "analysis/svg_chart.h"
#include "core/png_image.h"

namespace lg {
namespace {

// A 5 x 7 pixel font for the tick labels and units: rows top down, bit 4 the leftmost column.
struct glyph {
  char c;
  uint8_t rows[7];
};
constexpr glyph font[] = {
    {'0', {14, 17, 19, 21, 25, 17, 14}}, {'1', {4, 12, 4, 4, 4, 4, 14}},
    {'2', {14, 17, 1, 2, 4, 8, 31}},     {'3', {31, 2, 4, 2, 1, 17, 14}},
    {'4', {2, 6, 10, 18, 31, 2, 2}},     {'5', {31, 16, 30, 1, 1, 17, 14}},
    {'6', {6, 8, 16, 30, 17, 17, 14}},   {'7', {31, 1, 2, 4, 8, 8, 8}},
    {'8', {14, 17, 17, 14, 17, 17, 14}}, {'9', {14, 17, 17, 15, 1, 2, 12}},
    {'.', {0, 0, 0, 0, 0, 12, 12}},      {'-', {0, 0, 0, 31, 0, 0, 0}},
    {'+', {0, 4, 4, 31, 4, 4, 0}},       {'e', {0, 0, 14, 17, 31, 16, 14}},
    {'l', {12, 4, 4, 4, 4, 4, 14}},      {'u', {0, 0, 17, 17, 17, 19, 13}},
    {'x', {0, 0, 17, 10, 4, 10, 17}},    {'c', {0, 0, 14, 16, 16, 17, 14}},
    {'d', {1, 1, 13, 19, 17, 17, 15}},   {'/', {0, 1, 2, 4, 8, 16, 0}},
    {'m', {0, 0, 26, 21, 21, 17, 17}},   {'^', {4, 10, 17, 0, 0, 0, 0}},
    {' ', {0, 0, 0, 0, 0, 0, 0}},
};
constexpr int glyph_scale = 2;  // 10 x 14 px characters
constexpr int char_w = 6 * glyph_scale, char_h = 7 * glyph_scale;

struct canvas {
  int w, h;
  std::vector<uint8_t> rgb;
  void set(int x, int y, rgb8 c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    std::memcpy(&rgb[(size_t(y) * w + x) * 3], c.data(), 3);
  }
  void text(int x, int y, const std::string& s) {  // y: top of the characters
    for (char ch : s) {
      for (const glyph& g : font)
        if (g.c == ch)
          for (int r = 0; r < 7; ++r)
            for (int col = 0; col < 5; ++col)
              if (g.rows[r] >> (4 - col) & 1)
                for (int k = 0; k < glyph_scale * glyph_scale; ++k)
                  set(x + col * glyph_scale + k % glyph_scale, y + r * glyph_scale + k / glyph_scale, {0, 0, 0});
      x += char_w;
    }
  }
};

constexpr rgb8 undefined_grey = {187, 187, 187};

// Like every result file: a temporary renamed into place, so a killed run leaves no half PNG.
void write_png_atomic(const std::string& path, const std::vector<uint8_t>& bytes) {
  write_file_atomic(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace

png_map_layout write_map_png(const std::string& path, const std::vector<double>& values, int nx,
                             int ny, double x_mm, double y_mm, const std::string& unit,
                             const std::string& title) {
  if (nx <= 0 || ny <= 0 || values.size() != size_t(nx) * size_t(ny))
    throw std::invalid_argument("write_map_png: size does not match the data");
  if (!(x_mm > 0) || !(y_mm > 0)) x_mm = nx, y_mm = ny;
  double hi = 0.0;
  for (double v : values)
    if (std::isfinite(v)) hi = std::max(hi, v);
  const double top_value = hi > 0 ? hi : 1.0;
  const axis_ticks ticks = nice_ticks(0.0, top_value);

  png_map_layout L;
  L.scale_max = top_value;
  const double s = 512.0 / std::max(x_mm, y_mm);
  L.map_w = std::max(1, int(std::lround(x_mm * s)));
  L.map_h = std::max(1, int(std::lround(y_mm * s)));
  L.map_x = 8;
  L.map_y = 8;
  const int bar_h = std::max(L.map_h, 160), bar_x = L.map_x + L.map_w + 16, bar_w = 16;
  size_t longest = unit.size();
  for (double v : ticks.values) longest = std::max(longest, ticks.label(v).size() + 1);
  L.width = bar_x + bar_w + 6 + int(longest) * char_w + 8;
  L.height = L.map_y + std::max(L.map_h, bar_h + char_h + 8) + 8;
  canvas c{L.width, L.height, std::vector<uint8_t>(size_t(L.width) * L.height * 3, 255)};

  for (int y = 0; y < L.map_h; ++y)
    for (int x = 0; x < L.map_w; ++x) {
      const int ix = std::min(nx - 1, int((x + 0.5) * nx / L.map_w));
      const int iy = std::min(ny - 1, int((y + 0.5) * ny / L.map_h));
      const double v = values[size_t(iy) * nx + ix];
      c.set(L.map_x + x, L.map_y + y, std::isfinite(v) ? viridis(v / top_value) : undefined_grey);
    }
  // The colour bar: one row per pixel, its centre's value; ticks and labels right of it.
  for (int y = 0; y < bar_h; ++y)
    for (int x = 0; x < bar_w; ++x) c.set(bar_x + x, L.map_y + y, viridis(1.0 - (y + 0.5) / bar_h));
  for (double v : ticks.values) {
    const int y = L.map_y + int(std::lround((1.0 - v / top_value) * (bar_h - 1)));
    for (int x = 0; x < 5; ++x) c.set(bar_x + bar_w + x, y, {0, 0, 0});
    c.text(bar_x + bar_w + 7, std::clamp(y - char_h / 2, 0, L.height - char_h), ticks.label(v));
  }
  c.text(bar_x, L.map_y + bar_h + 6, unit);

  char scale[200];
  std::snprintf(scale, sizeof scale, "viridis, 0 to %.6g %s (colour bar right of the map)",
                top_value, unit.c_str());
  write_png_atomic(path, encode_png(L.width, L.height, 3, c.rgb,
                                    {{"Title", title}, {"Scale", scale}, {"Software", "lightguide"}}));
  return L;
}

png_map_layout write_detector_png(const std::string& path, const irradiance_detector& d,
                                  const std::vector<estimate>& cell_lux, const std::string& quantity,
                                  const std::string& unit) {
  const grid_map m = detector_map(d, cell_lux);
  const auto mm = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  return write_map_png(path, m.top_down_values(), m.nx, m.ny, d.width, d.height, unit,
                       "detector '" + d.id + "': " + quantity + " (" + unit + "), " + std::to_string(d.nx) + " x " +
                           std::to_string(d.ny) + " cells, " + mm(d.width) + " x " +
                           mm(d.height) + " mm, top = +y edge");
}

double camera_scale_max(const camera_stats& c) {
  // Of the lit pixels: a camera that sees a small LED is mostly black, and the 99th percentile
  // of all pixels would then put the scale's top at nothing.
  std::vector<double> finite;
  for (const estimate& e : c.pixels)
    if (std::isfinite(e.value) && e.value > 0.0) finite.push_back(e.value);
  double white = 0.0;
  if (!finite.empty()) {
    const size_t k = std::min(finite.size() - 1, size_t(0.99 * double(finite.size())));
    std::nth_element(finite.begin(), finite.begin() + ptrdiff_t(k), finite.end());
    white = finite[k];
  }
  return white > 0 ? white : 1.0;
}

void write_camera_png(const std::string& path, const camera_stats& c) {
  const double white = camera_scale_max(c);
  std::vector<uint8_t> rgb(size_t(c.width) * size_t(c.height) * 3);
  for (size_t i = 0; i < c.pixels.size() && i * 3 < rgb.size(); ++i) {
    const double v = c.pixels[i].value;
    const rgb8 col = std::isfinite(v) ? viridis(v / white) : undefined_grey;
    std::memcpy(&rgb[i * 3], col.data(), 3);
  }
  char scale[200];
  std::snprintf(scale, sizeof scale,
                "viridis, 0 to %.6g cd/m^2 (the 99th percentile; brighter pixels take the top colour)",
                white);
  write_png_atomic(path, encode_png(c.width, c.height, 3, rgb,
                                    {{"Title", "camera '" + c.id + "': luminance (cd/m^2)"},
                                     {"Scale", scale}, {"Software", "lightguide"}}));
}

}  // namespace lg
