// lightguide rays: the run's own first photons as OBJ polylines by fate, over the scene with
// its colours (.mtl) and source glyphs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "tests/cli/cli_run.h"

namespace fs = std::filesystem;

namespace {

using lg::test::run_lightguide;

const fs::path bar = fs::path(LIGHTGUIDE_EXAMPLES) / "led_bar_graded_holes.json";

// What an OBJ holds, checked for consistency: every index names a vertex written before it.
struct obj_contents {
  size_t vertices = 0;
  std::map<std::string, size_t> lines_per_group, faces_per_group;
  std::map<std::string, std::string> material_of_group;
  std::string mtllib;
  bool indices_valid = true;
};

obj_contents read_obj(const fs::path& p) {
  obj_contents o;
  std::ifstream in(p);
  std::string group;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") ++o.vertices;
    if (tag == "g") ss >> group;
    if (tag == "usemtl") ss >> o.material_of_group[group];
    if (tag == "mtllib") ss >> o.mtllib;
    if (tag == "l" || tag == "f") {
      size_t n = 0;
      for (long i; ss >> i; ++n) o.indices_valid = o.indices_valid && i >= 1 && size_t(i) <= o.vertices;
      ++(tag == "l" ? o.lines_per_group : o.faces_per_group)[group];
      o.indices_valid = o.indices_valid && n >= 2;
    }
  }
  return o;
}

struct mtl_material {
  double r = -1, g = -1, b = -1, opacity = 1;
};

std::map<std::string, mtl_material> read_mtl(const fs::path& p) {
  std::map<std::string, mtl_material> m;
  std::ifstream in(p);
  std::string name;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "newmtl") ss >> name, m[name];
    if (tag == "Kd") ss >> m[name].r >> m[name].g >> m[name].b;
    if (tag == "d") ss >> m[name].opacity;
  }
  return m;
}

TEST(rays_command, draws_the_runs_own_photons_by_fate_over_the_scene) {
  const fs::path dir = lg::test::fresh_dir("rays_test", "bar");
  const fs::path obj = dir / "bar.obj";
  const auto r = run_lightguide("rays " + bar.string() + " -n 1e3 --seed 7 -o " + obj.string());
  ASSERT_EQ(r.code, 0) << r.out;
  // The same photons as a forward run of 1000 photons with this seed: its ledger, fate by fate.
  const auto run = run_lightguide("run " + bar.string() + " --photons 1000 --seed 7 -q -o " +
                                  (dir / "run").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json ledger =
      nlohmann::json::parse(lg::test::read_text(dir / "run" / "summary.json"))["ledger"]["photons"];
  const obj_contents o = read_obj(obj);
  EXPECT_TRUE(o.indices_valid);
  size_t paths = 0;
  for (const char* fate : {"detected", "absorbed", "escaped", "returned", "terminated"}) {
    const std::string group = std::string("rays/") + fate;
    const size_t n = o.lines_per_group.count(group) ? o.lines_per_group.at(group) : 0;
    EXPECT_EQ(n, ledger[fate].get<size_t>()) << fate;
    paths += n;
    char printed[64];
    std::snprintf(printed, sizeof printed, "  %-11s %8zu", fate, n);
    EXPECT_NE(r.out.find(printed), std::string::npos) << printed << "\n" << r.out;
  }
  EXPECT_EQ(paths, 1000u);
  EXPECT_GT(o.lines_per_group.at("rays/detected"), 100u);
  // The scene, the detector and the LED's glyph (its disc filled, its outline and axis drawn).
  for (const char* g : {"bar/hole_walls", "front/detector", "source_0/lambertian_disc"})
    EXPECT_TRUE(o.material_of_group.count(g)) << g;
  EXPECT_EQ(o.faces_per_group.at("source_0/lambertian_disc"), 1u);
  EXPECT_EQ(o.lines_per_group.at("source_0/lambertian_disc"), 4u);  // outline, axis, two barbs
  // Every material named is in the library beside it; nothing else is left in the folder.
  EXPECT_EQ(o.mtllib, "bar.mtl");
  const auto mtl = read_mtl(dir / "bar.mtl");
  for (const auto& [group, m] : o.material_of_group) EXPECT_TRUE(mtl.count(m)) << group << " " << m;
  // Colours follow the optical materials: the PMMA bar translucent blue, the silver end
  // mirror an opaque grey, the white reflector near white, detected light green.
  const mtl_material pmma = mtl.at("bar/front_face"), silver = mtl.at("bar.end_mirror/surface"),
                     white = mtl.at("bar.back_reflector/surface"), lit = mtl.at("rays/detected");
  EXPECT_LT(pmma.opacity, 1.0);
  EXPECT_GT(pmma.b, pmma.r + 0.2);
  EXPECT_EQ(silver.opacity, 1.0);
  EXPECT_NEAR(silver.r, silver.b, 0.1);
  EXPECT_GT(std::min({white.r, white.g, white.b}), 0.8);
  EXPECT_GT(lit.g, std::max(lit.r, lit.b) + 0.3);
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"bar.obj", "bar.mtl", "run"}));
}

TEST(rays_command, says_when_the_light_misses_everything_and_refuses_bad_input) {
  const fs::path dir = lg::test::fresh_dir("rays_test", "away");
  // The bar's LED turned round: it faces away from the guide.
  std::string spec = lg::test::read_text(bar);
  const std::string facing = R"("normal": [0, 0, 1], "radius": 1.5)";
  ASSERT_NE(spec.find(facing), std::string::npos);
  spec.replace(spec.find(facing), facing.size(), R"("normal": [0, 0, -1], "radius": 1.5)");
  std::ofstream(dir / "away.json") << spec;
  const auto r = run_lightguide("rays " + (dir / "away.json").string() + " -o " + (dir / "a.obj").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("left the scene without touching anything: check that the sources face"),
            std::string::npos)
      << r.out;

  const std::string before = lg::test::read_text(dir / "a.obj");
  std::ofstream(dir / "bad.json") << R"({"name": "x", "geometry": [], "sources": [{"type": "pont"}]})";
  const auto bad = run_lightguide("rays " + (dir / "bad.json").string() + " -o " + (dir / "a.obj").string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("/sources/0"), std::string::npos) << bad.out;
  EXPECT_EQ(lg::test::read_text(dir / "a.obj"), before);  // the earlier file is untouched
  const auto ext = run_lightguide("rays " + bar.string() + " -o " + (dir / "a.ply").string());
  EXPECT_EQ(ext.code, 2);
  EXPECT_NE(ext.out.find("must end in .obj"), std::string::npos) << ext.out;
  const auto folder = run_lightguide("rays " + bar.string() + " -o " + (dir / "no/a.obj").string());
  EXPECT_EQ(folder.code, 2);
  EXPECT_NE(folder.out.find("does not exist"), std::string::npos) << folder.out;
  const auto zero = run_lightguide("rays " + bar.string() + " -n 0 -o " + (dir / "z.obj").string());
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.out.find("--photons"), std::string::npos) << zero.out;
}

// The filters pick the run's own photons: counted against the ledger and the detector of a
// forward run of the same photons, they match exactly.
TEST(rays_command, filters_agree_with_the_ledger_of_the_same_photons) {
  const fs::path dir = lg::test::fresh_dir("rays_test", "filters");
  const int n = 20000;
  const auto run = run_lightguide("run " + bar.string() + " --photons " + std::to_string(n) + " --seed 5 -q -o " +
                                  (dir / "run").string());
  ASSERT_EQ(run.code, 0) << run.out;
  const nlohmann::json s = nlohmann::json::parse(lg::test::read_text(dir / "run" / "summary.json"));
  const double per_photon = s["ledger"]["emitted_lm"].get<double>() / n;
  const auto photons = [&](const nlohmann::json& lm) { return size_t(std::llround(lm.get<double>() / per_photon)); };
  // "all of them" (or the single filter's line) says how many passed.
  const auto passed = [&](const std::string& args) {
    const auto r = run_lightguide("rays " + bar.string() + " -n " + std::to_string(n) + " --seed 5 " + args +
                                  " -o " + (dir / "f.obj").string());
    EXPECT_EQ(r.code, 0) << r.out;
    const size_t at = r.out.find("photon paths");
    return at == std::string::npos ? size_t(0) : size_t(std::stoul(r.out.substr(r.out.rfind(": ", at) + 2)));
  };
  const auto& L = s["ledger"];
  EXPECT_EQ(passed("--fate escaped --last bar/end_face"), photons(L["escaped_by"]["bar/end_face"]));
  EXPECT_EQ(passed("--fate escaped --last bar/side_faces"), photons(L["escaped_by"]["bar/side_faces"]));
  EXPECT_EQ(passed("--fate absorbed --last bar.back_reflector"), photons(L["absorbed_by"]["bar.back_reflector/surface"]));
  EXPECT_GT(photons(L["absorbed_by"]["bar.back_reflector/surface"]), 10u);
  ASSERT_TRUE(L["escaped_by"].contains("none"));
  EXPECT_EQ(passed("--fate escaped --last none"), photons(L["escaped_by"]["none"]));
  EXPECT_EQ(passed("--detector front"), s["detectors"]["front"]["photons"].get<size_t>());
  // Met the end mirror or not: the two add up to every photon.
  EXPECT_EQ(passed("--hit bar.end_mirror") + passed("--hit !bar.end_mirror"), size_t(n));
  EXPECT_LT(passed("--hit bar.end_mirror --min-bounces 20"), passed("--hit bar.end_mirror"));
  // --keep writes fewer than pass; an unknown surface is an error naming the valid ones.
  const auto r = run_lightguide("rays " + bar.string() + " -n 2000 --fate detected --keep 10 -o " + (dir / "k.obj").string());
  EXPECT_NE(r.out.find(": 10 photon paths"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("drawn: the first 10 of them (--keep)"), std::string::npos) << r.out;
  const auto bad = run_lightguide("rays " + bar.string() + " --hit bar/roof -o " + (dir / "b.obj").string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("no surface 'bar/roof' (surfaces: bar/entrance_face"), std::string::npos) << bad.out;
}

}  // namespace
