#include "cli/compare_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "analysis/compare_report.h"
#include "analysis/results.h"
#include "analysis/uniformity.h"
#include "lightguide/design.h"

namespace lg {
namespace {

namespace fs = std::filesystem;

struct compare_options {
  std::vector<std::string> specs;
  std::string out;
  std::optional<uint64_t> photons, seed;
  std::optional<int> threads;
};

struct planned_run {
  std::string name;
  std::string spec;        // file the child runs
  std::string parameters;  // "pointer=value; ..." or the spec file
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw spec_error(path + ": cannot open the spec file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `lightguide run` on one spec; returns its exit code.
int run_child(const planned_run& p, const std::string& dir, const compare_options& o) {
  std::vector<std::string> args = {"/proc/self/exe", "run", p.spec, "-o", dir, "--quiet"};
  if (o.photons) args.insert(args.end(), {"--photons", std::to_string(*o.photons)});
  if (o.seed) args.insert(args.end(), {"--seed", std::to_string(*o.seed)});
  if (o.threads) args.insert(args.end(), {"--threads", std::to_string(*o.threads)});
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start a run: fork failed");
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // Keep the compare output readable: the child's "results in" line goes away.
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(1);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": missing");
  return nlohmann::json::parse(in);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string num(const nlohmann::json& v) {
  if (v.is_null()) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.8g", v.get<double>());
  return buf;
}

std::vector<planned_run> plan(const compare_options& o) {
  std::vector<planned_run> runs;
  if (o.specs.size() == 1) {
    const std::string& spec = o.specs[0];
    const design d = load_design(spec);  // checks every variant pointer
    if (d.variants.size() < 2)
      throw spec_error(spec + ": /: has no variants or sweep to compare (or give several specs)");
    const json raw = parse_spec_text(read_text(spec), spec);
    fs::path base = fs::path(spec).parent_path();
    base = fs::absolute(base.empty() ? fs::path(".") : base);
    for (const variant& v : d.variants) {
      json j = apply_variant(raw, v);
      // The variant spec lives in DIR/<name>/: mesh files must not depend on where it is.
      if (j.contains("geometry") && j["geometry"].is_array())
        for (auto& g : j["geometry"])
          if (g.is_object() && g.contains("file") && g["file"].is_string() &&
              fs::path(g["file"].get<std::string>()).is_relative())
            g["file"] = (base / g["file"].get<std::string>()).lexically_normal().string();
      const fs::path dir = fs::path(o.out) / v.name;
      fs::create_directories(dir);
      write_file_atomic((dir / "spec.json").string(), j.dump(2) + "\n");
      std::string params;
      for (const auto& [ptr, value] : v.set) params += (params.empty() ? "" : "; ") + ptr + "=" + value.dump();
      runs.push_back({v.name, (dir / "spec.json").string(), params});
    }
  } else {
    for (const std::string& spec : o.specs) {
      load_design(spec);  // every spec error before any run
      std::string name = fs::path(spec).stem().string();
      for (int k = 2; std::any_of(runs.begin(), runs.end(), [&](auto& r) { return r.name == name; }); ++k)
        name = fs::path(spec).stem().string() + "-" + std::to_string(k);
      runs.push_back({name, spec, spec});
    }
  }
  return runs;
}

int run_compare(const compare_options& o) {
  const std::vector<planned_run> runs = plan(o);
  struct row {
    const planned_run* run;
    nlohmann::json summary;
    double seconds;
  };
  std::vector<row> rows;
  std::vector<std::string> detector_ids;  // union, in order of appearance
  for (const planned_run& p : runs) {
    const std::string dir = (fs::path(o.out) / p.name).string();
    std::fprintf(stderr, "compare: running %s\n", p.name.c_str());
    const int code = run_child(p, dir, o);
    if (code != 0) {
      const std::string msg = p.name + ": lightguide run failed (exit " + std::to_string(code) + ")";
      if (code == 2) throw spec_error(msg);
      throw std::runtime_error(msg);
    }
    row r{&p, read_json(fs::path(dir) / "summary.json"),
          read_json(fs::path(dir) / "timing.json")["seconds"].get<double>()};
    for (const auto& [id, _] : r.summary["detectors"].items())
      if (std::find(detector_ids.begin(), detector_ids.end(), id) == detector_ids.end())
        detector_ids.push_back(id);
    rows.push_back(std::move(r));
  }

  // comparison.csv
  std::ostringstream csv;
  csv << "# lightguide compare: " << rows.size() << " runs; efficiency = detector flux / emitted flux;"
      << " uniformity metrics as in summary.json, *_stderr their Monte Carlo standard errors\n";
  csv << "name,parameters";
  for (const std::string& id : detector_ids) {
    csv << ',' << id << ":efficiency," << id << ":efficiency_stderr";
    for (const char* m : uniformity_metric_names) csv << ',' << id << ':' << m << ',' << id << ':' << m << "_stderr";
    csv << ',' << id << ":pass";
  }
  csv << ",runtime_s\n";
  for (const row& r : rows) {
    csv << csv_field(r.run->name) << ',' << csv_field(r.run->parameters);
    for (const std::string& id : detector_ids) {
      const auto& dets = r.summary["detectors"];
      if (!dets.contains(id)) {
        csv << std::string(3 + 2 * uniformity_metric_count, ',');
        continue;
      }
      const auto& d = dets[id];
      csv << ',' << num(d["efficiency"]) << ',' << num(d["efficiency_stderr"]);
      for (const char* m : uniformity_metric_names)
        csv << ',' << num(d["uniformity"][m]["value"]) << ',' << num(d["uniformity"][m]["stderr"]);
      csv << ',' << (d["uniformity"].contains("pass") ? (d["uniformity"]["pass"].get<bool>() ? "true" : "false") : "");
    }
    csv << ',' << num(r.seconds) << '\n';
  }
  write_file_atomic((fs::path(o.out) / "comparison.csv").string(), csv.str());

  // Ranked table on the first detector's efficiency.
  const std::string key = detector_ids.empty() ? "" : detector_ids[0];
  const auto eff = [&](const row& r) {
    const auto& d = r.summary["detectors"];
    return d.contains(key) && d[key]["efficiency"].is_number() ? d[key]["efficiency"].get<double>() : -1.0;
  };
  std::vector<size_t> rank(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) rank[k] = k;
  std::stable_sort(rank.begin(), rank.end(), [&](size_t a, size_t b) { return eff(rows[a]) > eff(rows[b]); });
  std::vector<const row*> order;
  for (size_t k : rank) order.push_back(&rows[k]);

  // report.html: the variants side by side, maps read back from each run's ID.csv.
  std::vector<compare_entry> entries;
  for (const row& r : rows) {
    compare_entry e{r.run->name, r.run->parameters, r.summary, r.seconds, {}};
    for (const auto& [id, d] : r.summary["detectors"].items())
      if (d.contains("cells"))
        e.maps[id] = read_grid_csv((fs::path(o.out) / r.run->name / (id + ".csv")).string(),
                                   d["cells"][0].get<int>(), d["cells"][1].get<int>());
    entries.push_back(std::move(e));
  }
  const std::string title = o.specs.size() == 1 && !rows.empty()
                                ? rows[0].summary.value("name", fs::path(o.specs[0]).stem().string())
                                : "comparison of " + std::to_string(rows.size()) + " specs";
  write_file_atomic((fs::path(o.out) / "report.html").string(),
                    compare_report_html(title, entries, rank, detector_ids));

  std::printf("ranked by efficiency on detector '%s'\n", key.c_str());
  std::printf("  %4s %-28s %20s %20s %20s %5s %9s\n", "rank", "variant", "efficiency", "min_over_max",
              "cv", "pass", "runtime_s");
  for (size_t k = 0; k < order.size(); ++k) {
    const row& r = *order[k];
    const auto& dets = r.summary["detectors"];
    const auto pm = [](const nlohmann::json& v, const nlohmann::json& e) {
      if (v.is_null()) return std::string("-");
      char buf[48];
      std::snprintf(buf, sizeof buf, "%.4f +- %.4f", v.get<double>(), e.is_null() ? 0.0 : e.get<double>());
      return std::string(buf);
    };
    std::string e = "-", u = "-", cv = "-", pass = "";
    if (dets.contains(key)) {
      const auto& d = dets[key];
      e = pm(d["efficiency"], d["efficiency_stderr"]);
      u = pm(d["uniformity"]["min_over_max"]["value"], d["uniformity"]["min_over_max"]["stderr"]);
      cv = pm(d["uniformity"]["cv"]["value"], d["uniformity"]["cv"]["stderr"]);
      if (d["uniformity"].contains("pass")) pass = d["uniformity"]["pass"].get<bool>() ? "yes" : "NO";
    }
    std::printf("  %4zu %-28s %20s %20s %20s %5s %9.2f\n", k + 1, r.run->name.c_str(), e.c_str(),
                u.c_str(), cv.c_str(), pass.c_str(), r.seconds);
  }
  std::printf("comparison in %s and %s\n", (fs::path(o.out) / "comparison.csv").string().c_str(),
              (fs::path(o.out) / "report.html").string().c_str());
  return 0;
}

}  // namespace

compare_subcommand add_compare_command(CLI::App& parent) {
  auto o = std::make_shared<compare_options>();
  CLI::App* app = parent.add_subcommand("compare", "run the variants of a spec, or several specs, and compare");
  app->add_option("specs", o->specs, "design spec with variants/sweep, or several specs")->required();
  app->add_option("-o,--output", o->out, "results directory (one sub-directory per variant)")->required();
  app->add_option("--photons", o->photons, "photon count for every run")
      ->check(CLI::Range(uint64_t(1), uint64_t(1'000'000'000'000)));
  app->add_option("--seed", o->seed, "random seed for every run");
  app->add_option("--threads", o->threads, "worker threads per run, 0 = all cores")->check(CLI::Range(0, 1024));
  return {app, [o] { return run_compare(*o); }};
}

}  // namespace lg
