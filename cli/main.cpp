// The lightguide command: a JSON design spec in, a results directory out.
//   lightguide run SPEC -o DIR [--photons N] [--seed S] [--threads T] [--quiet] [--csv-grid]
//                  [--checkpoint-every N]                          (cli/run_command.cpp)
//   lightguide run --resume DIR [--threads T] [--quiet]
//   lightguide validate SPEC
//   lightguide mesh SPEC -o FILE [--detectors]   (cli/mesh_command.cpp)
//   lightguide compare SPEC... -o DIR             (cli/compare_command.cpp)
// Exit codes: 0 success, 1 runtime failure, 2 bad spec or bad arguments, 130 interrupted
// (SIGINT/SIGTERM; the results computed so far are written, marked "complete": false;
// cli/signals.h).
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/compare_command.h"
#include "cli/mesh_command.h"
#include "cli/run_command.h"
#include "cli/signals.h"
#include "cli/variant_check.h"
#include "core/checkpoint.h"
#include "lightguide/design.h"

namespace {

int validate_command(const std::string& spec) {
  const lg::design d = lg::load_design(spec);
  lg::check_variants(d);  // every variant as a full spec, as compare does before running
  for (const std::string& w : d.warnings) std::fprintf(stderr, "warning: %s: %s\n", spec.c_str(), w.c_str());
  std::printf("%s: valid (%zu materials, %zu objects, %zu triangles, %zu sources, %zu detectors)\n",
              spec.c_str(), d.scn->materials().size(), d.scn->objects().size(),
              d.scn->triangle_count(), d.scn->sources().size(), d.scn->detectors().size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lightguide: light-guide optical design and analysis"};
  app.require_subcommand(1);

  std::string spec;
  lg::run_options ro;
  ro.cancel = &lg::interrupted();
  auto* run = app.add_subcommand("run", "trace a design spec and write results");
  auto* spec_opt = run->add_option("spec", ro.spec, "design spec (JSON)");
  run->add_option("-o,--output", ro.out, "results directory (with --resume: the run's own)");
  auto* photons_opt = run->add_option("--photons", ro.photons, "photon count (overrides solver.photons)")
      ->check(CLI::Range(uint64_t(1), uint64_t(1'000'000'000'000)));
  auto* seed_opt = run->add_option("--seed", ro.seed, "random seed (overrides solver.seed)");
  run->add_option("--threads", ro.threads, "worker threads, 0 = all cores")->check(CLI::Range(0, 1024));
  run->add_flag("-q,--quiet", ro.quiet, "no progress bar or table");
  run->add_flag("--csv-grid", ro.csv_grid, "also write ID_grid.csv (matrix form) per detector");
  run->add_option("--checkpoint-every", ro.checkpoint_every,
                  "save the solver state to DIR/checkpoint.lgck every N passes (forward tracer: "
                  "rounds of photons); interrupted runs always save it")
      ->check(CLI::Range(1, 1'000'000));
  auto* resume_opt = run->add_option("--resume", ro.resume,
                                     "continue the interrupted run in DIR (same spec, seed, photons)");
  run->add_option("--stop-after", ro.stop_after,
                  "stop as if interrupted once N passes (forward: rounds) are done; for testing")
      ->check(CLI::Range(1, 1'000'000));
  resume_opt->excludes(spec_opt)->excludes(photons_opt)->excludes(seed_opt);

  auto* validate = app.add_subcommand("validate", "check a design spec without running it");
  validate->add_option("spec", spec, "design spec (JSON)")->required();
  const lg::mesh_subcommand mesh = lg::add_mesh_command(app);
  const lg::compare_subcommand compare = lg::add_compare_command(app, &lg::interrupted());

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : lg::exit_spec_error;
  }

  lg::install_signal_handlers();
  // run, validate and mesh write nothing until they have loaded: a signal before then exits at
  // once (run_command switches this off when its output folder is set up). compare does not
  // load for long and must always reach its children.
  if (!compare.app->parsed()) lg::set_loading(true);
  try {
    if (*run) {
      if (ro.resume.empty() && (ro.spec.empty() || ro.out.empty()))
        throw lg::spec_error("run needs SPEC and -o DIR, or --resume DIR");
      std::error_code ec;
      if (!ro.resume.empty() && !ro.out.empty() && !std::filesystem::equivalent(ro.out, ro.resume, ec))
        throw lg::spec_error("--resume writes into the run's own directory; drop -o or give the same");
      return lg::run_command(ro);
    }
    if (mesh.app->parsed()) return mesh.run();
    if (compare.app->parsed()) return compare.run();
    return validate_command(spec);
  } catch (const lg::checkpoint_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return lg::exit_spec_error;
  } catch (const lg::spec_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return lg::exit_spec_error;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
