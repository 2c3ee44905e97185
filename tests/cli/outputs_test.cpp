// What `lightguide run` writes, read back: the EXR maps and images hold the CSV's values with
// the top row up (a detector's +y edge, a camera image's top), the PNG preview is the
// documented tone map (99th percentile to white, sRGB gamma), and a failure that is not a bad
// spec exits 1 and writes nothing.
#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/color_map.h"
#include "tests/cli/cli_run.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A single-channel EXR ("Y") as row-major floats, row 0 first as stored (the image top).
struct exr_image {
  int w = 0, h = 0;
  std::vector<float> v;
  float at(int x, int y) const { return v[size_t(y) * w + x]; }
};
exr_image read_exr(const fs::path& p) {
  Imf::InputFile file(p.c_str());
  const auto dw = file.header().dataWindow();
  exr_image im;
  im.w = dw.max.x - dw.min.x + 1;
  im.h = dw.max.y - dw.min.y + 1;
  EXPECT_NE(file.header().channels().findChannel("Y"), nullptr) << p;
  im.v.resize(size_t(im.w) * im.h);
  Imf::FrameBuffer fb;
  fb.insert("Y", Imf::Slice(Imf::FLOAT,
                            reinterpret_cast<char*>(im.v.data() - dw.min.x - size_t(dw.min.y) * im.w),
                            sizeof(float), sizeof(float) * size_t(im.w)));
  file.setFrameBuffer(fb);
  file.readPixels(dw.min.y, dw.max.y);
  return im;
}

// The numeric rows of a results CSV (comment lines and the header skipped).
std::vector<std::vector<double>> csv_numbers(const fs::path& p) {
  std::istringstream in(read_text(p));
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || !(std::isdigit(uint8_t(line[0])) || line[0] == '-')) continue;
    std::vector<double> r;
    std::istringstream s(line);
    for (std::string f; std::getline(s, f, ',');) r.push_back(std::stod(f));
    rows.push_back(r);
  }
  return rows;
}

TEST(cli, exr_and_png_hold_the_values_with_the_top_row_up) {
  // A disc emitter facing down, 15 mm off the axis towards +y, over a floor detector; a
  // camera on the floor looks straight up at it with up = +y, so the disc is in the image's
  // upper half and the floor is lit most towards its +y edge.
  const fs::path dir = lg::test::fresh_dir("outputs", "images");
  const json spec = {
      {"name", "disc over a floor, seen from below"},
      {"geometry", json::array()},
      {"sources", {{{"type", "lambertian_disc"}, {"flux_lm", 100}, {"center", {0, 15, 100}},
                    {"normal", {0, 0, -1}}, {"radius", 10}}}},
      {"detectors",
       {{{"id", "floor"}, {"type", "irradiance_plane"}, {"center", {0, 0, 0}},
         {"normal", {0, 0, 1}}, {"size", {200, 200}}, {"cells", {8, 10}}},
        {{"id", "eye"}, {"type", "luminance_camera"}, {"position", {0, 0, 1}},
         {"look_at", {0, 0, 100}}, {"up", {0, 1, 0}}, {"fov_deg", 40}, {"pixels", {24, 20}}}}},
      {"solver", {{"method", "path"}, {"passes", 8}, {"seed", 3}}}};
  std::ofstream(dir / "spec.json") << spec.dump(2);
  const auto r = lg::test::run_lightguide("run " + (dir / "spec.json").string() + " -o " +
                                          (dir / "out").string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;

  // Detector: EXR row 0 is the +y edge; every pixel is its CSV cell (as a float).
  const auto cells = csv_numbers(dir / "out" / "floor.csv");
  ASSERT_EQ(cells.size(), 80u);
  const exr_image map = read_exr(dir / "out" / "floor.exr");
  ASSERT_EQ(map.w, 8);
  ASSERT_EQ(map.h, 10);
  for (int iy = 0; iy < 10; ++iy)
    for (int ix = 0; ix < 8; ++ix) {
      const auto& c = cells[size_t(iy) * 8 + ix];  // rows of the CSV: iy outer, ix inner
      EXPECT_NEAR(c[0], -87.5 + 25.0 * ix, 1e-9);
      EXPECT_NEAR(c[1], -90.0 + 20.0 * iy, 1e-9);
      EXPECT_NEAR(map.at(ix, 9 - iy), c[2], 1e-6 * std::abs(c[2]) + 1e-30)
          << "cell " << ix << ", " << iy << " (y " << c[1] << " mm)";
    }
  double top = 0.0, bottom = 0.0;
  for (int ix = 0; ix < 8; ++ix) top += map.at(ix, 0), bottom += map.at(ix, 9);
  EXPECT_GT(top, 1.5 * bottom) << "the +y edge, nearer the disc, is the EXR's top row";

  // Camera: EXR row 0 is the image top (CSV py = 0), the disc in the upper half.
  const auto pix = csv_numbers(dir / "out" / "eye.csv");
  ASSERT_EQ(pix.size(), 480u);
  const exr_image img = read_exr(dir / "out" / "eye.exr");
  ASSERT_EQ(img.w, 24);
  ASSERT_EQ(img.h, 20);
  for (const auto& p : pix)
    EXPECT_NEAR(img.at(int(p[0]), int(p[1])), p[2], 1e-6 * std::abs(p[2]) + 1e-30)
        << "pixel " << p[0] << ", " << p[1];
  double upper = 0.0, lower = 0.0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 24; ++x) (y < 10 ? upper : lower) += img.at(x, y);
  EXPECT_GT(upper, 0.0);
  EXPECT_EQ(lower, 0.0) << "the disc (y 5-25 mm at 99 mm, 0.05-0.25 of the half height up) is "
                           "all in the upper half";

  // PNG: 8-bit colour, the same size: viridis from 0 to the 99th percentile of the positive
  // pixels (README), entry floor(256 v / top) of the table (checked against matplotlib in
  // tests/analysis/report_maps_test.cpp), brighter pixels the top entry.
  const lg::test::image png = lg::test::decode_png(read_text(dir / "out" / "eye.png"));
  ASSERT_EQ(png.w, 24);
  ASSERT_EQ(png.h, 20);
  std::vector<float> positive;
  for (float v : img.v)
    if (v > 0.0f) positive.push_back(v);
  ASSERT_GT(positive.size(), 20u);
  std::sort(positive.begin(), positive.end());
  const double scale_top = positive[std::min(positive.size() - 1, size_t(0.99 * positive.size()))];
  int mid = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 24; ++x) {
      const double t = std::clamp(double(img.at(x, y)) / scale_top, 0.0, 1.0);
      // The EXR holds floats and the PNG was made from doubles: a value on an entry's edge
      // may land on its neighbour.
      const int k = std::min(255, int(t * 256.0));
      const uint32_t got = png.rgba[size_t(y) * png.w + x];
      bool match = false;
      for (int e = std::max(0, k - 1); e <= std::min(255, k + 1); ++e) {
        const lg::rgb8 want = lg::viridis_entry(e);
        match = match || (int(got >> 24) == int(want[0]) && int((got >> 16) & 255u) == int(want[1]) &&
                          int((got >> 8) & 255u) == int(want[2]));
      }
      EXPECT_TRUE(match) << "pixel " << x << ", " << y << ": t " << t << ", entry " << k;
      if (t > 0.05 && t < 0.95) ++mid;
    }
  EXPECT_GE(mid, 3) << "too few pixels inside the scale to see the colour map";
}

TEST(cli, other_failures_exit_1_and_write_nothing) {
  // README: exit 1 on any failure that is not a bad spec, bad arguments or an unusable
  // results folder (2). Here every write fails: a file-size limit of 1 KiB (as a full disk).
  const fs::path dir = lg::test::fresh_dir("outputs", "exit1");
  const auto r = lg::test::run_shell(
      "ulimit -f 1; $LG run " + (fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json").string() +
      " -o " + (dir / "out").string() + " --photons 2000 -q");
  const std::string& out = r.out;
  EXPECT_EQ(r.code, 1) << out;
  EXPECT_NE(out.find("error: "), std::string::npos) << out;
  EXPECT_NE(out.find("cannot write"), std::string::npos) << out;
  for (const auto& e : fs::directory_iterator(dir / "out")) {  // no result and no staging left
    const std::string n = e.path().filename().string();
    EXPECT_TRUE(n == ".lightguide.lock") << n;
  }

  // The same for `mesh`, whose write failure reaches main's handler of runtime errors.
  const auto m = lg::test::run_shell("ulimit -f 1; $LG mesh " +
                                     (fs::path(LIGHTGUIDE_EXAMPLES) / "pmma_rod_led.json").string() +
                                     " -o " + (dir / "rod.obj").string());
  EXPECT_EQ(m.code, 1) << m.out;
  EXPECT_NE(m.out.find("error: "), std::string::npos) << m.out;
  EXPECT_FALSE(fs::exists(dir / "rod.obj"));
}

}  // namespace
