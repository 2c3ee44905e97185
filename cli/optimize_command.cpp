// lightguide optimize: the pattern optimiser (cli/optimize_command.h). Options:
//   SPEC          path     -        design spec with an "optimize" block (cli/optimize_spec.cpp)
//   -o DIR        path     -        results folder
//   --photons N   count    solver   photons per run (every run the same)
//   --threads T   count    all      worker threads per run
//   --quiet       flag     off      no progress lines
//   --resume DIR  path     -        continue an optimisation in DIR from its history (the spec
//                                   it started with; SPEC and -o not given)
#include "cli/optimize_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "analysis/html_text.h"
#include "analysis/results.h"
#include "analysis/svg_chart.h"
#include "cli/count_option.h"
#include "cli/optimize_history.h"
#include "cli/optimize_maps.h"
#include "cli/optimize_pattern.h"
#include "cli/optimize_run.h"
#include "cli/optimize_combined.h"
#include "cli/optimize_scalar.h"
#include "cli/optimize_spec.h"
#include "cli/output_dir.h"
#include "cli/pattern_update.h"
#include "cli/run_command.h"
#include "cli/signals.h"
#include "core/input_file.h"
#include "lightguide/design.h"

namespace lg {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct optimize_options {
  std::string spec, out, resume;
  std::optional<uint64_t> photons;
  std::optional<int> threads;
  bool quiet = false;
  std::atomic<bool>* cancel = nullptr;
  bool cancelled() const { return cancel && cancel->load(); }
};

struct history_row {
  int run = 0;
  std::vector<double> density;
  double metric = NAN, metric_se = NAN, eff = NAN, eff_se = NAN;
  bool feasible = false;
};

std::string run_name(int k) { return optimize_run_name(k); }
std::string num(double v) { return optimize_number(v); }
bool better(const optimize_settings& s, double a, double b) { return optimize_better(s.maximize, a, b); }


std::string history_csv(const plan& p, const std::vector<history_row>& rows) {
  std::ostringstream o;
  o << "run";
  for (int i = 0; i < p.s.zones; ++i) o << ",zone_" << i;
  o << ",metric,metric_stderr,efficiency,efficiency_stderr,feasible\n";
  for (const history_row& r : rows) {
    o << r.run;
    for (double d : r.density) o << ',' << num(d);
    o << ',' << num(r.metric) << ',' << num(r.metric_se) << ',' << num(r.eff) << ',' << num(r.eff_se) << ','
      << (r.feasible ? "true" : "false") << '\n';
  }
  return o.str();
}

std::string history_header(const plan& p) {
  const std::string csv = history_csv(p, {});
  return csv.substr(0, csv.find('\n'));
}

// Read back for --resume (cli/optimize_history.h: every cell checked, runs numbered in order).
std::vector<history_row> read_history(const fs::path& file, const plan& p) {
  const history_rows h(file.string(), history_header(p));
  const size_t z = size_t(p.s.zones);
  std::vector<history_row> rows;
  for (size_t k = 0; k < h.size(); ++k) {
    history_row r;
    r.run = h.run(k);
    for (size_t i = 0; i < z; ++i) {
      r.density.push_back(h.number(k, 1 + i));
      if (!(r.density.back() > 0.0)) throw spec_error(file.string() + ": run " + std::to_string(k) + ": zone_" +
                                                      std::to_string(i) + " must be a density > 0 (a damaged history)");
    }
    r.metric = h.number(k, z + 1);
    r.metric_se = h.number(k, z + 2);
    r.eff = h.number(k, z + 3);
    r.eff_se = h.number(k, z + 4);
    r.feasible = h.flag(k, z + 5);
    rows.push_back(r);
  }
  return rows;
}

int best_index(const plan& p, const std::vector<history_row>& rows, bool feasible_only) {
  int b = -1;
  for (size_t k = 0; k < rows.size(); ++k)
    if ((!feasible_only || rows[k].feasible) && (b < 0 || better(p.s, rows[k].metric, rows[size_t(b)].metric)))
      b = int(k);
  return b;
}

std::string report_html(const plan& p, const std::vector<history_row>& rows, int best, const fs::path& dir) {
  std::ostringstream o;
  const std::string title = "lightguide optimize: " + p.spec.value("name", std::string("spec"));
  o << html_page_head(title) << "<h1>" << html_escape(title) << "</h1>\n";
  o << "<p>" << (p.s.maximize ? "maximise " : "minimise ") << html_escape(p.s.metric) << " on detector "
    << html_escape(p.s.detector) << " over z = " << html_number(p.region.first) << " to "
    << html_number(p.region.second) << " mm; " << rows.size() << " runs; ";
  if (best >= 0)
    o << "best run " << rows[size_t(best)].run << ": " << html_escape(p.s.metric) << " "
      << html_number(rows[size_t(best)].metric) << " &plusmn; " << html_number(rows[size_t(best)].metric_se)
      << ", efficiency " << html_number(rows[size_t(best)].eff) << (rows[size_t(best)].feasible ? "" : " (no run met the constraints)");
  o << "</p>\n";
  chart_series m{p.s.metric, {}, {}, {}, true}, e{"efficiency", {}, {}, {}, true};
  for (const history_row& r : rows) {
    m.x.push_back(r.run), m.y.push_back(r.metric), m.error.push_back(std::isfinite(r.metric_se) ? r.metric_se : 0.0);
    e.x.push_back(r.run), e.y.push_back(r.eff), e.error.push_back(std::isfinite(r.eff_se) ? r.eff_se : 0.0);
  }
  svg_line_chart(o, "convergence: " + p.s.metric + " per run", "run", p.s.metric, {m});
  svg_line_chart(o, "efficiency per run", "run", "efficiency", {e});
  std::vector<chart_series> prof;
  for (const auto& [label, k] : {std::make_pair(std::string("initial (run 0)"), 0), std::make_pair(std::string("best"), best)}) {
    if (k < 0 || size_t(k) >= rows.size()) continue;
    try {
      chart_series c{label == "best" ? "best (run " + std::to_string(rows[size_t(k)].run) + ")" : label, {}, {}, {}, false};
      for (const profile_point& q : read_profile(dir / run_name(rows[size_t(k)].run), p.s.detector, p.axis))
        c.x.push_back(q.z), c.y.push_back(q.value), c.error.push_back(std::isfinite(q.stderr_) ? q.stderr_ : 0.0);
      prof.push_back(c);
    } catch (const std::exception&) {  // a run interrupted before its profile: left out
    }
  }
  if (!prof.empty()) svg_line_chart(o, "emission profile along the guide: initial vs best", "z along the guide (mm)", "illuminance (lux)", prof);
  if (best >= 0)
    optimize_maps_html(o, p.s.detector, {{"initial (" + run_name(rows[0].run) + ")", dir / run_name(rows[0].run)},
                                         {"best (" + run_name(rows[size_t(best)].run) + ")", dir / run_name(rows[size_t(best)].run)}});
  o << "<h2>history</h2>\n<table><tr><th>run</th><th>" << html_escape(p.s.metric) << "</th><th>efficiency</th><th>feasible</th></tr>\n";
  for (const history_row& r : rows)
    o << "<tr><td>" << r.run << "</td><td>" << html_number(r.metric) << " &plusmn; " << html_number(r.metric_se)
      << "</td><td>" << html_number(r.eff) << " &plusmn; " << html_number(r.eff_se) << "</td><td>"
      << (r.feasible ? "yes" : "no") << "</td></tr>\n";
  o << "</table>\n</body>\n</html>\n";
  return o.str();
}

int run_optimize(const optimize_options& o) {
  set_loading(true);
  const bool resuming = !o.resume.empty();
  const std::string out = resuming ? o.resume : o.out;
  if (out.empty() || (!resuming && o.spec.empty())) throw spec_error("optimize needs SPEC and -o DIR, or --resume DIR");
  json spec, state = json::object();
  std::string file, base_dir;
  if (resuming) {
    // Checked whole (cli/optimize_history.h): a damaged or edited state is an error naming it.
    state = read_optimize_state(out);
    spec = state["spec"];
    file = state["spec_file"].get<std::string>();
    base_dir = state["base_dir"].get<std::string>();
  } else {
    // Read as every command reads its spec: a regular file up to 64 MiB (no FIFO, device or
    // folder), malformed JSON shown with its line and column.
    std::string text;
    try {
      text = read_input_file(o.spec, max_spec_bytes, "a spec file");
    } catch (const input_file_error& e) {
      throw spec_error(e.what());
    }
    spec = parse_spec_text(text, o.spec);
    file = o.spec;
    const fs::path parent = fs::path(o.spec).parent_path();
    base_dir = fs::absolute(parent.empty() ? fs::path(".") : parent).string();
  }
  const json base = base_spec(spec, base_dir);
  design d = load_design_from_text(base.dump(), file, base_dir);
  const optimize_settings s = read_optimize_settings(spec, file, d);
  // Photons per run: the command line, else what the resumed optimisation used (0: the spec's).
  const uint64_t photons = o.photons ? *o.photons : state.value("photons", uint64_t(0));
  // The most photons a run will trace (scalar and combined modes double them), held to the
  // ray files' count rule before the first run.
  if (photons || (!s.parameters.empty() && s.photon_doublings > 0)) {
    const uint64_t n0 = first_photons(photons, d.resolved);
    if (n0 > 0) apply_photon_option(d, s.parameters.empty() ? n0 : n0 << s.photon_doublings);
  }
  json saved;
  if (resuming) {
    check_optimize_inputs(state, d, out);  // a changed mesh, photometric or ray file mixes runs
    saved = state;
  } else {
    saved = optimize_state(spec, file, base_dir, photons, d);
  }
  if (!s.pattern) {
    scalar_job job{spec, file, base_dir, base, s, d.resolved, photons, o.threads, o.quiet, o.cancel, out, resuming, saved};
    check_scalar_job(job);  // before the folder: a bad block leaves no outputs
    set_loading(false);
    output_dir dir = output_dir::open(out, "lightguide optimize " + file + " -o " + out);
    if (o.cancelled()) return exit_interrupted;
    return run_scalar_optimize(job, dir);
  }
  const plan p = make_plan(spec, file, base_dir, base, d, s);
  if (!s.parameters.empty()) {
    combined_job job{p, d.resolved, photons, o.threads, o.quiet, o.cancel, out, resuming, saved};
    check_combined_job(job);  // before the folder: a bad block leaves no outputs
    set_loading(false);
    output_dir dir = output_dir::open(out, "lightguide optimize " + file + " -o " + out);
    if (o.cancelled()) return exit_interrupted;
    return run_combined_optimize(job, dir);
  }
  set_loading(false);
  output_dir dir = output_dir::open(out, "lightguide optimize " + file + " -o " + out);
  if (o.cancelled()) return exit_interrupted;

  std::vector<history_row> rows;
  std::vector<double> density = p.initial;
  if (resuming) {
    rows = read_history(fs::path(out) / "history.csv", p);
    if (!rows.empty()) {
      // The next step from the last finished run, as it would have been made.
      const history_row& last = rows.back();
      const zone_reading z = read_zones(read_profile(fs::path(out) / run_name(last.run), p.s.detector, p.axis),
                                        p.start, p.end, p.s.zones, p.region, p.s.target);
      density = update_zones(last.density, z, p.s.damping, p.s.noise_sigmas).density;
    }
  }
  bool converged = false, failed = false;
  std::string stop_reason;
  const auto commit = [&] {
    const fs::path staged = dir.stage();
    std::vector<std::string> runs;
    for (const history_row& r : rows) runs.push_back(run_name(r.run));
    write_file_atomic((staged / "history.csv").string(), history_csv(p, rows));
    write_file_atomic((staged / "optimize.json").string(), saved.dump(2) + "\n");
    int b = best_index(p, rows, true);
    if (b < 0) b = best_index(p, rows, false);
    if (b >= 0) write_file_atomic((staged / "best.json").string(), run_spec(p, rows[size_t(b)].density).dump(2) + "\n");
    write_file_atomic((staged / "report.html").string(), report_html(p, rows, b, fs::path(out)));
    dir.commit(runs);
  };

  while (int(rows.size()) < p.s.max_runs && !o.cancelled()) {
    const int k = rows.empty() ? 0 : rows.back().run + 1;
    const fs::path rd = fs::path(out) / run_name(k);
    const std::string why = run_into_folder(rd, run_spec(p, density), photons, o.threads, o.cancel);
    if (!why.empty()) {
      if (!o.cancelled()) {
        failed = true;
        stop_reason = why;
      }
      break;
    }
    // The run's numbers.
    const json summary = read_json_file(rd / "summary.json");
    const json& det = summary["detectors"][p.s.detector];
    const std::vector<profile_point> profile = read_profile(rd, p.s.detector, p.axis);
    const auto value_of = [&](const std::string& m) {
      return m == "profile_deviation" ? profile_deviation(profile, p.region, p.s.target) : summary_metric(det, m);
    };
    history_row r;
    r.run = k;
    r.density = density;
    std::tie(r.metric, r.metric_se) = value_of(p.s.metric);
    std::tie(r.eff, r.eff_se) = summary_metric(det, "efficiency");
    r.feasible = std::isfinite(r.metric) && meets_constraints(p.s, [&](const std::string& m) { return value_of(m).first; });
    rows.push_back(r);
    if (!o.quiet)
      std::fprintf(stderr, "optimize: %s: %s %.4g +- %.2g, efficiency %.4g +- %.2g%s\n", run_name(k).c_str(),
                   p.s.metric.c_str(), r.metric, r.metric_se, r.eff, r.eff_se, r.feasible ? "" : " (infeasible)");
    // The next pattern; none changing beyond the noise would repeat this run exactly.
    const zone_reading z = read_zones(profile, p.start, p.end, p.s.zones, p.region, p.s.target);
    const pattern_step step = update_zones(density, z, p.s.damping, p.s.noise_sigmas);
    commit();
    if (step.changed == 0) {
      converged = true;
      break;
    }
    const std::optional<std::vector<double>> next = fitting(p, density, step.density);
    if (!next) {
      stop_reason = "the next pattern's holes overlap even for a small step (fewer or smaller holes, or more zones)";
      break;
    }
    density = *next;
  }
  commit();

  const int bf = best_index(p, rows, true);
  if (!o.quiet) {
    if (converged) std::fprintf(stderr, "optimize: converged: no zone differs from the target beyond its noise\n");
    if (!stop_reason.empty()) std::fprintf(stderr, "optimize: stopped: %s\n", stop_reason.c_str());
    if (bf >= 0)
      std::printf("best: %s, %s %.4g +- %.2g, efficiency %.4g; results in %s\n", run_name(rows[size_t(bf)].run).c_str(),
                  p.s.metric.c_str(), rows[size_t(bf)].metric, rows[size_t(bf)].metric_se, rows[size_t(bf)].eff, out.c_str());
  }
  if (o.cancelled()) {
    std::fprintf(stderr, "optimize: interrupted; %s holds the %zu finished runs\n", out.c_str(), rows.size());
    return exit_interrupted;
  }
  if (failed) {
    std::fprintf(stderr, "optimize: %s\n", stop_reason.c_str());
    return 1;
  }
  if (bf < 0 && !rows.empty()) {
    std::fprintf(stderr, "optimize: no run met the constraints; best.json holds the best infeasible run\n");
    return 1;
  }
  return 0;
}

}  // namespace

optimize_subcommand add_optimize_command(CLI::App& parent, std::atomic<bool>* cancel) {
  auto o = std::make_shared<optimize_options>();
  o->cancel = cancel;
  CLI::App* app = parent.add_subcommand("optimize", "improve a design's hole pattern by its optimize block");
  auto* spec = app->add_option("spec", o->spec, "design spec with an optimize block");
  auto* out = app->add_option("-o,--output", o->out, "results directory (one run_NNN folder per run)")->type_name("DIR");
  auto* photons = add_count(app, "--photons", o->photons, 1, 1'000'000'000'000,
                            "photons per run (1e6 form too; not with --resume: it goes on with its own)");
  add_count(app, "--threads", o->threads, 0, 1024, "worker threads per run, 0 = all cores");
  app->add_flag("-q,--quiet", o->quiet, "no progress lines");
  app->add_option("--resume", o->resume, "continue the optimisation in DIR from its history")
      ->type_name("DIR")
      ->excludes(spec)
      ->excludes(out)
      ->excludes(photons);
  return {app, [o] { return run_optimize(*o); }};
}

}  // namespace lg
