// The reported standard errors of efficiency and the uniformity metrics against their spread
// over repeated real runs with different seeds (forward tracer, `lightguide run` per seed):
// s^2 / mean(stderr^2) ~ chi2(R-1) when the errors are right; two-sided bound at the
// suite's false-alarm rate with Bonferroni over metrics and scenes. Two scenes: a point source
// over a plane (sparse dim corners, peaked centre) and a collimated beam filling a plane
// (evenly lit: min and max over many equal cells, where the old jackknife was 2x too large).
// This is the plumbing check, end to end through `lightguide run` (20 seeds: it accepts errors
// from 0.54x to 3x the true ones). The calibration with power (rejecting 0.8x and 1.25x)
// is in-process: tests/analysis/uniformity_test.cpp (600 synthetic runs a case, split-sample
// and bootstrap errors) and tests/analysis/detector_stats_test.cpp (per-cell stderr_lux).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"
#include "tests/core/stats.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int seeds = 20;
constexpr int scenes = 2;
const char* metrics[] = {"efficiency", "min_over_max", "min_over_mean",
                         "cv",         "nine_point",   "thirteen_point"};
constexpr int metric_count = 6;

void expect_errors_match_spread(const json& spec, const std::string& name) {
  const fs::path dir = lg::test::fresh_dir("seeds", name);
  std::ofstream(dir / "spec.json") << spec.dump(2);
  std::vector<double> v[metric_count], se2[metric_count];
  for (int s = 1; s <= seeds; ++s) {
    const auto r =
        lg::test::run_lightguide("run " + (dir / "spec.json").string() + " -o " +
                                 (dir / "out").string() + " --quiet --seed " + std::to_string(s));
    ASSERT_EQ(r.code, 0) << r.out;
    std::ifstream in(dir / "out" / "summary.json");
    const json d = json::parse(in)["detectors"]["floor"];
    for (int i = 0; i < metric_count; ++i) {
      const json& m = i == 0 ? json{{"value", d["efficiency"]}, {"stderr", d["efficiency_stderr"]}}
                             : d["uniformity"][metrics[i]];
      ASSERT_TRUE(m["value"].is_number()) << metrics[i];
      v[i].push_back(m["value"].get<double>());
      se2[i].push_back(std::pow(m["stderr"].get<double>(), 2));
    }
  }
  const double alpha = lg::test::false_alarm / (metric_count * scenes);
  for (int i = 0; i < metric_count; ++i) {
    double mean = 0.0, mse = 0.0, ss = 0.0;
    for (int k = 0; k < seeds; ++k) {
      mean += v[i][k] / seeds;
      mse += se2[i][k] / seeds;
    }
    for (double x : v[i]) ss += (x - mean) * (x - mean);
    const double chi2 = ss / mse;
    const double p = lg::test::chi_square_p_value(chi2, seeds - 1);
    EXPECT_GT(2.0 * std::min(p, 1.0 - p), alpha)
        << name << " " << metrics[i] << ": spread over seeds " << std::sqrt(ss / (seeds - 1))
        << ", mean reported stderr " << std::sqrt(mse) << " (chi2 " << chi2 << ", dof " << seeds - 1
        << ")";
  }
}

TEST(uniformity_seeds, point_over_plane_errors_match_spread) {
  std::ifstream in(fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json");
  json j = json::parse(in);
  j["solver"] = {{"method", "forward"}, {"photons", 40000}};  // 30 photons in a mean cell
  expect_errors_match_spread(j, "point");
}

TEST(uniformity_seeds, evenly_lit_plane_errors_match_spread) {
  const json j = {{"name", "collimated beam filling a plane"},
                  {"geometry", json::array()},
                  {"sources",
                   {{{"type", "collimated_disc"},
                     {"flux_lm", 100},
                     {"center", {0, 0, 50}},
                     {"direction", {0, 0, -1}},
                     {"radius", 150}}}},
                  {"detectors",
                   {{{"id", "floor"},
                     {"type", "irradiance_plane"},
                     {"center", {0, 0, 0}},
                     {"normal", {0, 0, 1}},
                     {"size", {200, 200}},
                     {"cells", {10, 10}}}}},
                  {"solver", {{"method", "forward"}, {"photons", 100000}}}};  // 566 photons a cell
  expect_errors_match_spread(j, "even");
}

}  // namespace
