// The lightguide command: a JSON design spec in, a results directory out.
//   lightguide run SPEC -o DIR [--photons N] [--seed S] [--threads T] [--quiet] [--csv-grid]
//                  [--checkpoint-every N]                          (cli/run_command.cpp)
//   lightguide run --resume DIR [--threads T] [--quiet]
//   lightguide validate SPEC
//   lightguide mesh SPEC -o FILE [--detectors]   (cli/mesh_command.cpp)
//   lightguide rays SPEC -o FILE.obj [-n N] [--seed S]   (cli/rays_command.cpp)
//   lightguide compare SPEC... -o DIR             (cli/compare_command.cpp)
//   lightguide optimize SPEC -o DIR               (cli/optimize_command.cpp)
//   lightguide help [COMMAND], lightguide COMMAND --help, lightguide --version
// Exit codes: 0 success, 1 runtime failure, 2 bad spec or bad arguments (also no command at
// all: the usage goes to stderr), 130 interrupted (SIGINT/SIGTERM; the results computed so far
// are written, marked "complete": false; cli/signals.h).
#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/compare_command.h"
#include "cli/count_option.h"
#include "cli/mesh_command.h"
#include "cli/optimize_command.h"
#include "cli/optimize_spec.h"
#include "cli/progress_bar.h"
#include "cli/rays_command.h"
#include "cli/run_command.h"
#include "cli/signals.h"
#include "cli/variant_check.h"
#include "core/checkpoint.h"
#include "core/input_file.h"
#include "core/text_lines.h"
#include "lightguide/design.h"
#include "lightguide_version.h"  // generated at build time (cli/CMakeLists.txt)

namespace {

std::string version_text() {
  const std::string commit = LIGHTGUIDE_COMMIT;
  return std::string("lightguide ") + LIGHTGUIDE_VERSION +
         (commit.empty() ? "" : " (commit " + commit + ")");
}

// CLI11's help with every description wrapped to the terminal width (cli/progress_bar.h).
class fitted_formatter : public CLI::Formatter {
 public:
  fitted_formatter() { column_width(24); }

  std::string make_option(const CLI::Option* opt, bool is_positional) const override {
    const int col = int(get_column_width()), width = lg::terminal_columns();
    // CLI11's "Excludes: ..." is left out: the descriptions say what goes with what.
    std::string opts = is_positional ? "" : make_option_opts(opt);
    opts = opts.substr(0, opts.find(" Excludes:"));
    const std::string name = "  " + make_option_name(opt, is_positional) + opts;
    const std::vector<std::string> desc = lg::words(make_option_desc(opt));
    const std::string indent(size_t(col), ' ');
    if (desc.empty()) return name + "\n";
    if (lg::display_width(name) + 2 > col)
      return name + "\n" + lg::wrapped(desc, width, indent, indent);
    return lg::wrapped(desc, width, name + std::string(size_t(col - lg::display_width(name)), ' '),
                       indent);
  }
};

std::vector<const CLI::App*> commands(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App*) { return true; });
}

// The overview: each command with its one-line description.
std::string usage(const CLI::App& app) {
  const int width = lg::terminal_columns();
  std::string u =
      lg::wrapped(lg::words(version_text() + ": light-guide optical design and analysis"), width,
                  "", "") +
      "\nusage: lightguide COMMAND [OPTIONS]\n\ncommands:\n";
  const std::string indent(13, ' ');
  for (const CLI::App* c : commands(app)) {
    std::string name = "  " + c->get_name();
    name.resize(indent.size(), ' ');
    u += lg::wrapped(lg::words(c->get_description()), width, name, indent);
  }
  u += lg::wrapped(lg::words("print this, or a command's options"), width, "  help       ", indent);
  u += "\noptions:\n";
  u += lg::wrapped(lg::words("print this"), width, "  -h,--help  ", indent);
  u += lg::wrapped(lg::words("print the version and exit"), width, "  --version  ", indent);
  u += "\n" +
       lg::wrapped(lg::words("`lightguide help COMMAND` or `lightguide COMMAND --help` lists the "
                             "options of a command. Exit codes: 0 success, 1 runtime failure, 2 "
                             "bad spec or bad arguments, 130 interrupted."),
                   width, "", "");
  return u;
}

std::string command_names(const CLI::App& app) {
  std::string n;
  for (const CLI::App* c : commands(app)) n += c->get_name() + ", ";
  return n + "help";
}

int validate_command(const std::string& spec) {
  const lg::design d = lg::load_design(spec);
  lg::check_variants(d);  // every variant as a full spec, as compare does before running
  {  // the optimize block, as `lightguide optimize` reads it (run ignores it)
    const nlohmann::json raw = lg::parse_spec_text(lg::read_input_file(spec, lg::max_spec_bytes, "a spec file"), spec);
    if (raw.is_object() && raw.contains("optimize")) lg::read_optimize_settings(raw, spec, d);
  }
  for (const std::string& w : d.warnings)
    std::fprintf(stderr, "warning: %s: %s\n", lg::terminal_safe(spec).c_str(), lg::terminal_safe(w).c_str());
  std::printf("%s: valid (%zu materials, %zu objects, %zu triangles, %zu sources, %zu detectors)\n",
              spec.c_str(), d.scn->materials().size(), d.scn->objects().size(),
              d.scn->triangle_count(), d.scn->sources().size(), d.scn->detectors().size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lightguide: light-guide optical design and analysis", "lightguide"};
  // Before the subcommands are added: they take the formatter and help flag over.
  app.formatter(std::make_shared<fitted_formatter>());
  app.set_help_flag("-h,--help", "print this help and exit");
  app.require_subcommand(1);

  std::string spec;
  lg::run_options ro;
  ro.cancel = &lg::interrupted();
  std::optional<int> checkpoint_every, stop_after;
  auto* run = app.add_subcommand("run", "trace a design spec and write results");
  auto* spec_opt = run->add_option("spec", ro.spec, "design spec (JSON)");
  run->add_option("-o,--output", ro.out, "results directory (with --resume: the run's own)")
      ->type_name("DIR");
  auto* photons_opt = lg::add_count(run, "--photons", ro.photons, 1, 1'000'000'000'000,
                                "photon count, overrides solver.photons: 1000000, 1e6 or 2.5e5, "
                                "a whole number in [1, 1e12]");
  auto* seed_opt = lg::add_count(run, "--seed", ro.seed, 0, uint64_t(INT64_MAX),
                             "random seed, overrides solver.seed: a whole number in [0, 2^63 - 1]");
  lg::add_count(run, "--threads", ro.threads, 0, 1024, "worker threads in [0, 1024], 0 = all cores");
  run->add_flag("-q,--quiet", ro.quiet, "no start line, progress bar or table");
  run->add_flag("--csv-grid", ro.csv_grid, "also write ID_grid.csv (matrix form) per detector");
  lg::add_count(
      run, "--checkpoint-every", checkpoint_every, 1, 1'000'000,
      "save the solver state to DIR/checkpoint.lgck every N passes (forward tracer: rounds of "
      "photons); interrupted runs always save it");
  auto* resume_opt =
      run->add_option(
             "--resume", ro.resume,
             "continue the interrupted run in DIR with its spec, seed and photons (not with "
             "SPEC, --photons or --seed)")
          ->type_name("DIR");
  lg::add_count(run, "--stop-after", stop_after, 1, 1'000'000,
            "stop as if interrupted once N passes (forward: rounds) are done; for testing");
  resume_opt->excludes(spec_opt)->excludes(photons_opt)->excludes(seed_opt);
  // Set by optimize for its runs (cli/optimize_run.cpp): what to tell the user on interrupt.
  run->add_option("--resume-hint", ro.resume_hint, "")->group("");

  auto* validate = app.add_subcommand("validate", "check a design spec without running it");
  validate->add_option("spec", spec, "design spec (JSON)")->required();
  const lg::mesh_subcommand mesh = lg::add_mesh_command(app);
  const lg::rays_subcommand rays = lg::add_rays_command(app);
  const lg::compare_subcommand compare = lg::add_compare_command(app, &lg::interrupted());
  const lg::optimize_subcommand optimize = lg::add_optimize_command(app, &lg::interrupted());

  // The overview, the version and unknown commands are answered before CLI11 parses (its
  // messages for them do not name the commands).
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::fputs(usage(app).c_str(), stderr);
    return lg::exit_spec_error;
  }
  if (args[0] == "--version") {
    std::printf("%s\n", version_text().c_str());
    return 0;
  }
  if (args[0] == "help" || args[0] == "-h" || args[0] == "--help") {
    if (args.size() == 1) {
      std::fputs(usage(app).c_str(), stdout);
      return 0;
    }
    if (args.size() > 2) {
      std::fprintf(stderr, "error: help takes one command (%s)\n", command_names(app).c_str());
      return lg::exit_spec_error;
    }
    if (args[1] == "help") {
      std::fputs(usage(app).c_str(), stdout);
      return 0;
    }
    for (const CLI::App* c : commands(app))
      if (c->get_name() == args[1]) {
        std::fputs(c->help("lightguide").c_str(), stdout);
        return 0;
      }
    std::fprintf(stderr, "error: unknown command '%s' (commands: %s)\n", args[1].c_str(),
                 command_names(app).c_str());
    return lg::exit_spec_error;
  }
  if (args[0].empty() || args[0][0] != '-') {
    bool known = false;
    for (const CLI::App* c : commands(app)) known = known || c->get_name() == args[0];
    if (!known) {
      std::fprintf(stderr, "error: unknown command '%s' (commands: %s; see lightguide help)\n",
                   args[0].c_str(), command_names(app).c_str());
      return lg::exit_spec_error;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // `lightguide COMMAND --help`: that command's help on stdout
  } catch (const CLI::ParseError& e) {
    std::string where = "lightguide";
    for (const CLI::App* c : commands(app))
      if (c->parsed()) where += " " + c->get_name();
    std::fprintf(stderr, "error: %s\nsee: %s --help\n", lg::terminal_safe(e.what()).c_str(), where.c_str());
    return lg::exit_spec_error;
  }
  ro.checkpoint_every = checkpoint_every.value_or(0);
  ro.stop_after = stop_after.value_or(0);

  lg::install_signal_handlers();
  // run, validate, mesh and rays write nothing until they have loaded: a signal before then exits at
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
    if (rays.app->parsed()) return rays.run();
    if (compare.app->parsed()) return compare.run();
    if (optimize.app->parsed()) return optimize.run();
    return validate_command(spec);
  } catch (const lg::checkpoint_error& e) {
    std::fprintf(stderr, "error: %s\n", lg::terminal_safe(e.what()).c_str());
    return lg::exit_spec_error;
  } catch (const lg::spec_error& e) {
    // Messages quote files and specs: no raw control byte reaches the terminal.
    std::fprintf(stderr, "error: %s\n", lg::terminal_safe(e.what()).c_str());
    return lg::exit_spec_error;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", lg::terminal_safe(e.what()).c_str());
    return 1;
  }
}
