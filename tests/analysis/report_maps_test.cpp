// The viridis table, libpng round trips of the PNG writers, the detector and camera PNG maps
// (size, aspect ratio, colours at known cells against the table, the colour bar), axis ticks,
// and the SVG heatmap's geometry (aspect ratio, ticks, ROI outline).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "analysis/color_map.h"
#include "analysis/detector_png.h"
#include "analysis/svg_chart.h"
#include "analysis/svg_heatmap.h"
#include "core/png_image.h"

namespace fs = std::filesystem;
using namespace lg;

namespace {

fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "lightguide_report_maps_test";
  fs::create_directories(dir);
  return dir / name;
}

rgb8 pixel(const png_pixels& p, int x, int y) {
  const uint8_t* q = &p.pixels[(size_t(y) * p.width + x) * size_t(p.channels)];
  return {q[0], q[1], q[2]};
}

std::string text_of(const png_pixels& p, const std::string& key) {
  for (const auto& [k, v] : p.text)
    if (k == key) return v;
  return "";
}

}  // namespace

TEST(color_map, viridis_is_matplotlibs_256_entry_table) {
  // matplotlib's _viridis_data rows 0, 64, 128, 192, 255 times 255, rounded.
  EXPECT_EQ(viridis_entry(0), (rgb8{68, 1, 84}));
  EXPECT_EQ(viridis_entry(64), (rgb8{59, 82, 139}));
  EXPECT_EQ(viridis_entry(128), (rgb8{33, 145, 140}));
  EXPECT_EQ(viridis_entry(192), (rgb8{94, 201, 98}));
  EXPECT_EQ(viridis_entry(255), (rgb8{253, 231, 37}));
  std::set<rgb8> distinct;
  for (int k = 0; k < 256; ++k) distinct.insert(viridis_entry(k));
  EXPECT_GE(distinct.size(), 250u);  // a fine table, not a few stops
  // Each entry covers 1/256 of the scale.
  EXPECT_EQ(viridis(0.0), viridis_entry(0));
  EXPECT_EQ(viridis(1.0), viridis_entry(255));
  EXPECT_EQ(viridis(100.5 / 256), viridis_entry(100));
  EXPECT_EQ(viridis(NAN), viridis_entry(0));
  EXPECT_EQ(viridis_hex(1.0), "#fde725");
}

TEST(png_image, grey_and_rgb_round_trip_through_libpng_compressed) {
  std::vector<uint8_t> grey(64 * 48), rgb(64 * 48 * 3);
  for (size_t i = 0; i < grey.size(); ++i) grey[i] = uint8_t(i * 7 % 251);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 13 % 256);
  const fs::path g = temp_file("grey.png"), c = temp_file("rgb.png");
  write_png_grey(g.string(), 64, 48, grey);
  write_png_rgb(c.string(), 64, 48, rgb, {{"Scale", "0 to 5 lux"}});
  const png_pixels a = read_png(g.string()), b = read_png(c.string());
  EXPECT_EQ(a.width, 64);
  EXPECT_EQ(a.height, 48);
  EXPECT_EQ(a.channels, 1);
  EXPECT_EQ(a.pixels, grey);
  EXPECT_EQ(b.channels, 3);
  EXPECT_EQ(b.pixels, rgb);
  EXPECT_EQ(text_of(b, "Scale"), "0 to 5 lux");
  // Deflate-compressed: a smooth image takes a small share of its raw size.
  std::vector<uint8_t> flat(256 * 256, 0);
  for (size_t i = 0; i < flat.size(); ++i) flat[i] = uint8_t(i % 256);
  EXPECT_LT(encode_png(256, 256, 1, flat).size(), flat.size() / 20);
  EXPECT_THROW(encode_png(4, 4, 1, std::vector<uint8_t>(15)), std::invalid_argument);
  EXPECT_THROW(decode_png_bytes({1, 2, 3}), std::runtime_error);
  std::vector<uint8_t> truncated = encode_png(64, 48, 3, rgb);
  truncated.resize(truncated.size() / 2);
  EXPECT_THROW(decode_png_bytes(truncated), std::runtime_error);
}

TEST(detector_png, map_has_the_detector_aspect_and_viridis_colours_at_known_cells) {
  // 30 x 120 mm, 3 x 8 cells: value = 1 + ix + 3 iy lux, so cell (2, 7) is the maximum 24.
  irradiance_detector d;
  d.id = "strip";
  d.width = 30;
  d.height = 120;
  d.nx = 3;
  d.ny = 8;
  std::vector<estimate> cells;
  for (int iy = 0; iy < d.ny; ++iy)
    for (int ix = 0; ix < d.nx; ++ix) cells.push_back({1.0 + ix + 3.0 * iy, 0.1, 0.0, 0.2});
  cells[size_t(4) * 3 + 1].value = NAN;  // one undefined cell: grey
  const fs::path path = temp_file("strip.png");
  const png_map_layout L = write_detector_png(path.string(), d, cells);
  const png_pixels p = read_png(path.string());
  ASSERT_EQ(p.width, L.width);
  ASSERT_EQ(p.height, L.height);
  ASSERT_EQ(p.channels, 3);
  EXPECT_EQ(L.map_h, 512);
  EXPECT_EQ(L.map_w, 128);  // 30 / 120 of 512
  EXPECT_DOUBLE_EQ(L.scale_max, 24.0);
  for (int iy = 0; iy < d.ny; ++iy)
    for (int ix = 0; ix < d.nx; ++ix) {
      // Cell centre in the image: +y edge (iy = ny - 1) in the top row.
      const int x = L.map_x + int((ix + 0.5) * L.map_w / d.nx);
      const int y = L.map_y + int((d.ny - 1 - iy + 0.5) * L.map_h / d.ny);
      const double v = cells[size_t(iy) * 3 + ix].value;
      const rgb8 want = std::isfinite(v) ? viridis(v / 24.0) : rgb8{187, 187, 187};
      EXPECT_EQ(pixel(p, x, y), want) << "cell " << ix << ", " << iy;
    }
  // The colour bar right of the map runs from the top colour down to the bottom one.
  const int bar_x = L.map_x + L.map_w + 16 + 8;
  EXPECT_EQ(pixel(p, bar_x, L.map_y), viridis_entry(255));
  EXPECT_EQ(pixel(p, bar_x, L.map_y + L.map_h - 1), viridis_entry(0));
  // Tick labels are drawn in black beside the bar.
  int black = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = bar_x + 12; x < p.width; ++x) black += pixel(p, x, y) == rgb8{0, 0, 0};
  EXPECT_GT(black, 100);
  EXPECT_NE(text_of(p, "Scale").find("0 to 24 lux"), std::string::npos) << text_of(p, "Scale");
}

TEST(detector_png, camera_png_has_the_cameras_pixel_count) {
  camera_stats c;
  c.id = "eye";
  c.width = 40;
  c.height = 24;
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) c.pixels.push_back({double(x), 0.0, 0.0, 0.0});
  const fs::path path = temp_file("eye.png");
  write_camera_png(path.string(), c);
  const png_pixels p = read_png(path.string());
  EXPECT_EQ(p.width, 40);
  EXPECT_EQ(p.height, 24);
  // Scale: 0 to the 99th percentile of 0..39 (each 24 times): 39.
  EXPECT_EQ(pixel(p, 0, 5), viridis_entry(0));
  EXPECT_EQ(pixel(p, 20, 5), viridis(20.0 / 39.0));
  EXPECT_EQ(pixel(p, 39, 23), viridis_entry(255));
}

TEST(detector_png, a_mostly_black_camera_is_scaled_to_its_lit_pixels) {
  // A small LED: 5 of 1000 pixels lit (1 to 5 cd/m^2). The top of the scale is the 99th
  // percentile of the lit pixels, 5 (rank min(4, 0.99 x 5)); over all pixels it would be 0
  // and every lit pixel would take the top colour.
  camera_stats c;
  c.id = "led";
  c.width = 40;
  c.height = 25;
  c.pixels.assign(1000, {0.0, 0.0, 0.0, 0.0});
  for (int k = 1; k <= 5; ++k) c.pixels[size_t(100 * k)].value = double(k);
  EXPECT_EQ(camera_scale_max(c), 5.0);
  const fs::path path = temp_file("led.png");
  write_camera_png(path.string(), c);
  const png_pixels p = read_png(path.string());
  EXPECT_EQ(pixel(p, 100 % 40, 100 / 40), viridis(1.0 / 5.0));
  EXPECT_EQ(pixel(p, 500 % 40, 500 / 40), viridis_entry(255));
  EXPECT_EQ(pixel(p, 0, 0), viridis_entry(0));
}

TEST(svg_chart, nice_ticks_give_4_to_6_even_ticks_in_one_format) {
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{
           {-12, 12}, {-150, 150}, {0, 1}, {0, 24.0}, {0, 0.0037}, {-2000, 2000}, {0, 7.3e5}, {3, 3}, {0, 96}}) {
    const axis_ticks t = nice_ticks(lo, hi);
    SCOPED_TRACE(std::to_string(lo) + " .. " + std::to_string(hi));
    ASSERT_GE(t.values.size(), 4u);
    ASSERT_LE(t.values.size(), 6u);
    for (size_t k = 1; k < t.values.size(); ++k) EXPECT_NEAR(t.values[k] - t.values[k - 1], t.step, 1e-9 * t.step);
    const auto decimals = [](const std::string& l) {
      const size_t d = l.find('.');
      return d == std::string::npos ? size_t(0) : l.size() - d - 1;
    };
    const double widen = lo == hi ? 1.0 : 0.0;
    for (double v : t.values) {
      EXPECT_GE(v, lo - widen - 1e-9 * t.step);
      EXPECT_LE(v, hi + widen + 1e-9 * t.step);
      EXPECT_EQ(decimals(t.label(v)), decimals(t.label(t.values[0]))) << "one number format";
      EXPECT_NEAR(std::stod(t.label(v)), v, 1e-6 * t.step);
    }
  }
  EXPECT_EQ(nice_ticks(0, 1).label(-1e-17), "0.00");  // step 0.25; no "-0.00"
}

TEST(svg_heatmap, frame_has_the_maps_aspect_with_ticks_and_the_roi) {
  heatmap_input in;
  in.title = "strip";
  in.unit = "lux";
  in.nx = 4;
  in.ny = 50;
  for (int k = 0; k < 200; ++k) in.values.push_back(k);
  in.x_min = -12, in.x_max = 12, in.y_min = -150, in.y_max = 150;
  in.outlines = {rectangle_outline("ROI", -6, -100, 6, 100)};
  std::ostringstream out;
  svg_heatmap(out, in);
  const std::string s = out.str();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(s, m, std::regex("class=\"map-frame\" x=\"[^\"]+\" y=\"[^\"]+\" width=\"([^\"]+)\" height=\"([^\"]+)\"")));
  EXPECT_NEAR(std::stod(m[1]) / std::stod(m[2]), 24.0 / 300.0, 1e-9);
  for (const char* cls : {"x-tick", "y-tick", "bar-tick"}) {
    const std::regex tick(std::string("class=\"") + cls + "\"");
    const auto n = std::distance(std::sregex_iterator(s.begin(), s.end(), tick), std::sregex_iterator());
    EXPECT_GE(n, 4) << cls;
    EXPECT_LE(n, 6) << cls;
  }
  EXPECT_NE(s.find("x (mm)"), std::string::npos);
  EXPECT_NE(s.find("class=\"outline\""), std::string::npos);
  EXPECT_NE(s.find("Dashed outline: the uniformity ROI."), std::string::npos);
  // The largest cell takes the table's top colour, the smallest its bottom one.
  EXPECT_NE(s.find("fill=\"#fde725\""), std::string::npos);
  EXPECT_NE(s.find("fill=\"#440154\""), std::string::npos);
}
