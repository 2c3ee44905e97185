// Runs that would silently waste the designer's time warn, on stderr and in summary.json:
// a source shut in a closed absorber, a detector facing away from the light, photons stopped
// by the bounce cap. A clean example warns about nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/cli_run.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

bool has_warning(const json& summary, const std::string& text) {
  for (const auto& w : summary["warnings"])
    if (w.get<std::string>().find(text) != std::string::npos) return true;
  return false;
}

TEST(warnings, buried_source_dark_detector_and_bounce_cap_are_reported) {
  const fs::path dir = lg::test::fresh_dir("warnings", "bad");
  json j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json");
  j["materials"] = {{"black", {{"type", "absorber"}}}};
  j["geometry"] = {{{"id", "housing"}, {"type", "box"}, {"material", "black"},
                    {"center", {0, 0, 100}}, {"size", {10, 10, 10}}}};
  j["solver"] = {{"method", "forward"}, {"photons", 20000}};
  std::ofstream(dir / "buried.json") << j.dump(2);
  auto r = lg::test::run_lightguide("validate " + (dir / "buried.json").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: " + (dir / "buried.json").string() +
                       ": source 0 at [0, 0, 100] lies inside the closed absorber 'housing'"),
            std::string::npos) << r.out;
  r = lg::test::run_lightguide("run " + (dir / "buried.json").string() + " -o " +
                               (dir / "buried").string() + " -q");
  EXPECT_EQ(r.code, 0) << r.out;
  const json s = read_json(dir / "buried" / "summary.json");
  EXPECT_TRUE(has_warning(s, "lies inside the closed absorber 'housing'")) << s["warnings"];
  EXPECT_TRUE(has_warning(s, "detector 'floor' received no light from 20000 photons")) << s["warnings"];
  EXPECT_NE(r.out.find("warning: detector 'floor' received no light"), std::string::npos) << r.out;

  // A detector facing away from the source, and a bounce cap far too low for a mirror box.
  j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json");
  j["detectors"][0]["normal"] = {0, 0, -1};
  j["materials"] = {{"silver", {{"type", "mirror"}, {"reflectance", 0.98}}}};
  j["geometry"] = {{{"id", "box"}, {"type", "box"}, {"material", "silver"},
                    {"center", {0, 0, 0}}, {"size", {1000, 1000, 1000}}}};
  j["solver"] = {{"method", "forward"}, {"photons", 20000}, {"max_bounces", 3}};
  std::ofstream(dir / "away.json") << j.dump(2);
  r = lg::test::run_lightguide("run " + (dir / "away.json").string() + " -o " +
                               (dir / "away").string() + " -q");
  EXPECT_EQ(r.code, 0) << r.out;
  const json a = read_json(dir / "away" / "summary.json");
  EXPECT_TRUE(has_warning(a, "reached the bounce cap (solver.max_bounces)")) << a["warnings"];
  EXPECT_FALSE(has_warning(a, "lies inside")) << a["warnings"];  // a mirror box is not black
}

TEST(warnings, an_error_bound_that_is_mostly_bias_is_reported) {
  // README: a camera mean whose error bound is mostly the estimated bias of density
  // estimation warns. Classic kernels that barely shrink (alpha 0.99) from a 20 mm, 30 deg
  // start, looking into the rod: the bias estimate is about 70 % of the bound.
  const fs::path dir = lg::test::fresh_dir("warnings", "bias");
  json j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / "pmma_rod_viewer.json");
  j["detectors"][0]["pixels"] = {24, 24};
  j["solver"] = {{"method", "sppm"}, {"passes", 16}, {"photons_per_pass", 1000},
                 {"kernel_schedule", "classic"}, {"initial_radius_mm", 20}, {"initial_cone_deg", 30},
                 {"alpha", 0.99}, {"alpha_cone", 0.99}, {"seed", 1}};
  std::ofstream(dir / "spec.json") << j.dump(2);
  const auto r = lg::test::run_lightguide("run " + (dir / "spec.json").string() + " -o " +
                                          (dir / "out").string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const json s = read_json(dir / "out" / "summary.json");
  const json& c = s["cameras"]["eye"];
  const double bias = c["mean_bias_cd_m2"].get<double>(), error = c["mean_error_cd_m2"].get<double>();
  ASSERT_GT(std::abs(bias), 0.5 * error) << "the scene no longer makes a bias-dominated bound";
  EXPECT_TRUE(has_warning(s, "camera 'eye' mean: the error bound")) << s["warnings"];
  EXPECT_TRUE(has_warning(s, "is mostly the estimated bias of density estimation")) << s["warnings"];
  EXPECT_NE(r.out.find("warning: camera 'eye' mean: the error bound"), std::string::npos) << r.out;
}

TEST(warnings, a_sound_example_has_none) {
  const fs::path dir = lg::test::fresh_dir("warnings", "clean");
  const auto r = lg::test::run_lightguide(
      "run " + (fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json").string() + " -o " +
      dir.string() + " -q --photons 20000");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_json(dir / "summary.json")["warnings"], json::array());
  EXPECT_EQ(r.out.find("warning:"), std::string::npos) << r.out;
}

}  // namespace
