// The second hardening round (issue 31) through the command line: photometric and ray files,
// optimize and compare under faults. Each test reproduces a defect of the review:
//   relative ies/ray_file paths in compare and optimize runs (item 3), the ray-file count rule
//   under --photons and -n (4), optimize --resume against changed inputs and --photons (5),
//   optimize's input checks (6), compare removing a user's files (9), the status of a signal
//   while results are written (10), messages (11), and silent acceptances (12); plus the
//   crashes and hangs of items 1 and 2 ending as spec errors.
// LIGHTGUIDE_TEST_EXE=<an older lightguide> shows them failing before their fixes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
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
using test::run_shell;

std::string sh(const fs::path& p) { return "'" + p.string() + "'"; }

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

fs::path write_spec(const fs::path& p, const json& j) {
  write(p, j.dump(2));
  return p;
}

// A rotationally symmetric downlight, 20 x 40 mm opening (metres).
const char* round_ies =
    "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 4 1 1 2 0.02 0.04 0\n1 1 0\n0 30 60 90\n0\n100 66 33 0\n";

// `n` rays straight down from a 10 mm row.
std::string down_rays(int n) {
  std::string t = "x y z dx dy dz flux\n";
  for (int i = 0; i < n; ++i) t += std::to_string(-5.0 + 10.0 * i / n) + " 0 0 0 0 -1 0.5\n";
  return t;
}

// A floor under a source, forward; `source` as given.
json floor_spec(const json& source, uint64_t photons = 2000) {
  return {{"name", "floor"},
          {"geometry", json::array()},
          {"sources", json::array({source})},
          {"detectors", json::array({{{"id", "floor"}, {"type", "irradiance_plane"}, {"center", {0, 0, 0}},
                                      {"normal", {0, 0, 1}}, {"size", {4000, 4000}}, {"cells", {4, 4}},
                                      {"absorbing", false}}})},
          {"solver", {{"method", "forward"}, {"photons", photons}, {"seed", 3}}}};
}

json ies_source(const std::string& file = "data/round.ies") {
  return {{"type", "ies"}, {"file", file}, {"position", {0, 0, 1000}}, {"axis", {0, 0, -1}}};
}

json ray_source(const std::string& file = "data/rays.txt") {
  return {{"type", "ray_file"}, {"file", file}, {"position", {0, 0, 1000}}};
}

// A folder with data/round.ies and data/rays.txt (100 rays), specs beside data/.
fs::path project(const std::string& name) {
  const fs::path d = fresh_dir("faults2", name);
  fs::create_directories(d / "data");
  write(d / "data" / "round.ies", round_ies);
  write(d / "data" / "rays.txt", down_rays(100));
  return d;
}

// Item 3: relative ies and ray_file paths (the documented usage) in compare and optimize.
TEST(faults_round2, compare_and_optimize_runs_find_relative_source_files) {
  const fs::path d = project("relative");
  for (const json& source : {ies_source(), ray_source()}) {
    json j = floor_spec(source, 100);
    j["sweep"] = {{"pointer", "/sources/0/position/2"}, {"values", {800, 1000}}};
    const fs::path spec = write_spec(d / "sweep.json", j);
    // From another working folder: the children's specs sit in the comparison's folders.
    const auto r = run_shell("cd / && $LG compare " + sh(spec) + " -o " + sh(d / "cmp") + " --quiet");
    ASSERT_EQ(r.code, 0) << r.out;
    for (const auto& row : csv_lines(d / "cmp" / "comparison.csv"))
      if (row[0] != "name") EXPECT_EQ(row.back(), "ok") << row[0];
    // optimize (scalar mode): every run reads the file too.
    json o = floor_spec(source, 100);
    o["optimize"] = {{"detector", "floor"}, {"maximize", "efficiency"}, {"max_runs", 2}, {"photon_doublings", 0},
                     {"parameters", {{{"pointer", "/sources/0/position/2"}, {"min", 500}, {"max", 1500}}}}};
    const fs::path ospec = write_spec(d / "opt.json", o);
    const auto q = run_shell("cd / && $LG optimize " + sh(ospec) + " -o " + sh(d / "opt") + " --quiet");
    ASSERT_EQ(q.code, 0) << q.out;
    EXPECT_EQ(csv_lines(d / "opt" / "history.csv").size(), 3u);
    fs::remove_all(d / "cmp");
    fs::remove_all(d / "opt");
  }
}

// Item 4: no more photons than rays, whoever sets the count.
TEST(faults_round2, the_ray_count_rule_holds_for_command_line_counts) {
  const fs::path d = project("ray_count");
  const fs::path spec = write_spec(d / "spec.json", floor_spec(ray_source(), 100));
  ASSERT_EQ(run_lightguide("run " + sh(spec) + " -o " + sh(d / "ok") + " --quiet").code, 0);
  const auto over = run_lightguide("run " + sh(spec) + " -o " + sh(d / "run") + " --photons 1e3 --quiet");
  EXPECT_EQ(over.code, 2) << over.out;
  EXPECT_NE(over.out.find("rays.txt holds 100 rays, and the run traces 1000 photons (--photons 1000)"), std::string::npos)
      << over.out;
  EXPECT_FALSE(fs::exists(d / "run" / "summary.json"));
  // Spread over sppm passes: 4 passes of 26 photons are 104.
  json sppm = floor_spec(ray_source(), 100);
  sppm["solver"] = {{"method", "sppm"}, {"passes", 4}, {"photons_per_pass", 25}};
  const fs::path sspec = write_spec(d / "sppm.json", sppm);
  EXPECT_EQ(run_lightguide("run " + sh(sspec) + " -o " + sh(d / "s") + " --photons 101 --quiet").code, 2);
  // rays -n and compare --photons: refused before anything is traced or written.
  const auto rays = run_lightguide("rays " + sh(spec) + " -o " + sh(d / "r.obj") + " -n 300");
  EXPECT_EQ(rays.code, 2) << rays.out;
  EXPECT_NE(rays.out.find("(-n 300)"), std::string::npos) << rays.out;
  EXPECT_FALSE(fs::exists(d / "r.obj"));
  json v = floor_spec(ray_source(), 100);
  v["variants"] = {{{"name", "high"}, {"set", {{"/sources/0/position/2", 1200}}}}};
  const fs::path vspec = write_spec(d / "variants.json", v);
  const auto cmp = run_lightguide("compare " + sh(vspec) + " -o " + sh(d / "cmp") + " --photons 5e2 --quiet");
  EXPECT_EQ(cmp.code, 2) << cmp.out;
  EXPECT_FALSE(fs::exists(d / "cmp" / "base"));
  // optimize: the photon doublings would take 100 x 2^3 photons from 100 rays.
  json o = floor_spec(ray_source(), 100);
  o["optimize"] = {{"detector", "floor"}, {"maximize", "efficiency"}, {"max_runs", 3},
                   {"parameters", {{{"pointer", "/sources/0/position/2"}, {"min", 500}, {"max", 1500}}}}};
  const fs::path ospec = write_spec(d / "opt.json", o);
  const auto opt = run_lightguide("optimize " + sh(ospec) + " -o " + sh(d / "opt") + " --quiet");
  EXPECT_EQ(opt.code, 2) << opt.out;
  EXPECT_NE(opt.out.find("the run traces 800 photons (--photons 800)"), std::string::npos) << opt.out;
  EXPECT_FALSE(fs::exists(d / "opt" / "run_000"));
  // A count in float form is read as the number it is: 1e2 photons from 100 rays is valid.
  json f = floor_spec(ray_source(), 100);
  f["solver"]["photons"] = 1e2;
  f["solver"]["method"] = "sppm";
  f["solver"]["passes"] = 4;
  const fs::path fspec = write_spec(d / "float.json", f);
  const auto fl = run_lightguide("validate " + sh(fspec));
  EXPECT_EQ(fl.code, 0) << fl.out;
}

// --photons on an auto run whose pass size the program adapts divided by zero (SIGFPE).
TEST(faults_round2, photons_on_an_adaptive_auto_run_is_a_photon_budget) {
  const fs::path d = fresh_dir("faults2", "auto_photons");
  json j = floor_spec({{"type", "point"}, {"flux_lm", 1}, {"position", {0, 0, 1000}}});
  j["solver"] = {{"method", "auto"}, {"time_limit_s", 30}};
  const fs::path spec = write_spec(d / "spec.json", j);
  const auto r = run_lightguide("run " + sh(spec) + " -o " + sh(d / "out") + " --photons 20000 --quiet --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  const json summary = json::parse(read_text(d / "out" / "summary.json"));
  EXPECT_GE(summary["ledger"]["photons"]["emitted"].get<uint64_t>(), 20000u) << summary["ledger"].dump();
}

// Item 5: a resumed optimisation mixes nothing: not another photon count, not a changed file.
TEST(faults_round2, optimize_resume_refuses_photons_and_changed_inputs) {
  const fs::path d = project("resume");
  json o = floor_spec(ies_source(), 1000);
  o["optimize"] = {{"detector", "floor"}, {"maximize", "efficiency"}, {"max_runs", 2}, {"photon_doublings", 0},
                   {"parameters", {{{"pointer", "/sources/0/position/2"}, {"min", 500}, {"max", 1500}}}}};
  const fs::path spec = write_spec(d / "opt.json", o);
  const fs::path out = d / "opt";
  ASSERT_EQ(run_lightguide("optimize " + sh(spec) + " -o " + sh(out) + " --quiet").code, 0);
  const std::string history = read_text(out / "history.csv");
  const auto photons = run_lightguide("optimize --resume " + sh(out) + " --photons 5000 --quiet");
  EXPECT_EQ(photons.code, 2) << photons.out;
  // The IES file the runs read is changed: the next runs would read the new one.
  write(d / "data" / "round.ies", std::string(round_ies).replace(std::string(round_ies).find("100 66"), 6, "200 66"));
  const auto changed = run_lightguide("optimize --resume " + sh(out) + " --quiet");
  EXPECT_EQ(changed.code, 2) << changed.out;
  EXPECT_NE(changed.out.find("round.ies: changed since the optimisation in"), std::string::npos) << changed.out;
  EXPECT_EQ(read_text(out / "history.csv"), history);
}

// Item 6: optimize reads its spec as the other commands do.
TEST(faults_round2, optimize_refuses_fifos_devices_and_folders_as_specs) {
  const fs::path d = fresh_dir("faults2", "optimize_inputs");
  ASSERT_EQ(::mkfifo((d / "fifo.json").c_str(), 0600), 0);
  fs::create_directories(d / "folder.json");
  for (const auto& [spec, what] : {std::make_pair(d / "fifo.json", "a FIFO"), std::make_pair(fs::path("/dev/zero"), "a character device"),
                                   std::make_pair(d / "folder.json", "a directory")}) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = run_shell("timeout -k 1 20 $LG optimize " + sh(spec) + " -o " + sh(d / "out") + " --quiet");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0) << spec;
    EXPECT_EQ(r.code, 2) << spec << ": " << r.out;
    EXPECT_NE(r.out.find(std::string("is not a regular file (") + what + ")"), std::string::npos) << r.out;
  }
}

// Item 9: an old variant folder loses what lightguide wrote there, never the user's files.
TEST(faults_round2, compare_keeps_the_users_files_in_an_old_variant_folder) {
  const fs::path d = project("variant_folders");
  json j = floor_spec(ies_source(), 1000);
  j["variants"] = {{{"name", "mine"}, {"set", {{"/sources/0/position/2", 1200}}}},
                   {{"name", "theirs"}, {"set", {{"/sources/0/position/2", 1400}}}}};
  const fs::path spec = write_spec(d / "spec.json", j);
  const fs::path out = d / "cmp";
  ASSERT_EQ(run_lightguide("compare " + sh(spec) + " -o " + sh(out) + " --quiet").code, 0);
  write(out / "mine" / "notes.txt", "my measurements\n");
  // The next comparison has neither variant any more.
  j["variants"] = {{{"name", "other"}, {"set", {{"/sources/0/position/2", 900}}}}};
  write_spec(d / "spec.json", j);
  const auto r = run_lightguide("compare " + sh(spec) + " -o " + sh(out) + " --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_text(out / "mine" / "notes.txt"), "my measurements\n");
  EXPECT_FALSE(fs::exists(out / "mine" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "mine" / "spec.json"));
  EXPECT_NE(r.out.find("mine: kept, it holds files lightguide did not write (notes.txt)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "theirs"));  // nothing of the user's: gone
  EXPECT_TRUE(fs::exists(out / "other" / "summary.json"));
}

// Item 10: a signal while the results are written changes nothing about them: complete, exit 0.
TEST(faults_round2, a_signal_while_writing_leaves_a_complete_run_complete) {
  const fs::path d = fresh_dir("faults2", "late_signal");
  json j = floor_spec({{"type", "point"}, {"flux_lm", 1}, {"position", {0, 0, 1000}}}, 1000);
  j["detectors"][0]["cells"] = {1024, 1024};  // a few seconds of writing
  j["solver"]["batches"] = 2;
  const fs::path spec = write_spec(d / "spec.json", j);
  const fs::path out = d / "out";
  const auto r = run_shell("$LG run " + sh(spec) + " -o " + sh(out) + " --quiet --threads 2 & pid=$!\n" +
                           "until ls " + sh(out) + "/.staging-*/floor.csv > /dev/null 2>&1; do sleep 0.01; done\n" +
                           "kill -INT $pid; wait $pid; echo rc=$?");
  const json summary = json::parse(read_text(out / "summary.json"));
  ASSERT_TRUE(summary["complete"].get<bool>());
  EXPECT_NE(r.out.find("rc=0"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\"complete\": false"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "checkpoint.lgck"));
}

// Item 11: damaged optimize state and history, hints and file bytes in messages.
TEST(faults_round2, damaged_optimize_state_gives_clear_messages) {
  const fs::path d = project("damaged");
  json o = floor_spec(ies_source(), 1000);
  o["optimize"] = {{"detector", "floor"}, {"maximize", "efficiency"}, {"max_runs", 3}, {"photon_doublings", 0},
                   {"parameters", {{{"pointer", "/sources/0/position/2"}, {"min", 500}, {"max", 1500}}}}};
  const fs::path spec = write_spec(d / "opt.json", o);
  const fs::path out = d / "opt";
  ASSERT_EQ(run_lightguide("optimize " + sh(spec) + " -o " + sh(out) + " --quiet").code, 0);
  const std::string history = read_text(out / "history.csv"), state = read_text(out / "optimize.json");
  const auto resume = [&] { return run_lightguide("optimize --resume " + sh(out) + " --quiet"); };
  // A garbled number, a garbled run number: the file, line and column, not "stod"/"stoi".
  std::string h = history;
  h.replace(h.find('\n', h.find('\n') + 1) + 1, 1, "x");  // the run number of line 3
  write(out / "history.csv", h);
  auto r = resume();
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("history.csv:3: column run: "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("stoi"), std::string::npos) << r.out;
  h = history;
  h.replace(h.rfind(",true"), 5, ",yes!");
  write(out / "history.csv", h);
  r = resume();
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out.find("stod"), std::string::npos) << r.out;
  write(out / "history.csv", history);
  // optimize.json cut short: named, not a raw JSON exception.
  write(out / "optimize.json", state.substr(0, state.size() / 2));
  r = resume();
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("optimize.json: not valid JSON"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("json.exception"), std::string::npos) << r.out;
  write(out / "optimize.json", state);
  // A ray file's bytes echoed into a message: the escape sequence quoted, not sent.
  write(d / "data" / "evil.txt", "0 0 0 0 0 -1 \x1b]0;pwned\x07\x1b[2J\n");
  const fs::path evil = write_spec(d / "evil.json", floor_spec(ray_source("data/evil.txt"), 1));
  r = run_lightguide("validate " + sh(evil));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find('\x07'), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\\x1B]0;pwned\\x07"), std::string::npos) << r.out;
}

// Item 11: an optimize run interrupted points to optimize --resume (its folder goes).
TEST(faults_round2, an_interrupted_optimize_run_points_to_optimize_resume) {
  const fs::path d = project("hint");
  json o = floor_spec(ies_source(), 1000);
  o["solver"]["photons"] = 200'000'000;  // still running when interrupted
  o["optimize"] = {{"detector", "floor"}, {"maximize", "efficiency"}, {"max_runs", 2}, {"photon_doublings", 0},
                   {"parameters", {{{"pointer", "/sources/0/position/2"}, {"min", 500}, {"max", 1500}}}}};
  const fs::path spec = write_spec(d / "opt.json", o);
  const fs::path out = d / "opt";
  const auto r = run_shell("$LG optimize " + sh(spec) + " -o " + sh(out) + " --threads 2 & pid=$!\n" +
                           "until [ -f " + sh(out / "run_000" / "spec.json") + " ]; do sleep 0.01; done; sleep 0.5\n" +
                           "kill -INT $pid; wait $pid; echo rc=$?");
  EXPECT_NE(r.out.find("rc=130"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("lightguide run --resume"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("continue with: lightguide optimize --resume " + out.string()), std::string::npos) << r.out;
}

// Item 12: silent acceptances.
TEST(faults_round2, silent_acceptances_are_errors) {
  const fs::path d = project("silent");
  // A negative EULUMDAT lamp flux beside a positive one.
  std::string ldt;
  for (const char* l : {"c", "1", "1", "1", "0", "2", "0", "r", "n", "1", "f.ldt", "d", "0", "0", "0", "0", "0", "0",
                        "0", "0", "0", "100", "100", "1", "0", "2", "1", "LED", "1500", "3000", "80", "10", "1", "LED",
                        "-500", "3000", "80", "10", "0", "0", "0", "0", "0", "0", "0", "0", "0", "0", "0", "0", "90",
                        "100", "0"})
    ldt += std::string(l) + "\r\n";
  write(d / "data" / "neg.ldt", ldt);
  const auto neg = run_lightguide("validate " + sh(write_spec(d / "neg.json", floor_spec(ies_source("data/neg.ldt")))));
  EXPECT_EQ(neg.code, 2) << neg.out;
  EXPECT_NE(neg.out.find("neg.ldt:35: the lamp flux must be >= 0, got -500"), std::string::npos) << neg.out;
  // Variant names that one case-insensitive folder would hold.
  json v = floor_spec(ies_source(), 1000);
  v["variants"] = {{{"name", "a"}, {"set", {{"/sources/0/position/2", 1200}}}},
                   {{"name", "A"}, {"set", {{"/sources/0/position/2", 1400}}}}};
  const auto cases = run_lightguide("compare " + sh(write_spec(d / "cases.json", v)) + " -o " + sh(d / "cmp") + " --quiet");
  EXPECT_EQ(cases.code, 2) << cases.out;
  EXPECT_NE(cases.out.find("'A' and 'a' differ only in letter case"), std::string::npos) << cases.out;
  // An optimisation's history with a row twice, and an edited optimize.json.
  json o = floor_spec(ies_source(), 1000);
  o["optimize"] = {{"detector", "floor"}, {"maximize", "efficiency"}, {"max_runs", 3}, {"photon_doublings", 0},
                   {"parameters", {{{"pointer", "/sources/0/position/2"}, {"min", 500}, {"max", 1500}}}}};
  const fs::path spec = write_spec(d / "opt.json", o);
  const fs::path out = d / "opt";
  ASSERT_EQ(run_lightguide("optimize " + sh(spec) + " -o " + sh(out) + " --quiet").code, 0);
  const std::string history = read_text(out / "history.csv"), state = read_text(out / "optimize.json");
  const size_t second = history.find('\n') + 1, third = history.find('\n', second) + 1;
  write(out / "history.csv", history.substr(0, third) + history.substr(second, third - second) + history.substr(third));
  auto r = run_lightguide("optimize --resume " + sh(out) + " --quiet");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("the runs must be numbered 0, 1, 2, ... in order"), std::string::npos) << r.out;
  write(out / "history.csv", history);
  json edited = json::parse(state);
  edited["spec"]["optimize"]["max_runs"] = 30;
  write(out / "optimize.json", edited.dump(2));
  r = run_lightguide("optimize --resume " + sh(out) + " --quiet");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("optimize.json: edited or damaged since optimize wrote it"), std::string::npos) << r.out;
  write(out / "optimize.json", state);
  EXPECT_EQ(read_text(out / "history.csv"), history);
}

// Item 12: optimize's lock covers its run folders: nobody else writes into run_NNN meanwhile.
TEST(faults_round2, a_run_into_an_optimize_run_folder_is_refused_while_it_works) {
  const fs::path d = project("lock");
  json o = floor_spec(ies_source(), 1000);
  o["solver"]["photons"] = 200'000'000;
  o["optimize"] = {{"detector", "floor"}, {"maximize", "efficiency"}, {"max_runs", 2}, {"photon_doublings", 0},
                   {"parameters", {{{"pointer", "/sources/0/position/2"}, {"min", 500}, {"max", 1500}}}}};
  const fs::path spec = write_spec(d / "opt.json", o);
  const fs::path small = write_spec(d / "small.json", floor_spec(ies_source(), 1000));
  const fs::path out = d / "opt";
  const auto r = run_shell("$LG optimize " + sh(spec) + " -o " + sh(out) + " --threads 1 --quiet & pid=$!\n" +
                           "until [ -f " + sh(out / "run_000" / "spec.json") + " ]; do sleep 0.01; done\n" +
                           "$LG run " + sh(small) + " -o " + sh(out / "run_000") + " --quiet; echo inner=$?\n" +
                           "$LG run " + sh(small) + " -o " + sh(out / "run_007") + " --quiet; echo other=$?\n" +
                           "kill -INT $pid; wait $pid; echo rc=$?");
  EXPECT_NE(r.out.find("inner=2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("other=2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("which another lightguide is using (pid "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rc=130"), std::string::npos) << r.out;
}

// Items 1, 2, 7 end-to-end: a crash, a hang and a blow-up are spec errors within a second.
TEST(faults_round2, crashes_hangs_and_blowups_are_quick_spec_errors) {
  const fs::path d = project("quick");
  write(d / "data" / "huge.ies", std::string(round_ies).replace(std::string(round_ies).find("1 2 0.02 0.04"), 13, "1 1 1e16 1e16"));
  write(d / "data" / "far.txt", "1e19 0 0 0 0 -1 1\n" + down_rays(10).substr(20));
  write(d / "data" / "tiny.ies", std::string(round_ies).replace(std::string(round_ies).find("100 66 33 0"), 11,
                                                                  "1e-300 1e-300 1e-300 1e-300"));
  json tiny = ies_source("data/tiny.ies");
  tiny["flux_lm"] = 1e12;
  json box = floor_spec(ies_source("data/huge.ies"));
  box["materials"] = {{"white", {{"type", "lambertian"}, {"reflectance", 0.5}}}};
  box["geometry"] = {{{"id", "b"}, {"type", "box"}, {"center", {0, 0, 500}}, {"size", {100, 100, 10}}, {"material", "white"}}};
  const std::vector<std::pair<json, std::string>> cases = {
      {box, "huge.ies:3: the luminous opening's width"},
      {floor_spec(ray_source("data/far.txt"), 10), "far.txt: line 1: the start point's x"},
      {floor_spec(tiny), "too little to scale to flux_lm"},
  };
  for (const auto& [j, message] : cases) {
    const fs::path spec = write_spec(d / "case.json", j);
    for (const std::string& cmd : {"run " + sh(spec) + " -o " + sh(d / "out") + " --quiet", "rays " + sh(spec) + " -o " + sh(d / "r.obj"),
                                   "validate " + sh(spec)}) {
      const auto start = std::chrono::steady_clock::now();
      const auto r = run_shell("timeout -k 1 -s INT 20 $LG " + cmd);
      EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0) << cmd;
      EXPECT_EQ(r.code, 2) << cmd << ": " << r.out;
      EXPECT_NE(r.out.find(message), std::string::npos) << cmd << ": " << r.out;
    }
  }
}

}  // namespace
}  // namespace lg
