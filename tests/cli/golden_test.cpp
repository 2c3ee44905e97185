// Golden regressions for bundled examples: a small forward run at a fixed photon count and seed
// must reproduce the committed summary numbers (tests/golden/EXAMPLE.csv: ledger fractions,
// per detector efficiency and every uniformity metric, each with its standard error) within
// statistical tolerance, not byte for byte: a change of the physics or the random streams that
// stays within the noise passes, a real regression does not. Two independent runs differ by
// sqrt(se_golden^2 + se_now^2) in standard deviation; the bound is test::z_bound over every
// number of the example (Bonferroni at the suite's false-alarm rate, about 4.9 sigma for a
// dozen numbers). An undefined metric (null) must stay undefined. A ledger channel that no
// photon reached is not reported: missing on either side it counts as 0 +- 0.
// Every compared number must be informative: no 0 +- 0 (a structurally dark cell in the ROI
// makes a min-based metric 0 with no error: an equality test that says nothing about
// uniformity), and a bound z sqrt(2) stderr below 0.1 and, for a uniformity metric, below
// its value (a bound spanning most of 0..1 catches nothing). Detectors whose grid holds unlit cells (a round
// pipe's exit on a square grid) are judged over a lit uniformity_roi_mm (a spec variant written
// by the test); numbers still uninformative at this photon count (the daylight floor's
// min-based metrics: 14 photons a cell) are listed in the golden file as "# not compared".
// ledger:terminated = 0 (no photon reaches the bounce cap) is an exact invariant.
// Regenerate after an intended change: LIGHTGUIDE_UPDATE_GOLDEN=1 ./cli_tests
// --gtest_filter='golden*'
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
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

// Lit regions of interest (detector frame, mm) for detectors whose grid reaches past the light:
// squares inscribed in the pipes' circles (daylight pipe radius 150 mm on 20 mm cells, prism
// pipe radius 50 mm on 10 mm cells), so every ROI cell lies wholly inside the pipe.
const std::map<std::string, std::map<std::string, std::array<double, 4>>> lit_roi = {
    {"daylight_pipe_elbows", {{"pipe_exit", {-100, -100, 100, 100}}}},
    {"prism_light_pipe_led", {{"far_end", {-35, -35, 35, 35}}}},
};

// A number is worth comparing when the bound a comparison of two runs like this one uses,
// z sqrt(2) stderr, is below 0.1 (a tenth of the 0..1 range of a fraction or a uniformity
// metric) and, for a uniformity metric, below its value (the bound excludes 0).
bool informative(const std::string& key, const number& n, double z) {
  const double half_width = z * std::sqrt(2.0) * n.stderr_;
  const bool metric = key.rfind("ledger:", 0) != 0 && key.find(":efficiency") == std::string::npos;
  return half_width < 0.1 && (!metric || half_width < std::abs(n.value));
}
bool zero_with_no_error(const number& n) { return n.value == 0.0 && n.stderr_ == 0.0; }
const std::string exact_zero = "ledger:terminated";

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
  json spec = json::parse(std::ifstream(fs::path(LIGHTGUIDE_EXAMPLES) / (example + ".json")));
  if (lit_roi.count(example))
    for (auto& d : spec["detectors"])
      if (lit_roi.at(example).count(d["id"].get<std::string>())) {
        const auto& b = lit_roi.at(example).at(d["id"].get<std::string>());
        d["uniformity_roi_mm"] = {b[0], b[1], b[2], b[3]};
      }
  std::ofstream(dir / (example + ".json")) << spec.dump(2);
  const auto r = lg::test::run_lightguide(
      "run " + (dir / (example + ".json")).string() + " -o " + (dir / "out").string() +
      " --quiet --photons " + std::to_string(photons) + " --seed " + std::to_string(seed));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "out" / "summary.json");
  const auto now = summary_numbers(json::parse(in));
  const fs::path golden = fs::path(LIGHTGUIDE_GOLDEN) / (example + ".csv");

  // Only "1" rewrites: an inherited LIGHTGUIDE_UPDATE_GOLDEN=0 (or any other value) must never
  // turn the comparison into a silent rewrite.
  const char* update = std::getenv("LIGHTGUIDE_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    const auto text = [](double x) {
      return std::isnan(x) ? std::string() : (std::ostringstream() << std::setprecision(10) << x).str();
    };
    std::ostringstream o, skipped;
    o << "# lightguide golden summary of examples/" << example << ".json at --photons " << photons
      << " --seed " << seed << " (tests/cli/golden_test.cpp; empty value = undefined metric)\n";
    const double z = lg::test::z_bound(int(now.size()));
    for (const auto& [k, v] : now)
      if (k != exact_zero && !std::isnan(v.value) && (zero_with_no_error(v) || !informative(k, v, z)))
        skipped << "# not compared: " << k << " (" << text(v.value) << " +- " << text(v.stderr_)
                << ": uninformative at this photon count)\n";
    o << skipped.str() << "quantity,value,stderr\n";
    for (const auto& [k, v] : now)
      if (skipped.str().find("# not compared: " + k + " (") == std::string::npos)
        o << k << ',' << text(v.value) << ',' << text(v.stderr_) << '\n';
    std::ofstream(golden) << o.str();
    GTEST_SKIP() << "wrote " << golden;
  }

  std::ifstream g(golden);
  ASSERT_TRUE(g) << golden << " missing (LIGHTGUIDE_UPDATE_GOLDEN=1 writes it)";
  std::map<std::string, number> want;
  std::set<std::string> not_compared;
  for (std::string line; std::getline(g, line);) {
    const std::string tag = "# not compared: ";
    if (line.rfind(tag, 0) == 0) {
      not_compared.insert(line.substr(tag.size(), line.find(" (") - tag.size()));
      continue;
    }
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
    if (!want.count(k) && !not_compared.count(k) && k.rfind("ledger:", 0) == 0) want[k] = {0.0, 0.0};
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
    if (k == exact_zero && zero_with_no_error(w)) {
      EXPECT_EQ(n.value, 0.0) << example << ": photons reached the bounce cap (an exact invariant)";
      continue;
    }
    // The golden numbers themselves: a ledger channel no photon reached may be 0 +- 0 (it
    // stays at most a few photons, see above); anything else must be informative.
    if (k.rfind("ledger:", 0) != 0 || !zero_with_no_error(w)) {
      EXPECT_FALSE(zero_with_no_error(w)) << example << ": golden " << k << " is 0 +- 0";
      EXPECT_TRUE(informative(k, w, z)) << example << ": golden " << k << " = " << w.value << " +- "
                                     << w.stderr_ << " is too uncertain to catch anything";
    }
    const double sigma = std::sqrt(w.stderr_ * w.stderr_ + n.stderr_ * n.stderr_);
    EXPECT_LE(std::abs(n.value - w.value), z * sigma)
        << example << ": " << k << " golden " << w.value << " +- " << w.stderr_ << ", now "
        << n.value << " +- " << n.stderr_ << " (bound " << z << " sigma)";
  }
  for (const auto& [k, n] : now)
    EXPECT_TRUE(want.count(k) || not_compared.count(k))
        << example << ": new quantity " << k << " (regenerate the golden file)";
  // The uninformative numbers stay reported (they are skipped, not lost).
  for (const std::string& k : not_compared)
    EXPECT_TRUE(now.count(k)) << example << ": " << k << " is no longer reported";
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
