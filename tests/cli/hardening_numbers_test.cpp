// Issue 11, items 2, 9 and 15: statistics that cannot be computed are written as undefined
// (null with a reason), never crash a run; detector ids are portable file names that never
// collide on disk; spec values stay within what the arithmetic carries.
#include <gtest/gtest.h>

#include <cctype>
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

using lg::test::read_text;

// Every null in summary.json (outside the echoed spec) must have KEY_reason beside it.
void expect_nulls_explained(const json& j, const std::string& where) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "resolved_spec") continue;
      if (it.value().is_null())
        EXPECT_TRUE(j.contains(it.key() + "_reason") && j[it.key() + "_reason"].is_string())
            << where << "/" << it.key() << " is null without a reason";
      expect_nulls_explained(it.value(), where + "/" + it.key());
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) {
      EXPECT_FALSE(j[i].is_null()) << where << "/" << i << " is null";
      expect_nulls_explained(j[i], where + "/" + std::to_string(i));
    }
  }
}

// "nan" or "inf" as a word (not inside e.g. "information").
bool has_non_finite_word(const std::string& text) {
  std::string low(text);
  for (char& c : low) c = char(std::tolower(static_cast<unsigned char>(c)));
  for (const std::string w : {"nan", "inf"}) {
    for (size_t p = low.find(w); p != std::string::npos; p = low.find(w, p + 1)) {
      const bool start = p == 0 || !std::isalpha(static_cast<unsigned char>(low[p - 1]));
      const size_t e = p + w.size();
      const bool end = e >= low.size() || !std::isalpha(static_cast<unsigned char>(low[e])) ||
                       low.compare(p, 8, "infinity") == 0;
      if (start && end) return true;
    }
  }
  return false;
}

// A complete, fully defined results folder (or undefined values said to be so).
void expect_complete_results(const fs::path& out, const lg::test::command_result& r) {
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"summary.json", "report.html", "timing.json"})
    ASSERT_TRUE(fs::exists(out / f)) << out / f << "\n" << r.out;
  const json s = read_json(out / "summary.json");
  EXPECT_TRUE(s["complete"].get<bool>());
  expect_nulls_explained(s, "");
  EXPECT_FALSE(has_non_finite_word(r.out)) << r.out;
  const std::string html = read_text(out / "report.html");
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_FALSE(has_non_finite_word(html.substr(0, html.find("<h2>Resolved spec"))));
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().extension() == ".csv")
      EXPECT_FALSE(has_non_finite_word(read_text(e.path()))) << e.path();
}

// A point source over a finely divided floor: a few thousand photons leave most cells dark.
json sparse_spec(const std::string& method) {
  json j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json");
  j["detectors"][0]["cells"] = {100, 100};
  j["solver"] = {{"method", method}};
  if (method == "path") j["solver"]["passes"] = 2;
  return j;
}

TEST(hardening_numbers, tiny_photon_counts_give_complete_results_with_undefined_values_explained) {
  const fs::path dir = lg::test::fresh_dir("hardening", "tiny");
  struct run_case { std::string method, photons; int seed; };
  // forward 2000 at seed 1: nine_point is 0 but undefined in every half sample (the case
  // that crashed the report); sppm 2000: nine_point 0 / 0.
  const run_case cases[] = {{"forward", "2000", 1}, {"forward", "2000", 2}, {"forward", "16", 4},
                            {"sppm", "2000", 1},    {"sppm", "64", 2},      {"auto", "500", 1},
                            {"path", "", 1}};
  for (const run_case& c : cases) {
    SCOPED_TRACE(c.method + " " + c.photons + " seed " + std::to_string(c.seed));
    const std::string name = c.method + c.photons + "_" + std::to_string(c.seed);
    std::ofstream(dir / (name + ".json")) << sparse_spec(c.method).dump(2);
    const fs::path out = dir / name;
    const auto r = lg::test::run_lightguide(
        "run " + (dir / (name + ".json")).string() + " -o " + out.string() +
        (c.photons.empty() ? "" : " --photons " + c.photons) + " --seed " + std::to_string(c.seed));
    expect_complete_results(out, r);
  }
}

TEST(hardening_numbers, undefined_uniformity_says_why) {
  // 16 photons over 10,000 cells: the nine sample points are all dark, 0 / 0.
  const fs::path dir = lg::test::fresh_dir("hardening", "why");
  std::ofstream(dir / "s.json") << sparse_spec("forward").dump(2);
  const auto r = lg::test::run_lightguide("run " + (dir / "s.json").string() + " -o " +
                                          (dir / "out").string() + " --photons 16 -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const json u = read_json(dir / "out" / "summary.json")["detectors"]["floor"]["uniformity"];
  int undefined = 0;
  for (const auto& [name, m] : u.items()) {
    if (!m.is_object()) continue;
    if (m["value"].is_null()) {
      ++undefined;
      EXPECT_NE(m.value("value_reason", "").find("no light"), std::string::npos) << name << m;
    }
  }
  EXPECT_GT(undefined, 0) << u;  // the nine sample points are dark: 0 / 0
}

// --- item 9: ids are file names ---------------------------------------------------------

json two_detectors(const std::string& a, const std::string& b) {
  json j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json");
  json d = j["detectors"][0];
  j["detectors"] = json::array();
  d["id"] = a;
  j["detectors"].push_back(d);
  d["id"] = b;
  d["center"] = {0, 0, 1};
  d["absorbing"] = false;
  j["detectors"].push_back(d);
  j["solver"] = {{"method", "forward"}, {"photons", 1000}};
  return j;
}

lg::test::command_result validate(const fs::path& dir, const std::string& name, const json& j) {
  std::ofstream(dir / name) << j.dump(2);
  return lg::test::run_lightguide("validate " + (dir / name).string());
}

TEST(hardening_numbers, colliding_or_unportable_detector_ids_exit_2_naming_the_second) {
  const fs::path dir = lg::test::fresh_dir("hardening", "ids");
  struct bad { std::string a, b, message; };
  const bad cases[] = {
      {"X", "X_profile", "/detectors/1/id: 'X_profile' would write X_profile.csv"},
      {"exit", "EXIT", "/detectors/1/id: 'EXIT' would write EXIT.csv"},
      {"Exit_profile", "exit", "/detectors/1/id: 'exit' would write exit_profile.csv"},
      {"a_grid", "A", "/detectors/1/id: 'A' would write A_grid.csv, a file detector 'a_grid' writes too"},
      {"a", std::string("b\x01", 2), "/detectors/1/id: may hold only A-Z a-z 0-9 . _ -"},
      {"a", std::string("b\0c", 3), "/detectors/1/id: may hold only"},
      {"a", std::string(300, 'x'), "/detectors/1/id: must have 1 to 100 characters"},
      {"a", ".hidden", "/detectors/1/id: must not start with '.' or '-'"},
      {"a", "-rf", "/detectors/1/id: must not start with '.' or '-'"},
      {"a", "caf\xc3\xa9", "/detectors/1/id: may hold only"},
  };
  int k = 0;
  for (const bad& c : cases) {
    SCOPED_TRACE(c.b);
    const std::string name = "bad" + std::to_string(k++) + ".json";
    const auto r = validate(dir, name, two_detectors(c.a, c.b));
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find((dir / name).string() + ": " + c.message), std::string::npos) << r.out;
  }
  // A camera's files collide too (eye.png, eye.csv), whatever the letter case.
  json j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / "pmma_rod_viewer.json");
  json cam = j["detectors"][0];
  ASSERT_EQ(cam["id"], "eye");
  cam["id"] = "EYE";
  j["detectors"].push_back(cam);
  auto r = validate(dir, "cameras.json", j);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/detectors/1/id: 'EYE' would write EYE.csv, a file camera 'eye' writes too"),
            std::string::npos) << r.out;

  // Portable ids that write distinct files pass, and run: each writes its own files.
  const json ok = two_detectors("floor-1.a", "floor_2");
  std::ofstream(dir / "ok.json") << ok.dump(2);
  r = lg::test::run_lightguide("run " + (dir / "ok.json").string() + " -o " + (dir / "ok").string() +
                               " -q --csv-grid");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"floor-1.a.csv", "floor-1.a_profile.csv", "floor-1.a_grid.csv", "floor-1.a.exr",
                        "floor_2.csv", "floor_2_profile.csv", "floor_2_grid.csv", "floor_2.exr"})
    EXPECT_TRUE(fs::exists(dir / "ok" / f)) << f;
}

// --- item 15: values the arithmetic cannot carry ------------------------------------------

TEST(hardening_numbers, extreme_values_exit_2_naming_the_pointer) {
  const fs::path dir = lg::test::fresh_dir("hardening", "extreme");
  const json base = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json");
  struct bad { std::string pointer; json value; std::string at; };
  const bad cases[] = {
      {"/solver", {{"method", "sppm"}, {"initial_radius_mm", 1e300}}, "/solver/initial_radius_mm"},
      {"/solver", {{"method", "sppm"}, {"initial_radius_mm", 1e-300}}, "/solver/initial_radius_mm"},
      {"/detectors/0/size", {1e300, 400}, "/detectors/0/size/0"},
      {"/detectors/0/size", {400, 1e-300}, "/detectors/0/size/1"},
      {"/sources/0/flux_lm", 1e308, "/sources/0/flux_lm"},
      {"/sources/0/flux_lm", 1e-300, "/sources/0/flux_lm"},
      {"/sources/0/position", {0, 0, 1e300}, "/sources/0/position/2"},
      {"/detectors/0/center", {1e300, 0, 0}, "/detectors/0/center/0"},
  };
  int k = 0;
  for (const bad& c : cases) {
    SCOPED_TRACE(c.at);
    json j = base;
    j[json::json_pointer(c.pointer)] = c.value;
    const std::string name = "bad" + std::to_string(k++) + ".json";
    const auto r = validate(dir, name, j);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find((dir / name).string() + ": " + c.at + ": must be"), std::string::npos) << r.out;
  }
}

TEST(hardening_numbers, accepted_extremes_give_finite_results) {
  // The bounds' corners: a 1 nm detector under 1e12 lm and a 10 km one under 1e-12 lm at the
  // coordinate limit; the smallest kernel radius on the small one.
  const fs::path dir = lg::test::fresh_dir("hardening", "corners");
  struct corner { std::string method; double size, flux, z; };
  const corner cases[] = {{"forward", 1e-6, 1e12, 1e-6}, {"forward", 1e7, 1e-12, 1e7},
                          {"sppm", 1e-6, 1e12, 1e-6},    {"sppm", 1e7, 1e-12, -1e7}};
  int k = 0;
  for (const corner& c : cases) {
    SCOPED_TRACE(c.method + " " + std::to_string(k));
    json j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json");
    j["sources"][0]["flux_lm"] = c.flux;
    j["sources"][0]["position"] = {0, 0, c.z};
    j["detectors"][0]["size"] = {c.size, c.size};
    j["detectors"][0]["normal"] = {0, 0, c.z > 0 ? 1 : -1};
    j["detectors"][0]["cells"] = {4, 4};
    j["solver"] = {{"method", c.method}};
    if (c.method == "sppm") j["solver"]["initial_radius_mm"] = 1e-6;
    const std::string name = "c" + std::to_string(k++);
    std::ofstream(dir / (name + ".json")) << j.dump(2);
    const auto r = lg::test::run_lightguide("run " + (dir / (name + ".json")).string() + " -o " +
                                            (dir / name).string() + " --photons 4000");
    expect_complete_results(dir / name, r);
    const json s = read_json(dir / name / "summary.json");
    const json& d = s["detectors"]["floor"];
    ASSERT_TRUE(d["efficiency"].is_number()) << d;
    ASSERT_TRUE(d["mean_lux"].is_number()) << d;
    if (c.method == "sppm" && c.size > 1.0) {
      // 1 nm kernels on a 10 km detector gather nothing: said so, not "no light".
      EXPECT_EQ(d["efficiency"].get<double>(), 0.0) << d;
      EXPECT_NE(s["warnings"].dump().find("the kernel estimate is 0 although"), std::string::npos)
          << s["warnings"];
      EXPECT_EQ(s["warnings"].dump().find("received no light"), std::string::npos) << s["warnings"];
      EXPECT_GT(d["histogram"]["efficiency"].get<double>(), 0.03) << d;
      continue;
    }
    // A square as wide as the source is high sees 4 asin(1/5) / (4 pi) = 0.064 of the flux.
    EXPECT_NEAR(d["efficiency"].get<double>(), 0.0641, 0.02) << d;
    const double lux = c.flux * 0.0641 / (c.size * c.size * 1e-6);
    EXPECT_NEAR(d["mean_lux"].get<double>() / lux, 1.0, 0.3) << d;
  }
}

}  // namespace
