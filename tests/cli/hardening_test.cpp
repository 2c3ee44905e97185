// Issue 11, the results folder and the checkpoint: signals while loading, the folder lock,
// folders replaced as a whole, refused output paths (before any tracing), links planted in
// the folder, write failures that leave the previous results, checkpoints that cannot be
// written, damaged checkpoints, inputs changed before a resume, resume from another cwd.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "tests/cli/cli_run.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using lg::test::read_text;
using lg::test::run_lightguide;
const auto shell = lg::test::run_shell;


void write_text(const fs::path& p, const std::string& t) { std::ofstream(p, std::ios::binary) << t; }

// A point over a floor: a forward run (it stops within a chunk of photons when signalled) of n photons into one or more detectors (ids).
fs::path floor_spec(const fs::path& dir, const std::vector<std::string>& ids, uint64_t photons,
                    const std::string& name = "spec.json") {
  json j = {{"name", "floor"},
            {"geometry", json::array()},
            {"sources", {{{"type", "point"}, {"flux_lm", 1000}, {"position", {0, 0, 100}}}}},
            {"detectors", json::array()},
            {"solver", {{"method", "forward"}, {"photons", photons}, {"seed", 3}}}};
  // Each a millimetre below the one before: absorbing detectors cannot share a place.
  for (size_t i = 0; i < ids.size(); ++i)
    j["detectors"].push_back({{"id", ids[i]}, {"type", "irradiance_plane"}, {"center", {0, 0, -double(i)}},
                              {"normal", {0, 0, 1}}, {"size", {400, 400}}, {"cells", {10, 10}}});
  fs::create_directories(dir);
  write_text(dir / name, j.dump(2));
  return dir / name;
}

// Every regular file under dir with its bytes (to show a folder was left untouched).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = read_text(e.path());
  return m;
}

std::set<std::string> names(const fs::path& dir) {
  std::set<std::string> s;
  for (const auto& e : fs::directory_iterator(dir)) s.insert(e.path().filename().string());
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}


}  // namespace

// Item 1: a signal while the design loads (a 12.5 M-triangle sphere takes seconds to build)
// exits 130 at once, writing nothing, instead of crashing in write_results after loading.
TEST(hardening, signal_while_loading_exits_130_at_once) {
  const fs::path dir = lg::test::fresh_dir("hardening", "loading");
  json j = json::parse(read_text(floor_spec(dir, {"floor"}, 1000)));
  j["materials"] = {{"black", {{"type", "absorber"}}}};
  j["geometry"] = {{{"id", "ball"}, {"type", "sphere"}, {"material", "black"},
                    {"center", {0, 0, -500}}, {"radius", 10}, {"segments", 2500}}};
  write_text(dir / "big.json", j.dump());
  for (const char* sig : {"INT", "TERM"}) {
    const fs::path out = dir / (std::string("out_") + sig);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = shell("$LG run " + (dir / "big.json").string() + " -o " + out.string() +
                         " -q & pid=$!; sleep 0.4; kill -" + sig + " $pid; wait $pid; echo rc=$?");
    EXPECT_NE(r.out.find("rc=130"), std::string::npos) << sig << ": " << r.out;
    EXPECT_NE(r.out.find("interrupted while loading"), std::string::npos) << r.out;
    EXPECT_LT(seconds_since(t0), 2.0) << "the signal must end loading promptly";
    EXPECT_FALSE(fs::exists(out / "summary.json"));
  }
}

// Item 6: a folder held by another process is refused (exit 2) naming the holder; a run holds
// the lock while it works and records itself in it.
TEST(hardening, locked_folder_is_refused_naming_the_holder) {
  const fs::path dir = lg::test::fresh_dir("hardening", "lock");
  const fs::path spec = floor_spec(dir, {"floor"}, 2000);
  const fs::path out = dir / "out";
  fs::create_directories(out);
  const int fd = ::open((out / ".lightguide.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string holder = "pid 4242: lightguide run other.json -o out\n";
  ASSERT_EQ(::write(fd, holder.data(), holder.size()), ssize_t(holder.size()));
  // (10^12 photons, under a 30 s timeout: a program that ignored the lock would trace on.)
  auto r = shell("timeout 30 $LG run " + spec.string() + " -o " + out.string() +
                 " -q --photons 1000000000000; echo rc=$?");
  EXPECT_NE(r.out.find("rc=2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("in use by another lightguide (pid 4242: lightguide run other.json -o out)"),
            std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  ::close(fd);  // released: the same run now goes ahead and names itself as holder
  r = run_lightguide("run " + spec.string() + " -o " + out.string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(read_text(out / ".lightguide.lock").find(": lightguide run " + spec.string()),
            std::string::npos);

  // A second run into the folder of one that is tracing (10^11 photons: it runs until stopped)
  // exits 2 naming it; the first, stopped, writes its results there.
  const fs::path both = dir / "both";
  r = shell("$LG run " + spec.string() + " -o " + both.string() + " -q --photons 100000000000 & a=$!; " +
            "for i in $(seq 200); do grep -q \"pid $a:\" " + both.string() + "/.lightguide.lock 2>/dev/null && break; sleep 0.05; done; " +
            "sleep 0.3; $LG run " + spec.string() + " -o " + both.string() + " -q; echo second=$?; " +
            "kill -TERM $a; wait $a; echo first=$?");
  EXPECT_NE(r.out.find("second=2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("first=130"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("in use by another lightguide (pid "), std::string::npos) << r.out;
  const json s = json::parse(read_text(both / "summary.json"));
  EXPECT_FALSE(s["complete"].get<bool>());
  EXPECT_GT(s["ledger"]["photons"]["emitted"].get<uint64_t>(), 2000u);
}

// Item 7: a results folder is replaced as a whole: the files of the earlier run that this run
// does not write go; files that are not lightguide's stay.
TEST(hardening, results_folder_is_replaced_as_a_whole) {
  const fs::path dir = lg::test::fresh_dir("hardening", "replace");
  const fs::path out = dir / "out";
  auto r = run_lightguide("run " + floor_spec(dir, {"alpha", "beta"}, 2000, "a.json").string() +
                          " -o " + out.string() + " -q --csv-grid");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(out / "beta_grid.csv"));
  write_text(out / "notes.txt", "mine");
  r = run_lightguide("run " + floor_spec(dir, {"gamma"}, 2000, "b.json").string() + " -o " +
                     out.string() + " -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::set<std::string> want = {".lightguide-files", ".lightguide.lock", "gamma.csv",
                                      "gamma.csv.json", "gamma.exr", "gamma.png", "gamma_profile.csv",
                                      "gamma_profile.csv.json", "notes.txt", "report.html",
                                      "summary.json", "timing.json"};
  EXPECT_EQ(names(out), want);
  EXPECT_EQ(read_text(out / "notes.txt"), "mine");
}

// Items 4 and 7: unusable output paths are refused with exit 2 before any tracing (10^12
// photons would take days), and nothing is written.
TEST(hardening, unusable_output_paths_are_refused_before_tracing) {
  const fs::path dir = lg::test::fresh_dir("hardening", "paths");
  const std::string spec = floor_spec(dir, {"floor"}, 1000).string() + " -q --photons 1000000000000";
  write_text(dir / "a_file", "x");
  fs::create_directories(dir / "foreign");
  write_text(dir / "foreign" / "thesis.tex", "years of work");
  fs::create_directories(dir / "foreign_summary");  // someone else's summary.json
  write_text(dir / "foreign_summary" / "summary.json", "{\"total\": 3}");
  const std::string long_name(300, 'n');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/", "refusing to write results into the root folder"},
      {(dir / "a_file").string(), "is a file, not a folder"},
      {(dir / "a_file" / "sub").string(), "cannot create the results folder"},
      {"/proc/self/lightguide_out", "cannot create the results folder"},
      {(dir / long_name).string(), "cannot create the results folder"},
      {(dir / "foreign").string(), "does not look like lightguide output"},
      {(dir / "foreign_summary").string(), "does not look like lightguide output"}};
  for (const auto& [out, message] : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    // Under a timeout: a program that accepted the folder would trace 10^12 photons.
    const auto r = shell("timeout 20 $LG run " + spec + " -o " + out + "; echo rc=$?");
    EXPECT_NE(r.out.find("rc=2\n"), std::string::npos) << out << ": " << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << out << ": " << r.out;
    EXPECT_LT(seconds_since(t0), 5.0) << out << ": refused only after tracing";
  }
  EXPECT_EQ(names(dir / "foreign"), std::set<std::string>{"thesis.tex"});
  EXPECT_EQ(names(dir / "foreign_summary"), std::set<std::string>{"summary.json"});
  EXPECT_EQ(read_text(dir / "a_file"), "x");
}

// Item 8: links planted in the results folder are replaced, never followed.
TEST(hardening, links_planted_in_the_folder_are_not_followed) {
  const fs::path dir = lg::test::fresh_dir("hardening", "links");
  const fs::path spec = floor_spec(dir, {"floor"}, 400'000);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_lightguide("run " + spec.string() + " -o " + out.string() + " -q").code, 0);
  write_text(dir / "victim", "precious");
  for (const char* n : {"summary.json", "report.html", "floor.csv", "timing.json", "checkpoint.lgck",
                        ".lightguide-files"}) {
    fs::remove(out / n);
    fs::create_symlink(dir / "victim", out / n);
  }
  auto r = run_lightguide("run " + spec.string() + " -o " + out.string() + " -q --stop-after 1");
  EXPECT_EQ(r.code, 130) << r.out;
  EXPECT_EQ(read_text(dir / "victim"), "precious");
  for (const char* n : {"summary.json", "report.html", "floor.csv", "checkpoint.lgck"})
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out / n))) << n;
  EXPECT_TRUE(json::parse(read_text(out / "summary.json")).contains("ledger"));

  // A link planted as the lock file is refused, not followed (it would truncate the victim).
  fs::remove(out / ".lightguide.lock");
  fs::create_symlink(dir / "victim", out / ".lightguide.lock");
  r = run_lightguide("run " + spec.string() + " -o " + out.string() + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("cannot write in the results folder"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(dir / "victim"), "precious");
}

// Item 5: a write that fails part way (here a file-size limit: report.html is larger than
// 4 KiB) exits 1 naming the file and leaves the previous results exactly as they were,
// without a summary.json claiming a run that is not there.
TEST(hardening, failed_write_leaves_the_previous_results) {
  const fs::path dir = lg::test::fresh_dir("hardening", "full");
  const fs::path spec = floor_spec(dir, {"floor"}, 2000);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_lightguide("run " + spec.string() + " -o " + out.string() + " -q").code, 0);
  const auto before = snapshot(out);
  const auto r = shell("ulimit -f 4; $LG run " + spec.string() + " -o " + out.string() +
                       " -q --seed 9; echo rc=$?");
  EXPECT_NE(r.out.find("rc=1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cannot write"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the folder keeps the previous ones"), std::string::npos) << r.out;
  const auto after = snapshot(out);
  for (const auto& [name, bytes] : before)
    if (name != ".lightguide.lock") EXPECT_EQ(after.count(name) ? after.at(name) : "<gone>", bytes) << name;
  for (const auto& n : names(out)) EXPECT_EQ(n.find(".staging-"), std::string::npos) << n;
}

// Item 3: a checkpoint that cannot be written (here a folder stands in its place) costs
// neither the results of an interrupted run nor a run with --checkpoint-every.
TEST(hardening, unwritable_checkpoint_does_not_cost_the_results) {
  const fs::path dir = lg::test::fresh_dir("hardening", "ckpt");
  const fs::path spec = floor_spec(dir, {"floor"}, 400'000);
  const fs::path out = dir / "out";
  fs::create_directories(out / "checkpoint.lgck");
  write_text(out / "checkpoint.lgck" / "keep", "x");
  auto r = run_lightguide("run " + spec.string() + " -o " + out.string() + " -q --stop-after 2");
  EXPECT_EQ(r.code, 130) << r.out;
  EXPECT_NE(r.out.find("warning: no checkpoint written"), std::string::npos) << r.out;
  json s = json::parse(read_text(out / "summary.json"));
  EXPECT_FALSE(s["complete"].get<bool>());
  EXPECT_GT(s["ledger"]["photons"]["emitted"].get<uint64_t>(), 0u);
  EXPECT_TRUE(fs::exists(out / "report.html"));

  // Results first: on interrupt the checkpoint is written after every result file.
  const fs::path order = dir / "order";
  ASSERT_EQ(run_lightguide("run " + spec.string() + " -o " + order.string() + " -q --stop-after 2").code, 130);
  for (const char* n : {"summary.json", "report.html", "floor.csv", "timing.json"})
    EXPECT_LE(fs::last_write_time(order / n), fs::last_write_time(order / "checkpoint.lgck")) << n;

  r = run_lightguide("run " + spec.string() + " -o " + out.string() + " -q --checkpoint-every 1");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: no checkpoint written"), std::string::npos) << r.out;
  s = json::parse(read_text(out / "summary.json"));
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["ledger"]["photons"]["emitted"].get<uint64_t>(), 400'000u);
}

// Item 10: any damaged byte of a checkpoint is refused (exit 2, naming it); the good one
// resumes.
TEST(hardening, damaged_checkpoint_is_refused) {
  const fs::path dir = lg::test::fresh_dir("hardening", "flip");
  const fs::path spec = floor_spec(dir, {"floor"}, 400'000);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_lightguide("run " + spec.string() + " -o " + out.string() + " -q --stop-after 2").code, 130);
  const std::string good = read_text(out / "checkpoint.lgck");
  ASSERT_GT(good.size(), 200u);
  for (size_t at : {size_t(30), size_t(60), good.size() / 2, good.size() - 9, good.size() - 1})
    for (int bit : {0, 5}) {
      std::string bad = good;
      bad[at] = char(bad[at] ^ (1 << bit));
      write_text(out / "checkpoint.lgck", bad);
      const auto r = run_lightguide("run --resume " + out.string() + " -q");
      EXPECT_EQ(r.code, 2) << at << ": " << r.out;
      EXPECT_NE(r.out.find((out / "checkpoint.lgck").string() + ": damaged"), std::string::npos)
          << at << ": " << r.out;
    }
  write_text(out / "checkpoint.lgck", good);
  EXPECT_EQ(run_lightguide("run --resume " + out.string() + " -q").code, 0);
}

// Item 11: a mesh the run read that changed before the resume is refused, naming the mesh.
TEST(hardening, resume_refuses_a_changed_mesh) {
  const fs::path dir = lg::test::fresh_dir("hardening", "mesh");
  write_text(dir / "tet.obj", "v 0 0 -50\nv 10 0 -50\nv 0 10 -50\nv 0 0 -40\n"
                              "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  json j = json::parse(read_text(floor_spec(dir, {"floor"}, 400'000)));
  j["materials"] = {{"black", {{"type", "absorber"}}}};
  j["geometry"] = {{{"id", "tet"}, {"type", "mesh"}, {"material", "black"}, {"file", "tet.obj"}}};
  write_text(dir / "spec.json", j.dump());
  const fs::path out = dir / "out";
  ASSERT_EQ(run_lightguide("run " + (dir / "spec.json").string() + " -o " + out.string() +
                           " -q --stop-after 2").code, 130);
  write_text(dir / "tet.obj", read_text(dir / "tet.obj") + "# edited\n");
  const auto r = run_lightguide("run --resume " + out.string() + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find((dir / "tet.obj").string() + ": changed since the checkpoint"), std::string::npos)
      << r.out;
}

// Item 12: a run started with a relative spec path and resumed from elsewhere gives the same
// bytes as the uninterrupted run started the same way.
TEST(hardening, resume_from_another_folder_is_byte_identical) {
  const fs::path dir = lg::test::fresh_dir("hardening", "relative");
  floor_spec(dir, {"floor"}, 400'000);
  const std::string cd = "cd " + dir.string() + " && $LG run spec.json -q -o ";
  ASSERT_NE(shell(cd + "whole; echo rc=$?").out.find("rc=0"), std::string::npos);
  ASSERT_NE(shell(cd + "parts --stop-after 2; echo rc=$?").out.find("rc=130"), std::string::npos);
  const auto r = shell("cd / && $LG run --resume " + (dir / "parts").string() + " -q; echo rc=$?");
  ASSERT_NE(r.out.find("rc=0"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(dir / "whole" / "summary.json"), read_text(dir / "parts" / "summary.json"));
  EXPECT_EQ(read_text(dir / "whole" / "floor.csv"), read_text(dir / "parts" / "floor.csv"));
  EXPECT_EQ(json::parse(read_text(dir / "parts" / "floor.csv.json"))["run"]["spec_file"], "spec.json");
}

// Item 8 for `mesh -o FILE`: a link at the target is replaced, not followed; a missing folder
// is refused before loading.
TEST(hardening, mesh_output_replaces_links_and_checks_its_folder) {
  const fs::path dir = lg::test::fresh_dir("hardening", "mesh_out");
  const fs::path spec = fs::path(LIGHTGUIDE_EXAMPLES) / "pmma_rod_led.json";
  write_text(dir / "victim", "precious");
  fs::create_symlink(dir / "victim", dir / "rod.stl");
  auto r = run_lightguide("mesh " + spec.string() + " -o " + (dir / "rod.stl").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_text(dir / "victim"), "precious");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir / "rod.stl")));
  EXPECT_EQ(names(dir), (std::set<std::string>{"rod.stl", "victim"}));
  r = run_lightguide("mesh " + spec.string() + " -o " + (dir / "missing" / "rod.stl").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
}

// Item 5: a swap that fails part way (a folder stands where report.html goes) exits 1 and
// leaves no summary.json: the old one is gone and the new one never came, so the folder does
// not claim a run whose files are not all there.
TEST(hardening, failed_swap_leaves_no_summary) {
  const fs::path dir = lg::test::fresh_dir("hardening", "swap");
  const fs::path spec = floor_spec(dir, {"floor"}, 2000);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_lightguide("run " + spec.string() + " -o " + out.string() + " -q").code, 0);
  fs::remove(out / "report.html");
  fs::create_directories(out / "report.html" / "in_the_way");
  const auto r = run_lightguide("run " + spec.string() + " -o " + out.string() + " -q --seed 11");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("report.html: cannot write"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the folder holds part of them and no summary.json"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  for (const auto& n : names(out)) EXPECT_EQ(n.find(".staging-"), std::string::npos) << n;
}

// Items 6 and 7 for compare: its folder is locked (exit 2 naming the holder, before any run),
// and a later comparison removes the variant folders of an earlier one it does not run.
TEST(hardening, compare_locks_its_folder_and_removes_stale_variants) {
  const fs::path dir = lg::test::fresh_dir("hardening", "compare");
  json j = json::parse(read_text(floor_spec(dir, {"floor"}, 2000)));
  const auto with_variants = [&](const std::vector<std::string>& names) {
    json v = j;
    v["variants"] = json::array();
    for (size_t k = 0; k < names.size(); ++k)
      v["variants"].push_back({{"name", names[k]}, {"set", {{"/sources/0/flux_lm", 100.0 * double(k + 1)}}}});
    write_text(dir / "cmp.json", v.dump());
    return (dir / "cmp.json").string();
  };
  const fs::path out = dir / "out";
  auto r = run_lightguide("compare " + with_variants({"x", "y"}) + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(out / "y" / "summary.json"));
  write_text(out / "mine.txt", "keep");
  r = run_lightguide("compare " + with_variants({"x", "z"}) + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(out / "y")) << "stale variant folder kept";
  EXPECT_TRUE(fs::exists(out / "z" / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "x" / "spec.json"));
  EXPECT_EQ(read_text(out / "mine.txt"), "keep");
  EXPECT_EQ(read_text(out / "comparison.csv").find("\ny,"), std::string::npos);

  const int fd = ::open((out / ".lightguide.lock").c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const auto before = snapshot(out);
  r = run_lightguide("compare " + with_variants({"w"}) + " -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("in use by another lightguide"), std::string::npos) << r.out;
  ::close(fd);
  EXPECT_EQ(snapshot(out), before);
  EXPECT_FALSE(fs::exists(out / "w"));
}

// Items 16 and 17 from the command line: a spec that is a symlink loop or a FIFO, and an
// output folder that is a symlink loop, are errors naming the path with exit 2, at once.
TEST(hardening, symlink_loops_and_fifos_exit_2_naming_the_path) {
  const fs::path dir = lg::test::fresh_dir("hardening", "loops");
  fs::create_symlink(dir / "loop.json", dir / "loop.json");
  auto r = run_lightguide("validate " + (dir / "loop.json").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find((dir / "loop.json").string() + ": too many levels of symbolic links"),
            std::string::npos) << r.out;
  ASSERT_EQ(::mkfifo((dir / "fifo.json").c_str(), 0644), 0);
  const auto t0 = std::chrono::steady_clock::now();
  r = run_lightguide("run " + (dir / "fifo.json").string() + " -o " + (dir / "out").string() + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("is not a regular file"), std::string::npos) << r.out;
  EXPECT_LT(seconds_since(t0), 5.0);
  // A binary file (a NUL byte after valid JSON text) is not read as the text before the NUL.
  write_text(dir / "nul.json", std::string("{\"name\": \"x\"}\0garbage", 22));
  r = run_lightguide("validate " + (dir / "nul.json").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("a NUL byte: this is not a JSON text file"), std::string::npos) << r.out;
  fs::create_symlink(dir / "out_loop", dir / "out_loop");
  r = run_lightguide("run " + floor_spec(dir, {"floor"}, 1000).string() + " -o " +
                     (dir / "out_loop").string() + " -q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find((dir / "out_loop").string() + ": cannot create the results folder"),
            std::string::npos) << r.out;
}

// Review findings: a checkpoint left by another run goes once this run commits; a folder from
// before manifests is still replaced as a whole (its summary.json names the files); a variant
// folder of an earlier comparison loses its summary.json before its new run, so a run that
// fails leaves no old summary posing as its own; variant names never leave DIR.
TEST(hardening, no_other_runs_files_survive_in_a_folder) {
  const fs::path dir = lg::test::fresh_dir("hardening", "stale");
  const fs::path out = dir / "out";
  const fs::path a = floor_spec(dir, {"floor"}, 400'000, "a.json");
  ASSERT_EQ(run_lightguide("run " + a.string() + " -o " + out.string() + " -q --stop-after 2").code, 130);
  ASSERT_TRUE(fs::exists(out / "checkpoint.lgck"));
  // Run b (sppm, a 48 x 48 camera: a 2 MB checkpoint, results files under 200 kB) is stopped
  // under a 1 MiB file-size limit: its results are written, its own checkpoint is not, and
  // run a's must not stay beside them to be resumed over them.
  json jb = json::parse(read_text(floor_spec(dir, {"floor"}, 1000, "b.json")));
  jb["sources"] = {{{"type", "lambertian_disc"}, {"flux_lm", 1000}, {"center", {0, 0, 100}},
                    {"normal", {0, 0, -1}}, {"radius", 20}}};
  jb["detectors"].push_back({{"id", "eye"}, {"type", "luminance_camera"}, {"position", {0, 0, 50}},
                             {"look_at", {0, 0, 100}}, {"fov_deg", 60}, {"pixels", {48, 48}}});
  jb["solver"] = {{"method", "sppm"}, {"passes", 8}, {"photons_per_pass", 2000}, {"seed", 3}};
  write_text(dir / "b.json", jb.dump());
  auto r = shell("ulimit -f 1024; $LG run " + (dir / "b.json").string() + " -o " + out.string() +
                 " -q --stop-after 1; echo rc=$?");
  EXPECT_NE(r.out.find("rc=130"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warning: no checkpoint written"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "eye.csv"));
  EXPECT_FALSE(fs::exists(out / "checkpoint.lgck")) << "run a's checkpoint beside run b's results";
  EXPECT_EQ(r.out.find("--resume"), std::string::npos) << r.out;

  // A folder without a manifest (older lightguide): the files its summary names are replaced.
  const fs::path old = dir / "old";
  ASSERT_EQ(run_lightguide("run " + floor_spec(dir, {"alpha", "beta"}, 2000, "c.json").string() +
                           " -o " + old.string() + " -q").code, 0);
  fs::remove(old / ".lightguide-files");
  ASSERT_EQ(run_lightguide("run " + floor_spec(dir, {"gamma"}, 2000, "d.json").string() + " -o " +
                           old.string() + " -q").code, 0);
  EXPECT_FALSE(fs::exists(old / "alpha.csv"));
  EXPECT_FALSE(fs::exists(old / "beta_profile.csv"));
  EXPECT_TRUE(fs::exists(old / "gamma.csv"));

  // Compare: variant "big" fails on its second comparison (a 400 x 400 map under a 2 MiB file
  // limit); its folder must not keep the first comparison's summary.json.
  json j = json::parse(read_text(floor_spec(dir, {"floor"}, 2000, "e.json")));
  j["variants"] = {{{"name", "big"}, {"set", {{"/sources/0/flux_lm", 500}}}}};
  write_text(dir / "cmp.json", j.dump());
  const fs::path cmp = dir / "cmp";
  ASSERT_EQ(run_lightguide("compare " + (dir / "cmp.json").string() + " -o " + cmp.string()).code, 0);
  ASSERT_TRUE(fs::exists(cmp / "big" / "summary.json"));
  j["variants"][0]["set"]["/detectors/0/cells"] = {400, 400};
  write_text(dir / "cmp.json", j.dump());
  r = shell("ulimit -f 2048; $LG compare " + (dir / "cmp.json").string() + " -o " + cmp.string() +
            "; echo rc=$?");
  EXPECT_NE(r.out.find("rc=1"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(cmp / "big" / "summary.json")) << "an old summary poses as the failed run's";
  EXPECT_NE(read_text(cmp / "comparison.csv").find("failed (exit 1)"), std::string::npos);

  // Variant names that would leave DIR or replace compare's own files.
  for (const char* name : {"..", ".", ".hidden", "report.html"}) {
    j["variants"][0]["name"] = name;
    write_text(dir / "bad.json", j.dump());
    r = run_lightguide("validate " + (dir / "bad.json").string());
    EXPECT_EQ(r.code, 2) << name << ": " << r.out;
    EXPECT_NE(r.out.find("/variants/0/name"), std::string::npos) << name << ": " << r.out;
  }
}
