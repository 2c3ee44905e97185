// The lightguide command end to end: every bundled example runs, results are complete and
// consistent, bad specs exit 2 and write nothing, and thread count does not change results.
#include <gtest/gtest.h>

#include "tests/cli/cli_run.h"
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using lg::test::command_result;

command_result run(const std::string& args) { return lg::test::run_lightguide(args); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lightguide_cli_test_" + name);
  fs::remove_all(d);
  return d;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> examples() {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(LIGHTGUIDE_EXAMPLES))
    if (e.path().extension() == ".json") v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// Results are written into a staging folder (".staging-XXXXXX") under temporary names
// (".NAME.tmp-...") and moved into place: none may be left in the directory; the only hidden
// files are the lock and the list of the run's files (cli/output_dir.h).
void expect_no_temporaries(const fs::path& dir) {
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    EXPECT_EQ(n.find(".tmp"), std::string::npos) << e.path();
    EXPECT_EQ(n.find(".partial."), std::string::npos) << e.path();
    if (n == ".lightguide.lock" || n == ".lightguide-files") continue;
    EXPECT_NE(n[0], '.') << e.path();
    ++files;
  }
  EXPECT_GE(files, 3u) << dir << ": summary.json, report.html and timing.json at least";
}

class example_run : public ::testing::TestWithParam<fs::path> {};

TEST_P(example_run, runs_with_closed_ledger_and_complete_outputs) {
  const fs::path spec = GetParam();
  const fs::path out = fresh_dir(spec.stem().string());
  const auto r = run("run " + spec.string() + " -o " + out.string() + " --photons 40000 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  const json s = read_json(out / "summary.json");
  EXPECT_TRUE(s["complete"].get<bool>());
  const json& L = s["ledger"];
  EXPECT_TRUE(L["closes"].get<bool>());
  const double emitted = L["emitted_lm"];
  const double sum = L["detected_lm"].get<double>() + L["absorbed_lm"].get<double>() +
                     L["escaped_lm"].get<double>() + L["returned_lm"].get<double>() +
                     L["terminated_lm"].get<double>();
  EXPECT_NEAR(sum, emitted, 1e-9 * emitted);
  ASSERT_FALSE(s["detectors"].empty() && s["cameras"].empty());
  for (const auto& [id, c] : s["cameras"].items()) {
    for (const char* ext : {".csv", ".exr", ".png"})
      EXPECT_TRUE(fs::exists(out / (id + ext))) << id << ext;
    EXPECT_GE(c["min_cd_m2"].get<double>(), 0.0);
    EXPECT_LE(c["min_cd_m2"].get<double>(), c["mean_cd_m2"].get<double>());
    EXPECT_LE(c["mean_cd_m2"].get<double>(), c["max_cd_m2"].get<double>());
    std::istringstream csv(read_text(out / (id + ".csv")));
    std::string line;
    int rows = 0;
    while (std::getline(csv, line))
      if (!line.empty() && line[0] != '#' && line.rfind("px,", 0) != 0) ++rows;
    EXPECT_EQ(rows, c["pixels"][0].get<int>() * c["pixels"][1].get<int>());
  }
  for (const auto& [id, d] : s["detectors"].items()) {
    EXPECT_TRUE(fs::exists(out / (id + ".csv"))) << id;
    EXPECT_TRUE(fs::exists(out / (id + ".exr"))) << id;
    EXPECT_GE(d["efficiency"].get<double>(), 0.0);
    EXPECT_LE(d["min_lux"].get<double>(), d["mean_lux"].get<double>());
    EXPECT_LE(d["mean_lux"].get<double>(), d["max_lux"].get<double>());
    // The CSV has one row per cell and its mean matches the summary.
    std::istringstream csv(read_text(out / (id + ".csv")));
    std::string line;
    int rows = 0;
    double total = 0.0;
    bool header = false;
    while (std::getline(csv, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (!header) {
        EXPECT_EQ(line, "x_mm,y_mm,illuminance_lux,stderr_lux,bias_lux,error_lux");
        header = true;
        continue;
      }
      double x, y, e, se, bias, err;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &x, &y, &e, &se, &bias, &err), 6) << line;
      EXPECT_GE(se, 0.0);
      // The bound covers at least the noise and the estimated bias.
      EXPECT_GE(err, std::abs(bias)) << line;
      EXPECT_GE(err, se) << line;
      total += e;
      ++rows;
    }
    const int cells = d["cells"][0].get<int>() * d["cells"][1].get<int>();
    EXPECT_EQ(rows, cells);
    EXPECT_NEAR(total / rows, d["mean_lux"].get<double>(), 1e-6 * (1.0 + d["mean_lux"].get<double>()));
  }
  expect_no_temporaries(out);
}

INSTANTIATE_TEST_SUITE_P(examples, example_run, ::testing::ValuesIn(examples()),
                         [](const auto& info) {
                           std::string n = info.param.stem().string();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(cli, thread_count_does_not_change_results) {
  const fs::path spec = fs::path(LIGHTGUIDE_EXAMPLES) / "pmma_rod_led.json";
  const fs::path a = fresh_dir("t1");
  ASSERT_EQ(run("run " + spec.string() + " -o " + a.string() + " --photons 30000 --threads 1 -q").code, 0);
  for (const char* threads : {"2", "3", "7"}) {
    const fs::path b = fresh_dir(std::string("t") + threads);
    ASSERT_EQ(run("run " + spec.string() + " -o " + b.string() + " --photons 30000 --threads " +
                  threads + " -q").code, 0);
    // Byte-identical: timings live in timing.json, not in the summary.
    EXPECT_EQ(read_text(a / "summary.json"), read_text(b / "summary.json")) << threads << " threads";
    EXPECT_EQ(read_text(a / "exit.csv"), read_text(b / "exit.csv")) << threads << " threads";
  }
}

// Starts the command, sends `sig` after `delay_ms`, returns its exit status.
int run_and_signal(const std::vector<std::string>& args, int sig, int delay_ms) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string exe = LIGHTGUIDE_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  usleep(useconds_t(delay_ms) * 1000);
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

struct interrupted {
  const char* name;
  const char* example;
  json solver;
  int sig, delay_ms;
};

void expect_interrupted_run_is_complete_false(const interrupted& run_case) {
  const std::string method = run_case.name;
  const fs::path dir = fresh_dir(std::string("interrupt_") + method);
  fs::create_directories(dir);
  json j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / run_case.example);
  j["solver"] = run_case.solver;
  std::ofstream(dir / "spec.json") << j.dump();
  const fs::path out = dir / "results";
  EXPECT_EQ(run_and_signal({"run", (dir / "spec.json").string(), "-o", out.string(), "-q"}, run_case.sig,
                           run_case.delay_ms), 130)
      << method;
  const json s = read_json(out / "summary.json");
  EXPECT_FALSE(s["complete"].get<bool>()) << method;
  EXPECT_TRUE(s["ledger"]["closes"].get<bool>()) << method;
  EXPECT_GT(s["photons"].get<uint64_t>(), 0u) << method;
  if (method == "camera") {
    for (const char* f : {"eye.csv", "eye.exr", "eye.png"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  } else {
    EXPECT_TRUE(fs::exists(out / "exit.csv")) << method;
  }
  // No temporary files are left behind.
  expect_no_temporaries(out);
}

TEST(cli, interrupted_run_writes_complete_false_results_and_exits_130) {
  expect_interrupted_run_is_complete_false(
      {"forward", "pmma_rod_led.json", {{"method", "forward"}, {"photons", 2'000'000'000}}, SIGINT, 1500});
  expect_interrupted_run_is_complete_false(
      {"sppm", "pmma_rod_led.json", {{"method", "sppm"}, {"passes", 100000}, {"photons_per_pass", 20000}},
       SIGTERM, 1500});
}

TEST(cli, interrupted_camera_run_writes_its_images_and_no_temporaries) {
  // A camera's EXR and PNG are written under .partial. names and renamed.
  expect_interrupted_run_is_complete_false(
      {"camera", "pmma_rod_viewer.json", {{"method", "sppm"}, {"passes", 100000}, {"photons_per_pass", 5000}},
       SIGINT, 1000});
}

TEST(cli, bad_spec_exits_2_names_pointer_and_writes_nothing) {
  const fs::path dir = fresh_dir("bad");
  fs::create_directories(dir);
  json j = read_json(fs::path(LIGHTGUIDE_EXAMPLES) / "point_over_plane.json");
  j["detectors"][0]["cells"] = {20, -1};
  std::ofstream(dir / "spec.json") << j.dump(2);
  const fs::path out = dir / "results";
  const auto r = run("run " + (dir / "spec.json").string() + " -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("spec.json: /detectors/0/cells/1: must be in [1, 4096], got -1"),
            std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));

  // Earlier results in the directory stay untouched by a failed run.
  fs::create_directories(out);
  std::ofstream(out / "summary.json") << "previous";
  EXPECT_EQ(run("run " + (dir / "spec.json").string() + " -o " + out.string()).code, 2);
  EXPECT_EQ(read_text(out / "summary.json"), "previous");

  std::ofstream(dir / "broken.json") << "{\n \"name\": \"x\"\n \"sources\": []\n}";
  const auto m = run("validate " + (dir / "broken.json").string());
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.out.find("broken.json:3:"), std::string::npos) << m.out;
  EXPECT_EQ(run("validate " + (dir / "nonexistent.json").string()).code, 2);
}

TEST(cli, validate_accepts_examples_and_usage_errors_exit_2) {
  std::vector<fs::path> specs = examples();
  // The benchmark scenes (examples/bench/, run by scripts) must stay valid too.
  for (const auto& e : fs::directory_iterator(fs::path(LIGHTGUIDE_EXAMPLES) / "bench"))
    if (e.path().extension() == ".json") specs.push_back(e.path());
  for (const auto& e : specs) {
    const auto r = run("validate " + e.string());
    EXPECT_EQ(r.code, 0) << e << r.out;
    EXPECT_NE(r.out.find("valid"), std::string::npos);
  }
  EXPECT_EQ(run("run").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

}  // namespace
