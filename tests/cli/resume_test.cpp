// Checkpoints and `run --resume`: a run stopped part way and resumed gives byte-identical
// results to the uninterrupted run with the same seed, for every method; bad
// or stale checkpoints are errors (exit 2) that name the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/cli/cli_run.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using lg::test::run_lightguide;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

json read_json(const fs::path& p) { return json::parse(read_text(p)); }

// The PMMA rod example with a smaller solver setting, written into dir.
fs::path small_spec(const fs::path& dir, const json& solver,
                    const std::string& example = "pmma_rod_led.json") {
  json j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / example);
  j["solver"] = solver;
  fs::create_directories(dir);
  std::ofstream(dir / "spec.json") << j.dump(2);
  return dir / "spec.json";
}

// extra: options of the interrupted run only; both: options of both runs (the overrides a
// resume must take from the checkpoint, as it refuses them on its own command line).
void expect_resume_matches_uninterrupted(const json& solver, const std::string& name,
                                         const std::string& extra, const std::string& both = "",
                                         const std::string& example = "pmma_rod_led.json") {
  const fs::path dir = lg::test::fresh_dir("resume", name);
  const fs::path spec = small_spec(dir, solver, example);
  const fs::path whole = dir / "whole", parts = dir / "parts";
  auto r = run_lightguide("run " + spec.string() + " -o " + whole.string() + " -q" + both);
  ASSERT_EQ(r.code, 0) << r.out;

  r = run_lightguide("run " + spec.string() + " -o " + parts.string() + " -q --stop-after 2" + extra + both);
  ASSERT_EQ(r.code, 130) << r.out;
  EXPECT_NE(r.out.find("lightguide run --resume " + parts.string()), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(parts / "checkpoint.lgck"));
  const json partial = read_json(parts / "summary.json");
  EXPECT_FALSE(partial["complete"].get<bool>());
  const json full = read_json(whole / "summary.json");
  if (partial["ledger"].is_null()) {  // path: no photons
    EXPECT_LT(partial["solver"]["passes_done"].get<int>(), full["solver"]["passes_done"].get<int>());
  } else {
    EXPECT_TRUE(partial["ledger"]["closes"].get<bool>());
    EXPECT_LT(partial["ledger"]["photons"]["emitted"].get<uint64_t>(),
              full["ledger"]["photons"]["emitted"].get<uint64_t>());
  }

  // Resumed on one thread (the first part used all cores): nothing may depend on that.
  r = run_lightguide("run --resume " + parts.string() + " -q --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_text(whole / "summary.json"), read_text(parts / "summary.json")) << name;
  for (const auto& e : fs::directory_iterator(whole))
    if (e.path().extension() == ".csv")
      EXPECT_EQ(read_text(e.path()), read_text(parts / e.path().filename())) << name << " " << e.path();
  EXPECT_FALSE(fs::exists(parts / "checkpoint.lgck")) << "a complete run removes its checkpoint";
}

TEST(resume, forward_run_stopped_and_resumed_is_byte_identical) {
  // 4 rounds of 65,536 photons; stopped after two.
  expect_resume_matches_uninterrupted({{"method", "forward"}, {"photons", 262144}, {"seed", 7}},
                                      "forward", "");
}

TEST(resume, run_started_with_photons_and_seed_resumes_with_them) {
  // README: --resume continues with the "same seed and photon overrides". The spec says 262,144
  // photons and seed 7; the run is started with 196,608 photons (3 rounds) and seed 9.
  expect_resume_matches_uninterrupted({{"method", "forward"}, {"photons", 262144}, {"seed", 7}},
                                      "overrides", "", " --photons 196608 --seed 9",
                                      "point_over_plane.json");
  const fs::path dir = fs::temp_directory_path() / "lightguide_resume_overrides";
  const json s = read_json(dir / "parts" / "summary.json");
  EXPECT_EQ(s["seed"].get<uint64_t>(), 9u);
  EXPECT_EQ(s["photons"].get<uint64_t>(), 196608u);
  EXPECT_EQ(s["resolved_spec"]["solver"]["seed"].get<uint64_t>(), 9u);
  // The overrides are refused next to --resume (they come from the checkpoint).
  EXPECT_EQ(run_lightguide("run --resume " + (dir / "parts").string() + " --seed 9").code, 2);
}

TEST(resume, sppm_run_stopped_and_resumed_is_byte_identical) {
  expect_resume_matches_uninterrupted(
      {{"method", "sppm"}, {"passes", 5}, {"photons_per_pass", 4000}, {"seed", 11}}, "sppm",
      " --checkpoint-every 1");
}

TEST(resume, refuses_changed_spec_missing_or_damaged_checkpoints) {
  const fs::path dir = lg::test::fresh_dir("resume", "bad");
  const fs::path spec = small_spec(dir, {{"method", "sppm"}, {"passes", 4}, {"photons_per_pass", 2000}});
  const fs::path out = dir / "out";
  ASSERT_EQ(run_lightguide("run " + spec.string() + " -o " + out.string() + " -q --stop-after 1").code, 130);
  ASSERT_TRUE(fs::exists(out / "checkpoint.lgck"));
  const std::string good = read_text(out / "checkpoint.lgck");

  // Truncated: an error naming the file, nothing overwritten.
  std::ofstream(out / "checkpoint.lgck", std::ios::binary) << good.substr(0, good.size() / 2);
  const std::string summary = read_text(out / "summary.json");
  auto r = run_lightguide("run --resume " + out.string() + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("checkpoint.lgck: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("truncated"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(out / "summary.json"), summary);

  // Not a checkpoint at all.
  std::ofstream(out / "checkpoint.lgck", std::ios::binary) << "{}";
  r = run_lightguide("run --resume " + out.string() + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not a lightguide checkpoint"), std::string::npos) << r.out;

  // The spec changed since: refused, naming the spec.
  std::ofstream(out / "checkpoint.lgck", std::ios::binary) << good;
  std::ofstream(spec, std::ios::app) << "\n";
  r = run_lightguide("run --resume " + out.string() + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("spec.json: changed since the checkpoint"), std::string::npos) << r.out;

  // No checkpoint in the directory; resume with a spec; path solver checkpoints.
  r = run_lightguide("run --resume " + (dir / "nothing").string() + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("no checkpoint"), std::string::npos) << r.out;
  EXPECT_EQ(run_lightguide("run " + spec.string() + " --resume " + out.string()).code, 2);
}

TEST(resume, path_run_stopped_and_resumed_is_byte_identical) {
  expect_resume_matches_uninterrupted({{"method", "path"}, {"passes", 12}, {"seed", 5}}, "path", "");
}

TEST(resume, auto_run_stopped_and_resumed_is_byte_identical) {
  expect_resume_matches_uninterrupted(
      {{"method", "auto"}, {"passes", 10}, {"photons_per_pass", 3000}, {"seed", 13}}, "auto",
      " --checkpoint-every 3");
}

}  // namespace
