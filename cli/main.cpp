// The lightguide command: a JSON design spec in, a results directory out.
//   lightguide run SPEC -o DIR [--photons N] [--seed S] [--threads T] [--quiet] [--csv-grid]
//   lightguide validate SPEC
//   lightguide mesh SPEC -o FILE [--detectors]   (cli/mesh_command.cpp)
//   lightguide compare SPEC... -o DIR             (cli/compare_command.cpp)
// Exit codes: 0 success, 1 runtime failure, 2 bad spec or bad arguments, 130 interrupted
// (SIGINT/SIGTERM; the results computed so far are written, marked "complete": false).
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "analysis/results.h"
#include "cli/compare_command.h"
#include "cli/mesh_command.h"
#include "cli/progress_bar.h"
#include "lightguide/design.h"

namespace {

constexpr int exit_spec_error = 2;

// Uniformity metrics per detector, value ± stderr, with pass/FAIL where a target is set.
void print_uniformity(const lg::run_report& rep) {
  std::printf("  %-20s", "uniformity");
  for (const char* m : lg::uniformity_metric_names) std::printf(" %19s", m);
  std::printf("\n");
  for (const auto& d : rep.detectors) {
    const auto& u = rep.summary["detectors"][d.id]["uniformity"];
    std::printf("  %-20s", d.id.c_str());
    for (const char* m : lg::uniformity_metric_names) {
      const auto& e = u[m];
      char cell[64];
      if (e["value"].is_null()) std::snprintf(cell, sizeof cell, "-");
      else
        std::snprintf(cell, sizeof cell, "%.3f±%.3f%s", e["value"].get<double>(),
                      e["stderr"].get<double>(),
                      e.contains("pass") ? (e["pass"].get<bool>() ? " ok" : " FAIL") : "");
      std::printf(" %19s", cell);
    }
    std::printf("\n");
    if (u.contains("warning"))
      std::printf("  %-20s warning: %s\n", "", u["warning"].get<std::string>().c_str());
  }
}
constexpr int exit_interrupted = 130;

// SIGINT/SIGTERM ask the solver to stop at the next photon chunk or pass; the results so far
// are written as usual, marked incomplete. A second signal ends the process at once.
std::atomic<bool> interrupted{false};

extern "C" void on_signal(int sig) {
  if (interrupted.exchange(true)) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

void print_table(const lg::run_record& r, const lg::run_report& rep, const std::string& dir) {
  const auto& L = rep.summary["ledger"];
  const std::string work = r.method == "path"
                               ? std::to_string(r.sppm->passes_done) + " passes"
                               : std::to_string(r.result.ledger.emitted) + " photons";
  std::printf("%s: %s, %s in %.2f s (%s)\n", r.spec_name.c_str(), r.method.c_str(), work.c_str(),
              r.result.seconds, r.result.complete ? "complete" : "INCOMPLETE");
  if (!L.is_null())
    std::printf("  emitted %.6g lm = detected %.6g + absorbed %.6g + escaped %.6g + terminated %.6g\n",
                L["emitted_lm"].get<double>(), L["detected_lm"].get<double>(),
                L["absorbed_lm"].get<double>(), L["escaped_lm"].get<double>(),
                L["terminated_lm"].get<double>());
  if (!rep.detectors.empty()) {
    std::printf("  %-20s %12s %18s %12s %12s %12s\n", "detector", "flux_lm", "efficiency",
                "mean_lux", "min_lux", "max_lux");
    for (const auto& d : rep.detectors)
      std::printf("  %-20s %12.5g %9.5f±%.5f %12.5g %12.5g %12.5g\n", d.id.c_str(), d.flux_lm.value,
                  d.efficiency.value, d.efficiency.stderr_, d.mean_lux, d.min_lux, d.max_lux);
    print_uniformity(rep);
  }
  for (const auto& c : rep.cameras)
    std::printf("  camera %-13s mean %.5g cd/m^2 (min %.5g, max %.5g) over %d x %d pixels\n",
                c.id.c_str(), c.mean_cd_m2, c.min_cd_m2, c.max_cd_m2, c.width, c.height);
  std::printf("results in %s\n", dir.c_str());
}

int run_command(const std::string& spec, const std::string& out, std::optional<uint64_t> photons,
                std::optional<uint64_t> seed, std::optional<int> threads, bool quiet,
                bool csv_grid) {
  lg::design d = lg::load_design(spec);  // spec errors surface before anything is written
  if (photons) {
    if (*photons < uint64_t(d.solver.batches))
      throw lg::spec_error(spec + ": --photons must be at least the batch count");
    d.solver.photons = *photons;
    // SPPM spreads the photons over its passes.
    auto& p = d.solver.sppm;
    p.photons_per_pass = std::max<uint64_t>(1, (*photons + uint64_t(p.passes) - 1) / uint64_t(p.passes));
  }
  if (seed) d.solver.seed = d.solver.sppm.seed = d.solver.path.seed = *seed;
  if (threads) d.solver.threads = d.solver.sppm.threads = d.solver.path.threads = *threads;

  lg::progress_bar bar(!quiet, d.solver.method == lg::solver_method::forward ? "photons" : "passes");
  lg::run_record rec;
  rec.spec_name = d.name;
  rec.spec_file = spec;
  rec.resolved_spec = d.resolved;
  rec.resolved_spec["solver"]["photons"] = d.solver.photons;
  rec.resolved_spec["solver"]["seed"] = d.solver.seed;
  rec.material_names = d.scn->material_names();
  for (const auto& m : d.scn->media()) rec.medium_names.push_back(m.name);
  rec.detectors = d.scn->detectors();
  rec.cameras = d.scn->cameras();
  rec.emitted_lm = d.scn->total_flux_lm();
  rec.seed = d.solver.seed;
  rec.threads = d.solver.threads;

  if (d.solver.method == lg::solver_method::forward) {
    rec.method = "forward";
    lg::trace_settings ts;
    ts.photons = d.solver.photons;
    ts.seed = d.solver.seed;
    ts.threads = d.solver.threads;
    ts.max_bounces = d.solver.max_bounces;
    ts.batches = d.solver.batches;
    ts.progress = [&](uint64_t done, uint64_t total) { bar.update(done, total); };
    ts.cancel = &interrupted;
    rec.result = lg::trace_photons(*d.scn, ts);
  } else if (d.solver.method == lg::solver_method::path) {
    rec.method = "path";
    lg::path_settings ps = d.solver.path;
    ps.progress = [&](int done, int total) { bar.update(uint64_t(done), uint64_t(total)); };
    ps.cancel = &interrupted;
    const lg::path_result pr = lg::run_path_tracer(*d.scn, ps);
    // Same shape as the SPPM output; cells of a path-traced detector are independent.
    lg::sppm_result as;
    as.passes_done = pr.passes_done;
    as.complete = pr.complete;
    as.seconds = pr.seconds;
    as.detectors = pr.detectors;
    as.cameras = pr.cameras;
    for (size_t i = 0; i < pr.detectors.size(); ++i) {
      const double cell_m2 = rec.detectors[i].cell_area_mm2() * 1e-6;
      double f = 0.0, var = 0.0;
      for (size_t k = 0; k < pr.detectors[i].value.size(); ++k) {
        f += pr.detectors[i].value[k] * cell_m2;
        var += std::pow(pr.detectors[i].stderr_[k] * cell_m2, 2);
      }
      as.detector_flux_lm.push_back(f);
      as.detector_flux_stderr_lm.push_back(std::sqrt(var));
    }
    as.photons.complete = pr.complete;
    as.photons.seconds = pr.seconds;
    as.photons.segments = pr.segments;
    as.photons.detectors.resize(rec.detectors.size());
    rec.sppm = std::move(as);
    rec.result = rec.sppm->photons;
  } else {
    rec.method = "sppm";
    lg::sppm_settings ss = d.solver.sppm;
    rec.resolved_spec["solver"]["photons_per_pass"] = ss.photons_per_pass;
    ss.progress = [&](int done, int total) { bar.update(uint64_t(done), uint64_t(total)); };
    ss.cancel = &interrupted;
    rec.sppm = lg::run_sppm(*d.scn, ss);
    rec.result = rec.sppm->photons;
    rec.result.seconds = rec.sppm->seconds;
  }
  bar.finish();

  const lg::run_report rep = lg::reduce_run(rec);
  lg::write_results(out, rec, rep, {.csv_grid = csv_grid});
  if (interrupted.load()) {
    std::fprintf(stderr, "interrupted: wrote what was computed (\"complete\": false) to %s\n",
                 out.c_str());
    return exit_interrupted;
  }
  if (!quiet) print_table(rec, rep, out);
  else std::printf("results in %s\n", out.c_str());
  return 0;
}

int validate_command(const std::string& spec) {
  const lg::design d = lg::load_design(spec);
  std::printf("%s: valid (%zu materials, %zu objects, %zu triangles, %zu sources, %zu detectors)\n",
              spec.c_str(), d.scn->materials().size(), d.scn->objects().size(),
              d.scn->triangle_count(), d.scn->sources().size(), d.scn->detectors().size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lightguide: light-guide optical design and analysis"};
  app.require_subcommand(1);

  std::string spec, out;
  std::optional<uint64_t> photons, seed;
  std::optional<int> threads;
  bool quiet = false, csv_grid = false;
  auto* run = app.add_subcommand("run", "trace a design spec and write results");
  run->add_option("spec", spec, "design spec (JSON)")->required();
  run->add_option("-o,--output", out, "results directory")->required();
  run->add_option("--photons", photons, "photon count (overrides solver.photons)")
      ->check(CLI::Range(uint64_t(1), uint64_t(1'000'000'000'000)));
  run->add_option("--seed", seed, "random seed (overrides solver.seed)");
  run->add_option("--threads", threads, "worker threads, 0 = all cores")->check(CLI::Range(0, 1024));
  run->add_flag("-q,--quiet", quiet, "no progress bar or table");
  run->add_flag("--csv-grid", csv_grid, "also write ID_grid.csv (matrix form) per detector");

  auto* validate = app.add_subcommand("validate", "check a design spec without running it");
  validate->add_option("spec", spec, "design spec (JSON)")->required();
  const lg::mesh_subcommand mesh = lg::add_mesh_command(app);
  const lg::compare_subcommand compare = lg::add_compare_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : exit_spec_error;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (*run) return run_command(spec, out, photons, seed, threads, quiet, csv_grid);
    if (mesh.app->parsed()) return mesh.run();
    if (compare.app->parsed()) return compare.run();
    return validate_command(spec);
  } catch (const lg::spec_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_spec_error;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
