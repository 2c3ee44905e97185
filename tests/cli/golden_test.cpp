// Golden regressions for bundled examples: a small forward run at a fixed photon count and seed
// must reproduce the committed summary numbers (tests/golden/EXAMPLE.csv: ledger fractions,
// per detector efficiency and every uniformity metric, each with its standard error) within
// statistical tolerance, not byte for byte: a change of the physics or the random streams that
// stays within the noise passes, a real regression does not. Two independent runs differ by
// sqrt(se_golden^2 + se_now^2) in standard deviation; the bound is test::z_bound over every
// number of the example (Bonferroni at the suite's false-alarm rate, about 4.9 sigma for a
// dozen numbers). An undefined metric (null) must stay undefined. A ledger channel that no
// photon reached is not reported: missing on either side it counts as 0 +- 0.
// Regenerate after an intended change: LIGHTGUIDE_UPDATE_GOLDEN=1 ./cli_tests
// --gtest_filter='golden*'
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/cli_run.h"
#include "tests/core/stats.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr uint64_t photons = 50000;
constexpr uint64_t seed = 11;

struct number {
  double value = NAN, stderr_ = NAN;  // NaN value: undefined metric
};

// The summary numbers of a run, keyed "ledger:CHANNEL" and "DETECTOR:METRIC".
std::map<std::string, number> summary_numbers(const json& s) {
  std::map<std::string, number> n;
  const auto get = [](const json& v) { return v.is_number() ? v.get<double>() : NAN; };
  for (const auto& [k, v] : s["ledger"]["fractions"].items())
    n["ledger:" + k] = {get(v["fraction"]), get(v["stderr"])};
  for (const auto& [id, d] : s["detectors"].items()) {
    n[id + ":efficiency"] = {get(d["efficiency"]), get(d["efficiency_stderr"])};
    for (const auto& [m, e] : d["uniformity"].items())
      if (e.is_object()) n[id + ":" + m] = {get(e["value"]), get(e["stderr"])};
  }
  return n;
}

void check_example(const std::string& example) {
  const fs::path dir = lg::test::fresh_dir("golden", example);
  const auto r = lg::test::run_lightguide(
      "run " + (fs::path(LIGHTGUIDE_EXAMPLES) / (example + ".json")).string() + " -o " +
      (dir / "out").string() + " --quiet --photons " + std::to_string(photons) + " --seed " +
      std::to_string(seed));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "out" / "summary.json");
  const auto now = summary_numbers(json::parse(in));
  const fs::path golden = fs::path(LIGHTGUIDE_GOLDEN) / (example + ".csv");

  // Only "1" rewrites: an inherited LIGHTGUIDE_UPDATE_GOLDEN=0 (or any other value) must never
  // turn the comparison into a silent rewrite.
  const char* update = std::getenv("LIGHTGUIDE_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::ostringstream o;
    o.precision(10);
    o << "# lightguide golden summary of examples/" << example << ".json at --photons " << photons
      << " --seed " << seed << " (tests/cli/golden_test.cpp; empty value = undefined metric)\n"
      << "quantity,value,stderr\n";
    for (const auto& [k, v] : now)
      o << k << ','
        << (std::isnan(v.value) ? std::string()
                                : (std::ostringstream() << std::setprecision(10) << v.value).str())
        << ','
        << (std::isnan(v.stderr_)
                ? std::string()
                : (std::ostringstream() << std::setprecision(10) << v.stderr_).str())
        << '\n';
    std::ofstream(golden) << o.str();
    GTEST_SKIP() << "wrote " << golden;
  }

  std::ifstream g(golden);
  ASSERT_TRUE(g) << golden << " missing (LIGHTGUIDE_UPDATE_GOLDEN=1 writes it)";
  std::map<std::string, number> want;
  for (std::string line; std::getline(g, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("quantity,", 0) == 0) continue;
    std::istringstream s(line);
    std::string k, v, e;
    std::getline(s, k, ',');
    std::getline(s, v, ',');
    std::getline(s, e, ',');
    want[k] = {v.empty() ? NAN : std::stod(v), e.empty() ? NAN : std::stod(e)};
  }
  ASSERT_FALSE(want.empty()) << golden;
  auto now_all = now;
  for (const auto& [k, n] : now)
    if (!want.count(k) && k.rfind("ledger:", 0) == 0) want[k] = {0.0, 0.0};
  for (const auto& [k, w] : want)
    if (!now_all.count(k) && k.rfind("ledger:", 0) == 0) now_all[k] = {0.0, 0.0};
  const double z = lg::test::z_bound(int(want.size()));
  for (const auto& [k, w] : want) {
    const auto it = now_all.find(k);
    if (it == now_all.end()) {
      ADD_FAILURE() << example << ": " << k << " is no longer reported";
      continue;
    }
    const number& n = it->second;
    if (std::isnan(w.value) || std::isnan(n.value)) {
      EXPECT_EQ(std::isnan(w.value), std::isnan(n.value))
          << example << ": " << k << " golden " << w.value << ", now " << n.value;
      continue;
    }
    const double sigma = std::sqrt(w.stderr_ * w.stderr_ + n.stderr_ * n.stderr_);
    EXPECT_LE(std::abs(n.value - w.value), z * sigma)
        << example << ": " << k << " golden " << w.value << " +- " << w.stderr_ << ", now "
        << n.value << " +- " << n.stderr_ << " (bound " << z << " sigma)";
  }
  for (const auto& [k, n] : now)
    EXPECT_TRUE(want.count(k)) << example << ": new quantity " << k
                               << " (regenerate the golden file)";
}

TEST(golden, led_bar_graded_holes) {
  check_example("led_bar_graded_holes");
}
TEST(golden, prism_light_pipe_led) {
  check_example("prism_light_pipe_led");
}
TEST(golden, daylight_pipe_elbows) {
  check_example("daylight_pipe_elbows");
}

}  // namespace
