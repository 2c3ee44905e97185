// lightguide optimize (pattern mode): the update step (cli/pattern_update.h), and the command
// end to end on the bundled LED bar at few photons: convergence judged by the reported errors,
// the outputs, best.json runs as is, the block's errors, interrupt and resume.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli/pattern_update.h"
#include "tests/cli/cli_run.h"

namespace lg {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::csv_lines;
using test::fresh_dir;
using test::read_text;
using test::run_lightguide;

// ---- the update step --------------------------------------------------------------------

zone_reading reading(std::vector<double> v, std::vector<double> se, std::vector<bool> judged = {}) {
  if (judged.empty()) judged.assign(v.size(), true);
  return {v, se, judged};
}

TEST(optimize_step, a_bright_zone_loses_density_a_dim_one_gains_damped) {
  const pattern_step s = update_zones({1, 1, 1, 1}, reading({2, 1, 1, 0.5}, {0.01, 0.01, 0.01, 0.01}), 0.5, 2.0);
  EXPECT_EQ(s.changed, 4);  // the mean reading is 1.125: every zone is off it
  // Before normalising: d_i = (mean / v_i)^0.5.
  std::vector<double> raw;
  for (double v : {2.0, 1.0, 1.0, 0.5}) raw.push_back(std::sqrt(1.125 / v));
  const std::vector<double> want = normalised(raw);
  for (size_t i = 0; i < 4; ++i) EXPECT_NEAR(s.density[i], want[i], 1e-12) << i;
  double sum = 0;
  for (double d : s.density) sum += d;
  EXPECT_NEAR(sum, 4.0, 1e-12);
}

TEST(optimize_step, changes_within_the_noise_are_not_made) {
  // Zone 0 is 4 % high with a 3 % error: within 2 sigma, kept; zone 1 is 20 % low, 1 % error.
  const pattern_step s = update_zones({1, 1, 1}, reading({1.04, 0.8, 1.16}, {0.0312, 0.008, 0.001}), 0.6, 2.0);
  EXPECT_EQ(s.changed, 2);
  EXPECT_LT(s.density[0] / s.density[1], 1.0);  // zone 1 gained against the unchanged zone 0
  const pattern_step still = update_zones({1, 2}, reading({1.0, 1.02}, {0.02, 0.02}), 0.6, 2.0);
  EXPECT_EQ(still.changed, 0);
  EXPECT_NEAR(still.density[1] / still.density[0], 2.0, 1e-12);
}

TEST(optimize_step, zones_outside_the_region_follow_their_nearest_judged_zone) {
  const pattern_step s =
      update_zones({1, 1, 1, 1}, reading({0, 2, 1, 0}, {0, 0.01, 0.01, 0}, {false, true, true, false}), 1.0, 2.0);
  EXPECT_NEAR(s.density[0], s.density[1], 1e-12);
  EXPECT_NEAR(s.density[3], s.density[2], 1e-12);
  EXPECT_NEAR(s.density[2] / s.density[1], 2.0, 1e-12);
}

TEST(optimize_step, zone_readings_and_targets) {
  // Cells at 5, 15, ..., 95 over [0, 100] in 2 zones, region [10, 100]: zone 0 holds 15..45.
  std::vector<profile_point> p;
  for (int i = 0; i < 10; ++i) p.push_back({5.0 + 10 * i, i < 5 ? 2.0 : 1.0, 0.1});
  const zone_reading r = read_zones(p, 0, 100, 2, {10, 100}, {});
  EXPECT_DOUBLE_EQ(r.value[0], 2.0);
  EXPECT_DOUBLE_EQ(r.value[1], 1.0);
  EXPECT_NEAR(r.stderr_[0], 0.1 / 2, 1e-12);  // 4 cells
  // A target falling 2:1 makes this profile exactly on target.
  const std::vector<std::pair<double, double>> t = {{0, 2}, {49.9, 2}, {50.1, 1}, {100, 1}};
  const zone_reading rt = read_zones(p, 0, 100, 2, {0, 100}, t);
  EXPECT_NEAR(rt.value[0], rt.value[1], 1e-12);
  EXPECT_NEAR(profile_deviation(p, {0, 100}, t).first, 0.0, 1e-12);
  EXPECT_NEAR(profile_deviation(p, {0, 100}, {}).first, 1.0 / 3.0, 1e-12);  // values 2 and 1
  EXPECT_NEAR(target_at(t, 75), 1.0, 1e-12);
  // Initial densities of the other distributions, mean 1.
  const std::vector<double> lin = initial_zone_density("linear", 3, {}, 2);
  EXPECT_NEAR(lin[1] / lin[0], 2.5 / 1.5, 1e-12);
  const std::vector<double> zz = initial_zone_density("zones", 1, {1, 3}, 2);
  EXPECT_NEAR(zz[1] / zz[0], 3.0, 1e-9);
}

// Printed dots take the same zones description as holes: the pattern goes where the feature is.
TEST(optimize_step, the_pattern_is_written_into_the_chosen_feature) {
  const json holes = {{"id", "bar"}, {"holes", {{"count", 60}}}};
  const json dots = {{"id", "panel"}, {"dots", {{"count", 400}}}};
  const json both = {{"id", "mixed"}, {"holes", {{"count", 6}}}, {"dots", {{"count", 400}}}};
  EXPECT_EQ(pattern_feature(holes, ""), "holes");
  EXPECT_EQ(pattern_feature(dots, ""), "dots");
  EXPECT_EQ(pattern_feature(both, ""), "holes");
  EXPECT_EQ(pattern_feature(both, "dots"), "dots");
  EXPECT_THROW(pattern_feature(holes, "dots"), std::invalid_argument);
  EXPECT_THROW(pattern_feature(dots, "holes"), std::invalid_argument);
  EXPECT_THROW(pattern_feature(both, "bumps"), std::invalid_argument);
  EXPECT_THROW(pattern_feature(json{{"id", "plain"}}, ""), std::invalid_argument);
  json spec = {{"geometry", {json{{"id", "rod"}}, both}}};
  spec["geometry"][1]["dots"]["distribution"] = "linear";
  spec["geometry"][1]["dots"]["density_ratio"] = 3;
  write_zone_pattern(spec, 1, "dots", {0.5, 1.5}, 5, 295);
  const json& d = spec.at(json::json_pointer("/geometry/1/dots"));
  EXPECT_EQ(d.at("distribution"), "zones");
  EXPECT_EQ(d.at("zone_density"), json({0.5, 1.5}));
  EXPECT_EQ(d.at("start"), 5.0);
  EXPECT_EQ(d.at("end"), 295.0);
  EXPECT_FALSE(d.contains("density_ratio"));  // zones do not take it
  EXPECT_EQ(d.at("count"), 400);
  EXPECT_EQ(spec["geometry"][1]["holes"], json({{"count", 6}}));  // the holes are left alone
  EXPECT_EQ(spec["geometry"][0], json({{"id", "rod"}}));
}

// ---- the command ------------------------------------------------------------------------

json example() {
  std::ifstream in(std::string(LIGHTGUIDE_EXAMPLES) + "/led_bar_optimize.json");
  return json::parse(in);
}

fs::path write_spec(const fs::path& dir, const json& j) {
  const fs::path p = dir / "spec.json";
  std::ofstream(p) << j.dump(2);
  return p;
}

std::string sh(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(optimize_command, the_led_bar_converges_and_its_outputs_hold_together) {
  const fs::path d = fresh_dir("optimize", "converges");
  json j = example();
  j["optimize"]["max_runs"] = 8;
  const fs::path spec = write_spec(d, j);
  const fs::path out = d / "out";
  const auto r = run_lightguide("optimize " + sh(spec) + " -o " + sh(out) + " --photons 60000 --threads 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = csv_lines(out / "history.csv");
  ASSERT_GE(rows.size(), 4u);
  const std::vector<std::string> head = rows[0];
  ASSERT_EQ(head.size(), 1u + 10u + 5u);
  EXPECT_EQ(head[0], "run");
  EXPECT_EQ(head[1], "zone_0");
  EXPECT_EQ(head[11], "metric");
  EXPECT_EQ(head[15], "feasible");
  // Run 0 is the uniform pattern: CV about 0.45; the best feasible run at least halves it,
  // beyond 3 combined standard errors.
  const double cv0 = std::stod(rows[1][11]), se0 = std::stod(rows[1][12]);
  EXPECT_GT(cv0, 0.3);
  size_t best = 0;
  for (size_t k = 1; k < rows.size(); ++k) {
    EXPECT_TRUE(fs::exists(out / ("run_00" + rows[k][0]) / "summary.json")) << rows[k][0];
    if (rows[k][15] == "true" && (best == 0 || std::stod(rows[k][11]) < std::stod(rows[best][11]))) best = k;
  }
  ASSERT_GT(best, 0u);
  const double cvb = std::stod(rows[best][11]), seb = std::stod(rows[best][12]);
  EXPECT_LT(cvb + 3 * std::hypot(seb, se0 / 2), cv0 / 2) << "best " << cvb << " vs " << cv0;
  EXPECT_GE(std::stod(rows[best][13]), 0.30);
  // best.json: no optimize block, the best row's densities, and it runs as is; with another
  // seed it confirms the CV within errors.
  const json b = json::parse(read_text(out / "best.json"));
  EXPECT_FALSE(b.contains("optimize"));
  const json& h = b["geometry"][0]["holes"];
  EXPECT_EQ(h["distribution"], "zones");
  ASSERT_EQ(h["zone_density"].size(), 10u);
  for (size_t i = 0; i < 10; ++i)
    EXPECT_NEAR(h["zone_density"][i].get<double>(), std::stod(rows[best][1 + i]), 1e-8);
  const auto again = run_lightguide("run " + sh(out / "best.json") + " -o " + sh(d / "again") +
                                    " --photons 60000 --seed 99 --threads 2 --quiet");
  ASSERT_EQ(again.code, 0) << again.out;
  const json s = json::parse(read_text(d / "again" / "summary.json"));
  const json& cv = s["detectors"]["front"]["uniformity"]["cv"];
  EXPECT_LT(std::abs(cv["value"].get<double>() - cvb), 4 * std::hypot(cv["stderr"].get<double>(), seb));
  const std::string html = read_text(out / "report.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("initial vs best"), std::string::npos);
  // The initial and best detector maps side by side, captions naming the runs.
  EXPECT_NE(html.find("<figcaption>initial (run_000)</figcaption>"), std::string::npos);
  EXPECT_NE(html.find("<figcaption>best (run_00" + rows[best][0] + ")</figcaption>"), std::string::npos);
}

TEST(optimize_command, resume_continues_as_an_uninterrupted_optimisation_would) {
  const fs::path d = fresh_dir("optimize", "resume");
  json j = example();
  j["optimize"]["max_runs"] = 4;
  j["optimize"]["noise_sigmas"] = 0;  // never converge early: four runs either way
  const fs::path spec = write_spec(d, j);
  const std::string opts = " --photons 20000 --threads 2 --quiet";
  ASSERT_EQ(run_lightguide("optimize " + sh(spec) + " -o " + sh(d / "full") + opts).code, 0);
  // Interrupted once two runs are done, then --resume adds the others (without --photons:
  // it goes on with the photons it started with).
  const fs::path part = d / "part";
  const auto cut = test::run_shell("$LG optimize " + sh(spec) + " -o " + sh(part) + opts + " & pid=$!\n" +
                                   "while [ ! -d " + sh(part / "run_002") + " ]; do sleep 0.005; done\n" +
                                   "kill -INT $pid; wait $pid; echo rc=$?");
  ASSERT_NE(cut.out.find("rc=130"), std::string::npos) << cut.out;
  EXPECT_LT(csv_lines(part / "history.csv").size(), 5u);
  const auto r = run_lightguide("optimize --resume " + sh(part) + " --threads 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  // Common random numbers: the same seed every run, so the histories agree exactly.
  EXPECT_EQ(read_text(d / "part" / "history.csv"), read_text(d / "full" / "history.csv"));
}

TEST(optimize_command, an_interrupt_keeps_the_finished_runs_and_exits_130) {
  const fs::path d = fresh_dir("optimize", "interrupt");
  json j = example();
  j["optimize"]["max_runs"] = 40;
  j["optimize"]["noise_sigmas"] = 0;
  const fs::path spec = write_spec(d, j);
  const fs::path out = d / "out";
  const auto r = test::run_shell("$LG optimize " + sh(spec) + " -o " + sh(out) +
                                 " --photons 100000 --threads 2 --quiet & pid=$!\n"
                                 "while [ ! -d " + sh(out / "run_002") + " ]; do sleep 0.02; done\n"
                                 "kill -INT $pid; wait $pid; echo rc=$?");
  EXPECT_NE(r.out.find("rc=130"), std::string::npos) << r.out;
  const auto rows = csv_lines(out / "history.csv");
  EXPECT_GE(rows.size(), 3u);   // runs 0 and 1 at least
  EXPECT_LT(rows.size(), 41u);  // stopped early
  EXPECT_TRUE(fs::exists(out / "best.json"));
  for (size_t k = 1; k < rows.size(); ++k)
    EXPECT_TRUE(fs::exists(out / ("run_00" + rows[k][0]) / "summary.json")) << rows[k][0];
}

TEST(optimize_command, the_block_is_checked_with_pointers) {
  const fs::path d = fresh_dir("optimize", "errors");
  const auto error_of = [&](const std::function<void(json&)>& edit) {
    json j = example();
    edit(j);
    const fs::path spec = write_spec(d, j);
    const auto r = run_lightguide("optimize " + sh(spec) + " -o " + sh(d / "out") + " --quiet");
    EXPECT_EQ(r.code, 2) << r.out;
    return r.out;
  };
  EXPECT_NE(error_of([](json& j) { j["optimize"]["minimise"] = "cv"; }).find("/optimize/minimise"), std::string::npos);
  EXPECT_NE(error_of([](json& j) { j["optimize"]["detector"] = "back"; }).find("/optimize/detector"), std::string::npos);
  EXPECT_NE(error_of([](json& j) { j["optimize"]["pattern"]["zones"] = 1; }).find("/optimize/pattern/zones"), std::string::npos);
  EXPECT_NE(error_of([](json& j) { j["optimize"]["pattern"]["geometry"] = "rod"; }).find("/optimize/pattern/geometry"), std::string::npos);
  EXPECT_NE(error_of([](json& j) { j["optimize"]["minimize"] = "evenness"; }).find("/optimize/minimize"), std::string::npos);
  EXPECT_NE(error_of([](json& j) { j["optimize"]["constraints"]["efficiency"] = {{"least", 0.3}}; })
                .find("/optimize/constraints/efficiency/least"), std::string::npos);
  EXPECT_NE(error_of([](json& j) { j.erase("optimize"); }).find("/optimize"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "out" / "history.csv"));
}

}  // namespace
}  // namespace lg

namespace lg {
namespace {

// The "the same for a printed-dot panel": a panel whose dots start uniform (CV about
// 0.23) reaches CV <= 0.10 at efficiency >= 0.30, and best.json run with another seed and more
// photons confirms it within its error.
TEST(optimize_command, a_printed_dot_panel_levels_out_and_best_json_confirms_it) {
  const fs::path d = test::fresh_dir("optimize", "dots");
  std::ifstream in(std::string(LIGHTGUIDE_EXAMPLES) + "/led_panel_dots_optimize.json");
  json j = json::parse(in);
  j["optimize"]["max_runs"] = 8;
  const fs::path spec = d / "spec.json", out = d / "out";
  std::ofstream(spec) << j.dump(2);
  const auto r = test::run_lightguide("optimize '" + spec.string() + "' -o '" + out.string() +
                                      "' --photons 60000 --threads 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = test::csv_lines(out / "history.csv");
  ASSERT_GE(rows.size(), 3u);
  EXPECT_GT(std::stod(rows[1][11]), 0.18) << "run 0, the uniform dots, is uneven";
  const json best = json::parse(test::read_text(out / "best.json"));
  EXPECT_EQ(best["geometry"][0]["dots"]["distribution"], "zones");
  EXPECT_FALSE(best.contains("optimize"));
  std::ofstream(d / "best.json") << best.dump(2);
  const auto again = test::run_lightguide("run '" + (d / "best.json").string() + "' -o '" +
                                          (d / "again").string() + "' --seed 99 --photons 200000 -q");
  ASSERT_EQ(again.code, 0) << again.out;
  const json s = json::parse(test::read_text(d / "again" / "summary.json"))["detectors"]["front"];
  const double cv = s["uniformity"]["cv"]["value"], cv_se = s["uniformity"]["cv"]["stderr"];
  EXPECT_LE(cv, 0.10 - 3.0 * cv_se) << "cv " << cv << " +- " << cv_se;
  EXPECT_GE(s["efficiency"].get<double>(), 0.30);
}

}  // namespace
}  // namespace lg
