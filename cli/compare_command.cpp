#include "cli/compare_command.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "analysis/compare_report.h"
#include "analysis/results.h"
#include "analysis/uniformity.h"
#include "cli/child_run.h"
#include "cli/compare_table.h"
#include "cli/count_option.h"
#include "cli/output_dir.h"
#include "cli/progress_bar.h"
#include "cli/run_command.h"
#include "cli/signals.h"
#include "cli/variant_check.h"
#include "lightguide/design.h"

namespace lg {
namespace {

namespace fs = std::filesystem;

struct compare_options {
  std::vector<std::string> specs;
  std::string out;
  std::optional<uint64_t> photons, seed;
  std::optional<int> threads;
  bool quiet = false;                   // no progress lines or ranking table
  std::atomic<bool>* cancel = nullptr;  // set by SIGINT/SIGTERM

  bool cancelled() const { return cancel && cancel->load(); }
};

struct planned_run {
  std::string name;
  std::string spec;        // file the child runs
  std::string parameters;  // "pointer=value; ..." or the spec file
  nlohmann::json variant_spec;  // a variant's full spec, written to `spec` once DIR is locked
  std::vector<std::string> pointers;  // what the variant sets
};

// Runs `lightguide run` on one spec (cli/child_run.h: its own process group, killed with
// compare, a cancel passed on as one SIGTERM).
child_end run_child(const planned_run& p, const std::string& dir, const compare_options& o) {
  std::vector<std::string> args = {"run", p.spec, "-o", dir, "--quiet"};
  if (o.photons) args.insert(args.end(), {"--photons", std::to_string(*o.photons)});
  if (o.seed) args.insert(args.end(), {"--seed", std::to_string(*o.seed)});
  if (o.threads) args.insert(args.end(), {"--threads", std::to_string(*o.threads)});
  return run_lightguide_child(args, o.cancel);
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

// A number as summary.json has it (shortest round trip, so the CSV loses nothing); "" when
// undefined.
std::string num(const nlohmann::json& v) { return v.is_number() ? v.dump() : std::string(); }

// A parameter's value in its CSV cell: numbers as numbers, text unquoted (CSV-quoted only if
// it must be), true/false; "" when the run's spec has none there.
std::string parameter_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_field(v.get<std::string>());
  return v.dump();
}

// A folder name from a spec file's stem that a shell takes without quoting: characters other
// than [A-Za-z0-9._-] become '_'.
std::string shell_safe(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) && static_cast<unsigned char>(c) < 128) &&
        c != '.' && c != '_' && c != '-')
      c = '_';
  return s;
}

std::string folded(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<planned_run> plan(const compare_options& o) {
  std::vector<planned_run> runs;
  if (o.specs.size() == 1) {
    const std::string& spec = o.specs[0];
    const design d = load_design(spec);  // checks every variant pointer
    if (d.variants.size() < 2)
      throw spec_error(spec + ": /: has no variants or sweep to compare (or give several specs)");
    std::vector<json> specs = check_variants(d, o.photons);  // before any folder is made
    const fs::path base = fs::path(spec).parent_path();
    for (size_t k = 0; k < d.variants.size(); ++k) {
      const variant& v = d.variants[k];
      // The variant spec lives in DIR/<name>/: the files it names must not depend on where.
      json j = with_absolute_paths(std::move(specs[k]), base.empty() ? "." : base.string());
      const fs::path dir = fs::path(o.out) / v.name;
      std::string params;
      for (const auto& [ptr, value] : v.set) params += (params.empty() ? "" : "; ") + ptr + "=" + value.dump();
      std::vector<std::string> pointers;
      for (const auto& [ptr, _] : v.set) pointers.push_back(ptr);
      runs.push_back({v.name, (dir / "spec.json").string(), params, std::move(j), std::move(pointers)});
    }
  } else {
    for (const std::string& spec : o.specs) {
      design sd = load_design(spec);  // every spec error before any run
      if (o.photons) apply_photon_option(sd, *o.photons);
      // The stem names the run's folder in DIR: never ".", "..", hidden, or compare's files.
      // Shell-safe, and unique with letter case ignored (a case-insensitive file system would
      // put "A" and "a" in one folder); a clash gets -2, -3, ... in the order given.
      std::string stem = shell_safe(fs::path(spec).stem().string());
      const std::string lower = folded(stem);
      if (stem.empty() || stem[0] == '.' || stem[0] == '-' || lower == "comparison" ||
          lower == "report.html" || lower == "comparison.csv" || lower == "comparison.csv.json")
        stem = "spec-" + stem;
      std::string name = stem;
      for (int k = 2; std::any_of(runs.begin(), runs.end(),
                                  [&](auto& r) { return folded(r.name) == folded(name); });
           ++k)
        name = stem + "-" + std::to_string(k);
      runs.push_back({name, spec, spec, {}, {}});
    }
  }
  return runs;
}

int run_compare(const compare_options& o) {
  // Loading every variant can take long and writes nothing: a signal meanwhile ends compare at
  // once (cli/signals.h), and one just after it stops compare before any run, with nothing
  // committed, so an earlier comparison in DIR stays as it was.
  set_loading(true);
  const std::vector<planned_run> runs = plan(o);  // every spec error before anything is written
  set_loading(false);
  // DIR is locked for the whole comparison (cli/output_dir.h); each variant's run locks its
  // own DIR/<name>/. comparison.csv and report.html are staged and swapped in at the end.
  std::string holder = "lightguide compare";
  for (const std::string& spec : o.specs) holder += " " + spec;
  output_dir out = output_dir::open(o.out, holder + " -o " + o.out);
  if (o.cancelled()) {
    std::fprintf(stderr, "compare: interrupted before the first run; nothing was written\n");
    return exit_interrupted;
  }
  std::vector<std::string> variant_dirs;
  for (const planned_run& p : runs) {
    variant_dirs.push_back(p.name);
    if (p.variant_spec.is_null()) continue;
    const fs::path dir = fs::path(p.spec).parent_path();
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error(dir.string() + ": cannot create: " + ec.message());
    write_file_atomic(p.spec, p.variant_spec.dump(2) + "\n");
  }
  // A variant folder may hold an earlier comparison's run: its summary.json (the run's commit
  // record) goes now, so that only a run of this comparison can put one there.
  for (const planned_run& p : runs) {
    std::error_code ec;
    fs::remove(fs::path(o.out) / p.name / "summary.json", ec);
  }
  struct row {
    const planned_run* run;
    std::string status;  // ok, interrupted, not run, failed (...)
    nlohmann::json summary = nlohmann::json::object();  // {} without results
    double seconds = NAN;
  };
  std::vector<row> rows;
  std::vector<std::string> detector_ids;  // union, in order of appearance
  for (const planned_run& p : runs) {
    row r{&p, "not run"};
    if (o.cancelled()) {
      rows.push_back(std::move(r));
      continue;
    }
    const std::string dir = (fs::path(o.out) / p.name).string();
    if (!o.quiet) std::fprintf(stderr, "compare: running %s\n", p.name.c_str());
    const child_end end = run_child(p, dir, o);
    // An interrupted child exits 130 after writing; one stopped before it could catch the
    // signal has nothing to show.
    if (end.code == 0) r.status = "ok";
    else if (end.code == exit_interrupted || (o.cancelled() && end.signal != 0)) r.status = "interrupted";
    else if (end.signal != 0) r.status = "failed (signal " + std::to_string(end.signal) + ")";
    else r.status = "failed (exit " + std::to_string(end.code) + ")";
    if (r.status == "ok" || (r.status == "interrupted" && fs::exists(fs::path(dir) / "summary.json"))) {
      try {
        r.summary = read_json(fs::path(dir) / "summary.json");
        r.seconds = read_json(fs::path(dir) / "timing.json")["seconds"].get<double>();
      } catch (const std::exception& e) {
        if (r.status == "ok") r.status = std::string("failed (results unreadable: ") + e.what() + ")";
        r.summary = nlohmann::json::object();
      }
    }
    if (r.status.rfind("failed", 0) == 0) {
      std::fprintf(stderr, "compare: %s %s; going on with the others\n", p.name.c_str(), r.status.c_str());
    }
    if (!r.summary.contains("detectors")) r.summary["detectors"] = nlohmann::json::object();
    for (const auto& [id, _] : r.summary["detectors"].items())
      if (std::find(detector_ids.begin(), detector_ids.end(), id) == detector_ids.end())
        detector_ids.push_back(id);
    rows.push_back(std::move(r));
  }

  // comparison.csv: header row first; a column per varied parameter (leaves of a structured
  // value get their own pointer, /detectors/0/center/2), each run's value from its own spec.
  std::vector<std::string> param_columns;
  std::vector<std::map<std::string, nlohmann::json>> param_values(rows.size());
  for (size_t k = 0; k < rows.size(); ++k)
    for (const planned_run& p : runs)
      for (const std::string& ptr : p.pointers) {
        const nlohmann::json& spec = rows[k].run->variant_spec;
        const nlohmann::json::json_pointer jp(ptr);
        if (!spec.contains(jp)) continue;
        const nlohmann::json& v = spec.at(jp);
        const nlohmann::json leaves =
            v.is_structured() && !v.empty() ? v.flatten() : nlohmann::json{{"", v}};
        for (const auto& [leaf, value] : leaves.items()) {
          const std::string col = ptr + leaf;
          if (std::find(param_columns.begin(), param_columns.end(), col) == param_columns.end())
            param_columns.push_back(col);
          param_values[k][col] = value;
        }
      }
  const bool by_spec = o.specs.size() > 1;  // separate specs: the file is the parameter
  nlohmann::json columns = nlohmann::json::array();
  const auto column = [&](const std::string& name, const nlohmann::json& unit, const std::string& meaning) {
    columns.push_back({{"name", name}, {"unit", unit}, {"meaning", meaning}});
  };
  column("name", nullptr, "the run, and its folder in this directory");
  if (by_spec) column("spec", nullptr, "the spec file the run read");
  for (const std::string& c : param_columns)
    column(c, nullptr, "the value at this JSON pointer of the run's spec (units as in the spec)");
  std::ostringstream csv;
  csv << "name";
  if (by_spec) csv << ",spec";
  for (const std::string& c : param_columns) csv << ',' << csv_field(c);
  for (const std::string& id : detector_ids) {
    csv << ',' << id << ":efficiency," << id << ":efficiency_stderr";
    column(id + ":efficiency", "1", "detector flux / emitted flux");
    column(id + ":efficiency_stderr", "1", "its Monte Carlo standard error");
    for (const char* m : uniformity_metric_names) {
      csv << ',' << id << ':' << m << ',' << id << ':' << m << "_stderr";
      column(id + ":" + m, "1", std::string("uniformity metric ") + m + ", as in summary.json");
      column(id + ":" + m + "_stderr", "1", "its Monte Carlo standard error");
    }
    csv << ',' << id << ":pass";
    column(id + ":pass", nullptr, "true when every uniformity target is met; empty without targets");
  }
  csv << ",runtime_s,status\n";
  column("runtime_s", "s", "wall time of the run");
  column("status", nullptr, "ok, interrupted (results so far), not run, or failed (exit N / signal N)");
  for (size_t k = 0; k < rows.size(); ++k) {
    const row& r = rows[k];
    csv << csv_field(r.run->name);
    if (by_spec) csv << ',' << csv_field(r.run->spec);
    for (const std::string& c : param_columns)
      csv << ',' << (param_values[k].count(c) ? parameter_cell(param_values[k][c]) : std::string());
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
    csv << ',' << (std::isnan(r.seconds) ? std::string() : num(r.seconds)) << ',' << csv_field(r.status) << '\n';
  }
  const nlohmann::json sidecar = {
      {"file", "comparison.csv"},
      {"title", "lightguide compare: " + std::to_string(rows.size()) + " runs"},
      {"header_row", 1},
      {"empty_cell", "a value the run does not have (not run, failed, undefined statistic)"},
      {"columns", columns},
      {"specs", o.specs}};
  const fs::path staged = out.stage();
  write_file_atomic((staged / "comparison.csv").string(), csv.str());
  write_file_atomic((staged / "comparison.csv.json").string(), sidecar.dump(2) + "\n");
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
    compare_entry e{r.run->name, r.run->parameters, r.summary, r.seconds, {}, r.status, {}};
    for (const std::string& ptr : r.run->pointers) {  // the sweep axes of the page
      const nlohmann::json::json_pointer jp(ptr);
      if (r.run->variant_spec.contains(jp)) e.set.push_back({ptr, r.run->variant_spec.at(jp)});
    }
    for (const auto& [id, d] : r.summary["detectors"].items())
      if (d.contains("cells")) try {
          e.maps[id] = read_grid_csv((fs::path(o.out) / r.run->name / (id + ".csv")).string(),
                                     d["cells"][0].get<int>(), d["cells"][1].get<int>());
        } catch (const std::exception& x) {  // an interrupted run may lack it: the page goes on
          std::fprintf(stderr, "compare: %s: no map of %s: %s\n", r.run->name.c_str(), id.c_str(), x.what());
        }
    entries.push_back(std::move(e));
  }
  const std::string title = o.specs.size() == 1 && !rows.empty()
                                ? rows[0].summary.value("name", fs::path(o.specs[0]).stem().string())
                                : "comparison of " + std::to_string(rows.size()) + " specs";
  write_file_atomic((staged / "report.html").string(),
                    compare_report_html(title, entries, rank, detector_ids));
  out.commit(variant_dirs);
  for (const std::string& k : out.kept()) std::fprintf(stderr, "compare: %s\n", k.c_str());

  if (!o.quiet) {
    const int width = terminal_columns();
    print_wrapped_text(stdout, "ranked by efficiency on detector '" + key + "'", width);
    std::vector<std::vector<std::string>> table = {
        {"rank", "variant", "efficiency", "min_over_max", "cv", "pass", "runtime_s", "status"}};
    for (size_t k = 0; k < order.size(); ++k) {
      const row& r = *order[k];
      const auto& dets = r.summary["detectors"];
      const auto pm = [](const nlohmann::json& v, const nlohmann::json& e) {
        if (!v.is_number()) return std::string("-");
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.4f +- %.4f", v.get<double>(), e.is_number() ? e.get<double>() : 0.0);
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
      char seconds[32] = "-";
      if (!std::isnan(r.seconds)) std::snprintf(seconds, sizeof seconds, "%.2f", r.seconds);
      table.push_back({std::to_string(k + 1), r.run->name, e, u, cv, pass, seconds, r.status});
    }
    print_ranking(table, width);
    print_wrapped(stdout, {"comparison", "in", (fs::path(o.out) / "comparison.csv").string(), "and",
                           (fs::path(o.out) / "report.html").string()}, width);
    std::fflush(stdout);
  }
  if (o.cancelled()) {
    std::fprintf(stderr, "compare: interrupted; the comparison holds what finished\n");
    return exit_interrupted;
  }
  // Failed, or a child interrupted on its own (a signal sent to it alone).
  const auto bad = std::count_if(rows.begin(), rows.end(), [](const row& r) { return r.status != "ok"; });
  if (bad > 0) {
    std::fprintf(stderr, "compare: %zu of %zu runs failed or are incomplete (see the status column)\n",
                 size_t(bad), rows.size());
    return 1;
  }
  return 0;
}

}  // namespace

compare_subcommand add_compare_command(CLI::App& parent, std::atomic<bool>* cancel) {
  auto o = std::make_shared<compare_options>();
  o->cancel = cancel;
  CLI::App* app = parent.add_subcommand("compare", "run the variants of a spec, or several specs, and compare");
  app->add_option("specs", o->specs, "design spec with variants/sweep, or several specs")->required();
  app->add_option("-o,--output", o->out, "results directory (one sub-directory per variant)")->required();
  add_count(app, "--photons", o->photons, 1, 1'000'000'000'000, "photon count for every run (1e6 form too)");
  add_count(app, "--seed", o->seed, 0, uint64_t(INT64_MAX), "random seed for every run");
  add_count(app, "--threads", o->threads, 0, 1024, "worker threads per run, 0 = all cores");
  app->add_flag("-q,--quiet", o->quiet, "no progress lines or ranking table (errors and warnings stay)");
  return {app, [o] { return run_compare(*o); }};
}

}  // namespace lg
