// lightguide optimize, combined mode (cli/optimize_combined.h): the LED bar's hole pattern and
// hole diameter together. Point 0 is the pattern-only optimisation at the start diameter (the
// same runs), the result is feasible and at least as good, resume replays to the same
// history, and report.html shows the initial and best maps.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_run.h"

namespace lg {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::csv_lines;
using test::fresh_dir;
using test::read_text;
using test::run_lightguide;

json combined_bar(int max_runs) {
  std::ifstream in(std::string(LIGHTGUIDE_EXAMPLES) + "/led_bar_optimize.json");
  json j = json::parse(in);
  j["optimize"]["parameters"] = {{{"pointer", "/geometry/0/holes/diameter"}, {"min", 1.5}, {"max", 2.5}}};
  j["optimize"]["pattern"]["runs_per_point"] = 3;
  j["optimize"]["photon_doublings"] = 0;
  j["optimize"]["xtol"] = 0.05;
  j["optimize"]["max_runs"] = max_runs;
  return j;
}

fs::path write_spec(const fs::path& dir, const std::string& name, const json& j) {
  const fs::path p = dir / name;
  std::ofstream(p) << j.dump(2);
  return p;
}

std::string sh(const fs::path& p) {
  std::string q = "'";
  q += p.string();
  return q += "'";
}
const std::string opts = " --photons 20000 --threads 2 --quiet";

size_t count_of(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t k = s.find(what); k != std::string::npos; k = s.find(what, k + 1)) ++n;
  return n;
}

TEST(optimize_combined, the_diameter_and_pattern_together_beat_the_pattern_alone) {
  const fs::path d = fresh_dir("optimize_combined", "bar");
  const fs::path out = d / "out";
  const auto r = run_lightguide("optimize " + sh(write_spec(d, "spec.json", combined_bar(9))) + " -o " + sh(out) + opts);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = csv_lines(out / "history.csv");
  ASSERT_EQ(rows.size(), 10u);
  const std::vector<std::string>& h = rows[0];
  ASSERT_EQ(h.size(), 3u + 10u + 5u + 2u);
  EXPECT_EQ(h[1], "photons");
  EXPECT_EQ(h[2], "/geometry/0/holes/diameter");
  EXPECT_EQ(h[3], "zone_0");
  EXPECT_EQ(h[13], "metric");
  EXPECT_EQ(h[17], "feasible");
  EXPECT_EQ(h[18], "point");
  EXPECT_EQ(h[19], "step");
  // Point 0 is the pattern alone at the start diameter: the same runs as pattern mode.
  json alone = combined_bar(3);
  alone["optimize"].erase("parameters");
  alone["optimize"].erase("photon_doublings");
  alone["optimize"].erase("xtol");
  alone["optimize"]["pattern"].erase("runs_per_point");
  ASSERT_EQ(run_lightguide("optimize " + sh(write_spec(d, "alone.json", alone)) + " -o " + sh(d / "alone") + opts).code, 0);
  const auto pat = csv_lines(d / "alone" / "history.csv");
  ASSERT_EQ(pat.size(), 4u);
  double alone_best = INFINITY, alone_se = 0;
  for (size_t k = 1; k < 4; ++k) {
    EXPECT_EQ(rows[k][18], "0");
    EXPECT_EQ(rows[k][2], "2");
    for (size_t c = 0; c < 15; ++c) EXPECT_EQ(rows[k][3 + c], pat[k][1 + c]) << "run " << k << " column " << c;
    if (pat[k][15] == "true" && std::stod(pat[k][11]) < alone_best) alone_best = std::stod(pat[k][11]), alone_se = std::stod(pat[k][12]);
  }
  // The best is feasible, at least as good as the pattern alone, and other diameters were tried.
  size_t best = 0;
  bool moved = false;
  for (size_t k = 1; k < rows.size(); ++k) {
    moved = moved || rows[k][2] != "2";
    if (rows[k][17] == "true" && (best == 0 || std::stod(rows[k][13]) < std::stod(rows[best][13]))) best = k;
  }
  EXPECT_TRUE(moved);
  ASSERT_GT(best, 0u);
  EXPECT_LE(std::stod(rows[best][13]), alone_best + 2 * std::hypot(alone_se, std::stod(rows[best][14])));
  EXPECT_GE(std::stod(rows[best][15]), 0.30);
  // best.json: that run's diameter and pattern, no optimize block.
  const json b = json::parse(read_text(out / "best.json"));
  EXPECT_FALSE(b.contains("optimize"));
  EXPECT_NEAR(b["geometry"][0]["holes"]["diameter"].get<double>(), std::stod(rows[best][2]), 1e-12);
  EXPECT_NEAR(b["geometry"][0]["holes"]["zone_density"][0].get<double>(), std::stod(rows[best][3]), 1e-12);
  // report.html: the initial and the best maps side by side, captions naming the runs.
  const std::string html = read_text(out / "report.html");
  EXPECT_NE(html.find("<figcaption>initial (run_000)</figcaption>"), std::string::npos);
  char caption[64];
  std::snprintf(caption, sizeof caption, "<figcaption>best (run_%03d)</figcaption>", std::stoi(rows[best][0]));
  EXPECT_NE(html.find(caption), std::string::npos) << caption;
  EXPECT_EQ(count_of(html, "<figure class=\"heatmap\""), 2u);
  EXPECT_NE(html.find("initial vs best"), std::string::npos);
}

TEST(optimize_combined, resume_reproduces_the_history_byte_for_byte) {
  const fs::path d = fresh_dir("optimize_combined", "resume");
  const fs::path spec = write_spec(d, "spec.json", combined_bar(7));
  ASSERT_EQ(run_lightguide("optimize " + sh(spec) + " -o " + sh(d / "full") + opts).code, 0);
  // Interrupted inside point 1 (optimize.json is checksummed: no editing it to extend a run).
  const fs::path out = d / "part";
  const auto cut = test::run_shell("$LG optimize " + sh(spec) + " -o " + sh(out) + opts + " & pid=$!\n" +
                                   "while [ ! -d " + sh(out / "run_004") + " ]; do sleep 0.005; done\n" +
                                   "kill -INT $pid; wait $pid; echo rc=$?");
  ASSERT_NE(cut.out.find("rc=130"), std::string::npos) << cut.out;
  EXPECT_LT(csv_lines(out / "history.csv").size(), csv_lines(d / "full" / "history.csv").size());
  const auto r = run_lightguide("optimize --resume " + sh(out) + " --threads 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_text(d / "part" / "history.csv"), read_text(d / "full" / "history.csv"));
}

}  // namespace
}  // namespace lg
