// lightguide optimize, scalar mode (cli/optimize_scalar.h), end to end on a Lambertian LED
// above a square detector, whose efficiency has a closed form (the view factor from a
// differential area to a parallel rectangle): BOBYQA finds the centred position, COBYLA holds
// an efficiency constraint, an interrupted optimisation resumes to the same history, and the
// parameters' errors name their pointers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

constexpr double pi = 3.14159265358979323846;
constexpr double half = 10.0;  // the detector's half side, mm

// View factor from a differential area at height h to the rectangle [0, X] x [0, Y] below it
// (signed by the corner's quadrant), and the efficiency of a Lambertian point at (x, y, h)
// facing a centred square of half side a: four such rectangles.
double corner(double X, double Y, double h) {
  const double s = (X < 0) != (Y < 0) ? -1.0 : 1.0;
  const double A = std::abs(X) / h, B = std::abs(Y) / h, a = std::sqrt(1 + A * A), b = std::sqrt(1 + B * B);
  return s / (2 * pi) * (A / a * std::atan(B / a) + B / b * std::atan(A / b));
}
double efficiency(double x, double y, double h) {
  return corner(half - x, half - y, h) - corner(-half - x, half - y, h) - corner(half - x, -half - y, h) +
         corner(-half - x, -half - y, h);
}

json led_over_square(double x, double y, double h) {
  return {{"name", "LED over a square"},
          {"materials", json::object()},
          {"geometry", json::array()},
          {"sources", {{{"type", "lambertian_disc"}, {"flux_lm", 1}, {"center", {x, y, h}}, {"normal", {0, 0, -1}}, {"radius", 0.1}}}},
          {"detectors", {{{"id", "d"}, {"type", "irradiance_plane"}, {"center", {0, 0, 0}}, {"normal", {0, 0, 1}},
                          {"up", {0, 1, 0}}, {"size", {2 * half, 2 * half}}, {"cells", {4, 4}}}}},
          {"solver", {{"method", "forward"}, {"photons", 20000}, {"seed", 1}}}};
}

fs::path write_spec(const fs::path& dir, const json& j) {
  const fs::path p = dir / "spec.json";
  std::ofstream(p) << j.dump(2);
  return p;
}

// Appended, not "'" + s + "'": GCC 12 warns falsely (-Wrestrict) on that concatenation here.
std::string sh(const fs::path& p) {
  std::string q = "'";
  q += p.string();
  return q += "'";
}
const std::string opts = " --photons 20000 --threads 2 --quiet";

// The best row of history.csv: feasible, at the most photons, best metric.
size_t best_row(const std::vector<std::vector<std::string>>& rows, size_t metric_col, bool maximize) {
  const size_t feasible = rows[0].size() - 1;
  double most = 0;
  for (size_t k = 1; k < rows.size(); ++k) most = std::max(most, std::stod(rows[k][1]));
  size_t best = 0;
  for (size_t k = 1; k < rows.size(); ++k) {
    if (rows[k][feasible] != "true" || std::stod(rows[k][1]) != most) continue;
    const double m = std::stod(rows[k][metric_col]);
    if (best == 0 || (maximize ? m > std::stod(rows[best][metric_col]) : m < std::stod(rows[best][metric_col]))) best = k;
  }
  return best;
}

TEST(optimize_scalar, bobyqa_centres_the_led_over_the_detector) {
  const fs::path d = fresh_dir("optimize_scalar", "centre");
  json j = led_over_square(6, -5, 10);
  j["optimize"] = {{"detector", "d"}, {"maximize", "efficiency"}, {"max_runs", 60},
                   {"parameters", {{{"pointer", "/sources/0/center/0"}, {"min", -6}, {"max", 10}},
                                   {{"pointer", "/sources/0/center/1"}, {"min", -10}, {"max", 6}}}}};
  const fs::path out = d / "out";
  const auto r = run_lightguide("optimize " + sh(write_spec(d, j)) + " -o " + sh(out) + opts);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = csv_lines(out / "history.csv");
  ASSERT_GE(rows.size(), 6u);
  const std::vector<std::string> head = {"run", "photons", "/sources/0/center/0", "/sources/0/center/1", "metric",
                                         "metric_stderr", "efficiency", "efficiency_stderr", "feasible"};
  EXPECT_EQ(rows[0], head);
  EXPECT_EQ(rows[1][2], "6");  // the spec's own value starts
  EXPECT_EQ(rows.back()[1], "160000");  // three doublings of 20,000 photons
  const size_t b = best_row(rows, 4, true);
  ASSERT_GT(b, 0u);
  const double x = std::stod(rows[b][2]), y = std::stod(rows[b][3]), se = std::stod(rows[b][5]);
  // Tolerance: near the centre efficiency = f0 - k r^2 / 2; a point is indistinguishable from
  // the optimum while that drop is within 3 combined standard errors, plus NLopt's final step
  // (xtol 0.01 of the 16 mm ranges, in both axes).
  const double f0 = efficiency(0, 0, 10), k = 2 * (f0 - efficiency(0.5, 0, 10)) / 0.25;
  const double tol = std::sqrt(2 * 3 * std::sqrt(2.0) * se / k) + 0.01 * 16 * std::sqrt(2.0);
  EXPECT_LT(std::hypot(x, y), tol) << "best at (" << x << ", " << y << "), tolerance " << tol;
  EXPECT_NEAR(std::stod(rows[b][4]), f0, 3 * se + 1e-3);  // the disc's 0.1 mm radius: < 1e-3
  // best.json: the best point written in, no optimize block; report with the scatter plots.
  const json best = json::parse(read_text(out / "best.json"));
  EXPECT_FALSE(best.contains("optimize"));
  EXPECT_DOUBLE_EQ(best["sources"][0]["center"][0].get<double>(), x);
  EXPECT_DOUBLE_EQ(best["sources"][0]["center"][1].get<double>(), y);
  const std::string html = read_text(out / "report.html");
  EXPECT_NE(html.find("BOBYQA"), std::string::npos);
  EXPECT_NE(html.find("efficiency against /sources/0/center/1"), std::string::npos);
  // The first and the best run's maps side by side (4 x 4 cells: two heatmaps).
  char caption[64];
  std::snprintf(caption, sizeof caption, "<figcaption>best (run_%03d)</figcaption>", std::stoi(rows[b][0]));
  EXPECT_NE(html.find("<figcaption>initial (run_000)</figcaption>"), std::string::npos);
  EXPECT_NE(html.find(caption), std::string::npos) << caption;
  for (size_t i = 1; i < rows.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "run_%03d", std::stoi(rows[i][0]));
    EXPECT_TRUE(fs::exists(out / name / "summary.json")) << name;
  }
}

// Minimising CV wants the LED high, efficiency >= 0.4 wants it low: the optimum is the
// height where the efficiency is exactly 0.4 (bisection of the closed form).
TEST(optimize_scalar, cobyla_keeps_the_constraint) {
  const fs::path d = fresh_dir("optimize_scalar", "constraint");
  json j = led_over_square(0, 0, 16);
  j["optimize"] = {{"detector", "d"}, {"minimize", "cv"}, {"max_runs", 40},
                   {"constraints", {{"efficiency", {{"min", 0.4}}}}},
                   {"parameters", {{{"pointer", "/sources/0/center/2"}, {"min", 4}, {"max", 20}}}}};
  const fs::path out = d / "out";
  const auto r = run_lightguide("optimize " + sh(write_spec(d, j)) + " -o " + sh(out) + opts);
  ASSERT_EQ(r.code, 0) << r.out;
  double lo = 4, hi = 20;
  for (int i = 0; i < 60; ++i) (efficiency(0, 0, 0.5 * (lo + hi)) > 0.4 ? lo : hi) = 0.5 * (lo + hi);
  const double h_star = lo, slope = (efficiency(0, 0, h_star + 0.01) - efficiency(0, 0, h_star - 0.01)) / 0.02;
  const auto rows = csv_lines(out / "history.csv");
  ASSERT_GE(rows.size(), 3u);
  ASSERT_EQ(rows[0].size(), 8u);  // run, photons, the height, metric and efficiency with errors, feasible
  EXPECT_EQ(rows[1][7], "false");  // the start (16 mm) breaks the constraint
  for (size_t k = 1; k < rows.size(); ++k)  // feasible means efficiency >= 0.4, nothing else
    EXPECT_EQ(rows[k][7] == "true", std::stod(rows[k][5]) >= 0.4) << k;
  const size_t b = best_row(rows, 3, false);
  ASSERT_GT(b, 0u);
  const double h = std::stod(rows[b][2]), se = std::stod(rows[b][6]);
  // Tolerance: 3 standard errors of the efficiency, as height, plus NLopt's final step.
  const double tol = 3 * se / std::abs(slope) + 0.01 * 16;
  EXPECT_NEAR(h, h_star, tol) << "closed form " << h_star;
  EXPECT_GE(std::stod(rows[b][5]), 0.4);
  EXPECT_NE(read_text(out / "report.html").find("COBYLA"), std::string::npos);
  const json best = json::parse(read_text(out / "best.json"));
  EXPECT_DOUBLE_EQ(best["sources"][0]["center"][2].get<double>(), h);
}

TEST(optimize_scalar, an_interrupted_optimisation_resumes_to_the_same_history) {
  const fs::path d = fresh_dir("optimize_scalar", "resume");
  json j = led_over_square(0, 0, 16);
  j["optimize"] = {{"detector", "d"}, {"minimize", "cv"}, {"max_runs", 12},
                   {"constraints", {{"efficiency", {{"min", 0.4}}}}},
                   {"parameters", {{{"pointer", "/sources/0/center/2"}, {"min", 4}, {"max", 20}}}}};
  const fs::path spec = write_spec(d, j);
  ASSERT_EQ(run_lightguide("optimize " + sh(spec) + " -o " + sh(d / "full") + opts).code, 0);
  const fs::path out = d / "part";
  const auto r = test::run_shell("$LG optimize " + sh(spec) + " -o " + sh(out) + opts + " & pid=$!\n" +
                                 "while [ ! -d " + sh(out / "run_003") + " ]; do sleep 0.005; done\n" +
                                 "kill -INT $pid; wait $pid; echo rc=$?");
  ASSERT_NE(r.out.find("rc=130"), std::string::npos) << r.out;
  const auto part = csv_lines(out / "history.csv");
  EXPECT_GE(part.size(), 2u);
  EXPECT_LT(part.size(), csv_lines(d / "full" / "history.csv").size());
  const auto stamp = fs::last_write_time(out / "run_000" / "summary.json");
  // Without --photons: the resumed optimisation goes on with its own (refused otherwise).
  const auto again = run_lightguide("optimize --resume " + sh(out) + " --threads 2 --quiet");
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(fs::last_write_time(out / "run_000" / "summary.json"), stamp);  // replayed, not run again
  // The replayed runs steer NLopt exactly as the first time: the same points and results.
  EXPECT_EQ(read_text(out / "history.csv"), read_text(d / "full" / "history.csv"));
  EXPECT_EQ(read_text(out / "best.json"), read_text(d / "full" / "best.json"));
}

TEST(optimize_scalar, the_parameters_are_checked_with_pointers) {
  const fs::path d = fresh_dir("optimize_scalar", "errors");
  const auto error_of = [&](const std::function<void(json&)>& edit) {
    json j = led_over_square(0, 0, 10);
    j["optimize"] = {{"detector", "d"}, {"maximize", "efficiency"},
                     {"parameters", {{{"pointer", "/sources/0/center/2"}, {"min", 4}, {"max", 20}}}}};
    edit(j);
    const auto r = run_lightguide("optimize " + sh(write_spec(d, j)) + " -o " + sh(d / "out") + opts);
    EXPECT_EQ(r.code, 2) << r.out;
    return r.out;
  };
  const auto param = [](json& j) -> json& { return j["optimize"]["parameters"][0]; };
  const auto has = [](const std::string& out, const std::string& what) {
    EXPECT_NE(out.find(what), std::string::npos) << out;
  };
  has(error_of([&](json& j) { param(j)["pointer"] = "/sources/0/centre/2"; }), "/optimize/parameters/0/pointer: '/sources/0/centre/2' is not in the spec");
  has(error_of([&](json& j) { param(j)["pointer"] = "/sources/0/type"; }), "/optimize/parameters/0/pointer: '/sources/0/type' is string, not a number");
  has(error_of([&](json& j) { param(j)["pointer"] = "sources/0"; }), "/optimize/parameters/0/pointer");
  has(error_of([&](json& j) { param(j)["max"] = 4; }), "/optimize/parameters/0/max: must be > min");
  has(error_of([&](json& j) { param(j)["start"] = 30; }), "/optimize/parameters/0/start");
  has(error_of([&](json& j) { param(j)["min"] = 12; }), "/optimize/parameters/0/pointer: the spec's value 10 lies outside");
  has(error_of([&](json& j) { param(j)["step"] = 1; }), "/optimize/parameters/0/step");
  has(error_of([&](json& j) { j["optimize"]["parameters"] = json::array(); }), "/optimize/parameters");
  has(error_of([&](json& j) { j["optimize"]["parameters"].push_back(param(j)); }), "/optimize/parameters/1/pointer: '/sources/0/center/2' is given twice");
  has(error_of([&](json& j) { j["optimize"]["damping"] = 0.5; }), "/optimize/damping");
  // With parameters, pattern is the combined mode: its geometry is checked like pattern mode's.
  has(error_of([&](json& j) { j["optimize"]["pattern"] = {{"geometry", "bar"}}; }), "/optimize/pattern/geometry: no geometry with id 'bar'");
  // A bound where the spec does not load (a negative radius) is found before any run.
  has(error_of([&](json& j) { param(j) = {{"pointer", "/sources/0/radius"}, {"min", -1}, {"max", 1}}; }),
      "/optimize/parameters/0/min: the spec does not load with /sources/0/radius = -1");
  EXPECT_FALSE(fs::exists(d / "out" / "history.csv"));
}

}  // namespace
}  // namespace lg
