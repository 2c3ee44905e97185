#include "cli/run_command.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include <tbb/info.h>

#include "analysis/results.h"
#include "cli/checkpoint_file.h"
#include "cli/output_dir.h"
#include "cli/signals.h"
#include "cli/progress_bar.h"
#include "core/checkpoint.h"
#include "core/integrator.h"
#include "core/text_lines.h"
#include "lightguide/design.h"

namespace lg {

namespace {

using nlohmann::json;

// Undefined numbers (e.g. the error bound of a single replicate) print as "-", never nan.
std::string number_text(double v, const char* f) {
  char b[32];
  if (!std::isfinite(v)) return "-";
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Uniformity metrics per detector, value ± stderr, with pass/FAIL where a target is set; the
// warnings of a detector follow the table.
void print_uniformity(const run_report& rep, int width) {
  std::vector<std::vector<std::string>> rows{{"uniformity"}};
  for (const char* m : uniformity_metric_names) rows[0].push_back(m);
  std::vector<std::pair<std::string, std::string>> warnings;
  for (const auto& d : rep.detectors) {
    const auto& u = rep.summary["detectors"][d.id]["uniformity"];
    rows.push_back({d.id});
    for (const char* m : uniformity_metric_names) {
      const auto& e = u[m];
      // Undefined statistics are null in the summary: printed as "-", never read as numbers.
      const auto num = [](const json& v) {
        return v.is_number() ? number_text(v.get<double>(), "%.3f") : "-";
      };
      rows.back().push_back(
          !e["value"].is_number()
              ? "-"
              : num(e["value"]) + "±" + num(e["stderr"]) +
                    (e.contains("pass") ? (e["pass"].get<bool>() ? " ok" : " FAIL") : ""));
    }
    if (u.contains("warning")) warnings.emplace_back(d.id, u["warning"].get<std::string>());
  }
  print_fitted_table(stdout, rows, width);
  for (const auto& [id, w] : warnings)
    print_wrapped_text(stdout, id + ": warning: " + w, width, "  ", "    ");
}

// The run's summary on stdout, fitted to the terminal (cli/progress_bar.h).
void print_table(const run_record& r, const run_report& rep, const std::string& dir) {
  const int width = terminal_columns();
  const auto& L = rep.summary["ledger"];
  const std::string work = r.method == "path" ? std::to_string(r.out.passes_done) + " passes"
                           : r.method == "forward"
                               ? std::to_string(r.out.photons.ledger.emitted) + " photons"
                               : std::to_string(r.out.passes_done) + " passes, " +
                                     std::to_string(r.out.photons.ledger.emitted) + " photons";
  char took[96];
  std::snprintf(took, sizeof took, "in %.2f s (%s%s)", r.out.seconds,
                r.out.complete ? "complete" : "INCOMPLETE",
                r.out.stopped_by == "time_limit_s"   ? ", time limit"
                : r.out.stopped_by == "target_error" ? ", target error reached"
                                                     : "");
  print_wrapped_text(stdout, r.spec_name + ": " + r.method + ", " + work + " " + took, width, "",
                     "  ");
  if (!L.is_null()) {
    const auto lm = [&](const char* k) { return number_text(L[k].get<double>(), "%.6g"); };
    // Each term stays whole on a line.
    print_wrapped(stdout,
                  {"emitted " + lm("emitted_lm") + " lm", "= detected " + lm("detected_lm"),
                   "+ absorbed " + lm("absorbed_lm"), "+ escaped " + lm("escaped_lm"),
                   "+ returned " + lm("returned_lm"), "+ terminated " + lm("terminated_lm")},
                  width, "  ", "    ");
    // Where the light that was not detected went, largest first.
    const ledger_places places =
        ledger_by_place(r.out.photons.ledger, r.surface_names, r.medium_names, r.entrance_names);
    if (!places.entries.empty()) {
      const double emitted = L["emitted_lm"].get<double>();
      std::vector<std::vector<std::string>> rows{{"lost at", "as", "lm", "share"}};
      constexpr size_t shown = 8;
      for (size_t i = 0; i < places.entries.size() && i < shown; ++i) {
        const ledger_place& p = places.entries[i];
        rows.push_back({p.where, p.channel, number_text(p.fraction * emitted, "%.4g"),
                        number_text(100.0 * p.fraction, "%.2f") + "±" + number_text(100.0 * p.stderr_fraction, "%.2f") + "%"});
      }
      print_fitted_table(stdout, rows, width);
      if (places.entries.size() > shown)
        std::printf("  (%zu more places in summary.json's ledger)\n", places.entries.size() - shown);
    }
  }
  const int conf = int(std::lround(100.0 * r.confidence));
  if (!rep.detectors.empty()) {
    std::vector<std::vector<std::string>> rows{{"detector", "flux_lm", "efficiency",
                                                "error(" + std::to_string(conf) + "%)", "mean_lux",
                                                "min_lux", "max_lux"}};
    for (const auto& d : rep.detectors)
      rows.push_back({d.id, number_text(d.flux_lm.value, "%.5g"),
                      number_text(d.efficiency.value, "%.5f") + "±" +
                          number_text(d.efficiency.stderr_, "%.5f"),
                      number_text(d.efficiency.error, "%.5f"), number_text(d.mean_lux, "%.5g"),
                      number_text(d.min_lux, "%.5g"), number_text(d.max_lux, "%.5g")});
    print_fitted_table(stdout, rows, width);
    print_uniformity(rep, width);
    for (const auto& d : rep.detectors) {
      const auto& e = rep.summary["detectors"][d.id];
      if (!e.contains("luminance")) continue;
      const auto& l = e["luminance"];
      const auto num = [](const json& v) { return v.is_number() ? number_text(v.get<double>(), "%.5g") : "-"; };
      print_wrapped(stdout,
                    {d.id + ": luminance", "within " + number_text(l["half_angle_deg"].get<double>(), "%g") + " deg",
                     l["direction"].is_string() ? std::string("of the normal:") : "of the viewing direction:",
                     "mean " + num(l["mean_cd_m2"]) + " cd/m^2,", "min " + num(l["min_cd_m2"]) + ",",
                     "max " + num(l["max_cd_m2"])},
                    width, "  ", "    ");
    }
  }
  const std::string at = "(" + std::to_string(conf) + "%),";
  for (const auto& c : rep.cameras) {
    if (c.meter) {
      print_wrapped(stdout,
                    {"meter " + c.id, number_text(c.mean.value, "%.5g") + " cd/m^2,",
                     "error bound " + number_text(c.mean.error, "%.3g") + " " + at,
                     "bias " + number_text(c.mean.bias, "%+.3g")},
                    width, "  ", "    ");
      continue;
    }
    print_wrapped(
        stdout,
        {"camera " + c.id, "mean " + number_text(c.mean.value, "%.5g") + " cd/m^2,",
         "error bound " + number_text(c.mean.error, "%.3g") + " " + at,
         "bias " + number_text(c.mean.bias, "%+.3g"),
         "(min " + number_text(c.min_cd_m2, "%.5g") + ",",
         "max " + number_text(c.max_cd_m2, "%.5g") + ")",
         "over " + std::to_string(c.width) + " x " + std::to_string(c.height) + " pixels"},
        width, "  ", "    ");
  }
  std::printf("results in %s\n", dir.c_str());
}

// Where a run stands, for the checkpoint header; resume refuses anything that differs.
// Every input is fingerprinted (spec and meshes), and the spec is kept as given too, so a
// resumed run's outputs are byte-identical to an uninterrupted one wherever it is resumed from.
json checkpoint_meta(const run_options& o, const design& d, const std::string& spec_path,
                     const std::string& spec_as_given) {
  json inputs = json::array();
  for (const std::string& f : d.inputs)
    inputs.push_back({{"file", std::filesystem::absolute(f).lexically_normal().string()},
                      {"fingerprint", file_fingerprint(f)}});
  // Format 4: the path and auto states carry the lens guide (core/primary_guide.h). Format 5:
  // the ledger's places (absorbed, escaped and returned by surface and port).
  json m{{"format", 5},
         {"spec", spec_path},
         {"spec_as_given", spec_as_given},
         {"spec_fingerprint", file_fingerprint(spec_path)},
         {"inputs", inputs},
         {"method", method_name(d.solver.method)},
         {"photons_option", o.photons ? json(*o.photons) : json()},
         {"seed_option", o.seed ? json(*o.seed) : json()},
         {"csv_grid", o.csv_grid},
         {"checkpoint_every", o.checkpoint_every},
         {"photons", d.solver.photons},
         {"passes", d.solver.passes},
         {"photons_per_pass", d.solver.photons_per_pass}};
  return m;
}

// Reads the checkpoint in o.resume and turns o into the options of the run it came from.
checkpoint_file prepare_resume(run_options& o, std::string& spec_as_given) {
  checkpoint_file c = read_checkpoint(o.resume);
  const json& m = c.meta;
  const std::string where = checkpoint_path(o.resume);
  try {
    if (m.at("format").get<int>() != 5)
      throw checkpoint_error(where + ": written by another version of lightguide; run it afresh");
    o.spec = m.at("spec").get<std::string>();
    spec_as_given = m.at("spec_as_given").get<std::string>();
    if (!std::filesystem::exists(o.spec))
      throw spec_error(where + ": the run's spec " + o.spec + " no longer exists");
    if (file_fingerprint(o.spec) != m.at("spec_fingerprint").get<std::string>())
      throw spec_error(o.spec + ": changed since the checkpoint in " + where +
                       " was written; run it afresh");
    if (!m.at("photons_option").is_null()) o.photons = m["photons_option"].get<uint64_t>();
    if (!m.at("seed_option").is_null()) o.seed = m["seed_option"].get<uint64_t>();
    o.csv_grid = o.csv_grid || m.at("csv_grid").get<bool>();
    if (o.checkpoint_every == 0) o.checkpoint_every = m.at("checkpoint_every").get<int>();
    for (const json& in : m.at("inputs")) {
      const std::string f = in.at("file").get<std::string>();
      if (!std::filesystem::exists(f))
        throw spec_error(where + ": the run read " + f + ", which no longer exists");
      if (file_fingerprint(f) != in.at("fingerprint").get<std::string>())
        throw spec_error(f + ": changed since the checkpoint in " + where +
                         " was written (the run read it); run it afresh");
    }
  } catch (const json::exception& e) {
    throw checkpoint_error(where + ": bad header: " + e.what());
  }
  if (o.out.empty()) o.out = o.resume;
  return c;
}

}  // namespace

// --photons: the forward tracer traces that many; the pass-based methods spread them over
// their passes (open-ended runs: over passes of the size the spec or the program chose). The
// total is held to the ray files' count rule like the spec's own.
void apply_photon_option(design& d, uint64_t n) {
  solver_settings& s = d.solver;
  if (n < uint64_t(s.batches)) throw spec_error(d.file + ": --photons must be at least the batch count");
  if (s.method == solver_method::path) throw spec_error(d.file + ": --photons needs a photon method (this spec uses path)");
  if (s.method == solver_method::forward) {
    s.photons = n;
  } else if (s.passes > 0) {
    s.photons_per_pass = std::max<uint64_t>(1, (n + uint64_t(s.passes) - 1) / uint64_t(s.passes));
    s.photons = s.photons_per_pass * uint64_t(s.passes);
  } else {
    // Open-ended passes. auto adapting its pass size (0) takes the size the spec reader gives
    // a photon budget (lightguide/design.cpp), instead of dividing by 0.
    if (s.photons_per_pass == 0) {
      size_t eye_points = 0;
      for (const auto& c : d.scn->cameras()) eye_points += size_t(c.pixel_count());
      for (const auto& det : d.scn->detectors()) eye_points += size_t(det.cell_count());
      s.photons_per_pass = std::max<uint64_t>(1, s.pass_photons(eye_points));
    }
    s.passes = int(std::min<uint64_t>(1'000'000, (n + s.photons_per_pass - 1) / s.photons_per_pass));
    s.photons = s.photons_per_pass * uint64_t(s.passes);
  }
  check_ray_file_limits(d, run_photon_total(s), "--photons " + std::to_string(n));
}

namespace {

// The line a run starts with: what is traced, how much, and on how many threads.
void print_run_line(const std::string& what, const design& d, int threads) {
  const solver_settings& s = d.solver;
  std::vector<std::string> t{"lightguide: " + what + ",",
                             "method " + std::string(method_name(s.method)) + ","};
  char b[96];
  if (s.method == solver_method::forward) {
    std::snprintf(b, sizeof b, "%llu photons,", (unsigned long long)s.photons);
    t.push_back(s.photons > 0 ? b : "open-ended rounds,");
  } else {
    std::string work = s.passes > 0 ? std::to_string(s.passes) + " passes" : "open-ended passes";
    if (s.method != solver_method::path && s.photons_per_pass > 0)
      work += " of " + std::to_string(s.photons_per_pass) + " photons";
    t.push_back(work + ",");
  }
  if (s.time_limit_s > 0) {
    std::snprintf(b, sizeof b, "time limit %g s,", s.time_limit_s);
    t.push_back(b);
  }
  if (s.target_error > 0) {
    std::snprintf(b, sizeof b, "target error %g,", s.target_error);
    t.push_back(b);
  }
  t.push_back("seed " + std::to_string(s.seed) + ",");
  t.push_back(std::to_string(threads) + (threads == 1 ? " thread" : " threads"));
  print_wrapped(stderr, t, terminal_columns(), "", "  ");
}

}  // namespace

uint64_t parse_count(const std::string& text, uint64_t lo, uint64_t hi) {
  const auto out_of_range = [&] {
    return std::invalid_argument("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                 "], got " + text);
  };
  const json j = json::parse(text, nullptr, false);  // the spec's number syntax, no more
  if (j.is_discarded() || !j.is_number()) {
    // A number too large for a double (1e400) is a number still, out of range.
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (j.is_discarded() && !text.empty() && *end == '\0' && errno == ERANGE && std::isinf(v))
      throw out_of_range();
    throw std::invalid_argument("must be a number, got '" + text + "'");
  }
  if (j.is_number_integer()) {
    if (!j.is_number_unsigned() && j.get<int64_t>() < 0) throw out_of_range();
    const uint64_t v = j.get<uint64_t>();
    if (v < lo || v > hi) throw out_of_range();
    return v;
  }
  const double v = j.get<double>();
  if (std::isfinite(v) && v != std::floor(v))
    throw std::invalid_argument("must be an integer, got " + text);
  if (!(v >= double(lo) && v <= double(hi))) throw out_of_range();
  // Beyond 2^53 a double is no exact integer: such a count must be written in digits.
  if (v > 9007199254740992.0)
    throw std::invalid_argument("must be written in digits above 2^53, got " + text);
  return uint64_t(v);
}

int run_command(run_options o) {
  checkpoint_file resumed;
  const bool resuming = !o.resume.empty();
  std::string spec_as_given = o.spec;
  if (resuming) resumed = prepare_resume(o, spec_as_given);
  design d = load_design(o.spec);  // spec errors surface before anything is written
  if (o.photons) apply_photon_option(d, *o.photons);
  if (o.seed) d.solver.seed = *o.seed;
  if (o.threads) {
    d.solver.threads = *o.threads;
    fit_threads_to_budget(d, "--threads " + std::to_string(*o.threads));
  }
  const std::string spec_path = std::filesystem::absolute(o.spec).lexically_normal().string();
  const json meta = checkpoint_meta(o, d, spec_path, spec_as_given);
  if (resuming) {
    for (const char* k : {"method", "photons", "passes", "photons_per_pass"})
      if (resumed.meta.at(k) != meta.at(k))
        throw checkpoint_error(checkpoint_path(o.resume) + ": the run's " + k + " was " +
                               resumed.meta.at(k).dump() + ", the spec now gives " + meta.at(k).dump());
  }
  // 0 means all cores: the count the solvers' task arenas then get.
  const int threads = d.solver.threads > 0 ? d.solver.threads : tbb::info::default_concurrency();
  if (!o.quiet) {
    const std::string unit = d.solver.method == solver_method::forward ? "round " : "pass ";
    print_run_line(resuming ? "resuming " + o.resume + " after " + unit +
                                  std::to_string(resumed.meta.value("passes_done", 0)) + " (" +
                                  spec_as_given + ")"
                            : spec_as_given,
                   d, threads);
  }
  // The results folder is checked, created and locked before any tracing; a spec that sits in
  // it (compare's variants) does not make it foreign.
  const std::filesystem::path spec_dir = std::filesystem::absolute(o.spec).parent_path();
  std::error_code ec;
  const bool spec_inside = std::filesystem::equivalent(spec_dir, o.out, ec);
  output_dir out = output_dir::open(o.out, "lightguide run " + spec_as_given + " -o " + o.out,
                                    spec_inside ? std::filesystem::path(o.spec).filename().string() : "");
  if (resuming) {
    // Read again under the lock: the one read before may have been replaced meanwhile.
    const checkpoint_file again = read_checkpoint(o.resume);
    if (again.meta != resumed.meta) throw checkpoint_error(checkpoint_path(o.resume) + ": replaced while starting; try again");
  }
  set_loading(false);
  std::unique_ptr<integrator> solver;
  try {
    solver = make_integrator(*d.scn, d.solver);
  } catch (const std::invalid_argument& e) {
    throw spec_error(o.spec + ": /solver: " + e.what());
  }
  if (resuming) solver->restore(resumed.state);

  const bool forward = d.solver.method == solver_method::forward;
  progress_bar bar(!o.quiet, forward ? "rounds" : "passes");
  run_record rec;
  rec.spec_name = d.name;
  rec.spec_file = spec_as_given;
  rec.resolved_spec = d.resolved;
  rec.resolved_spec["solver"]["photons"] = d.solver.photons;
  rec.resolved_spec["solver"]["seed"] = d.solver.seed;
  if (!forward && d.solver.method != solver_method::path) {
    rec.resolved_spec["solver"]["passes"] = d.solver.passes;
    rec.resolved_spec["solver"]["photons_per_pass"] = d.solver.photons_per_pass;
  }
  rec.material_names = d.scn->material_names();
  for (const auto& m : d.scn->media()) rec.medium_names.push_back(m.name);
  for (const auto& s : d.scn->surfaces()) rec.surface_names.push_back(s.name);
  for (const auto& p : d.scn->entrances()) rec.entrance_names.push_back(p.name);
  rec.detectors = d.scn->detectors();
  rec.cameras = d.scn->cameras();
  rec.far_fields = d.scn->far_fields();
  rec.emitted_lm = d.scn->total_flux_lm();
  rec.seed = d.solver.seed;
  rec.threads = threads;  // as run, for timing.json (results never depend on it)
  rec.confidence = d.solver.confidence;
  rec.method = method_name(d.solver.method);
  rec.warnings = d.warnings;
  for (const std::string& w : d.warnings)
    std::fprintf(stderr, "warning: %s: %s\n", terminal_safe(o.spec).c_str(), terminal_safe(w).c_str());

  run_control control;
  control.cancel = o.cancel;
  control.checkpoint_every = o.checkpoint_every;
  control.progress = [&](const progress_info& p) {
    bar.update(p.fraction, p.passes_done, p.passes_total);
    if (o.stop_after > 0 && p.passes_done >= o.stop_after && o.cancel) o.cancel->store(true);
  };
  // Results come first: a checkpoint that cannot be written is a warning and the run goes on;
  // the one taken on interrupt is written only after the results.
  std::optional<checkpoint_file> pending;
  bool wrote_checkpoint = false;  // by this run: any other in DIR is stale once it commits
  const auto save_checkpoint = [&](const checkpoint_file& c) {
    try {
      write_checkpoint(o.out, c);
      wrote_checkpoint = true;
      return true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: no checkpoint written: %s\n", e.what());
      return false;
    }
  };
  control.checkpoint = [&](const std::string& state, int passes_done) {
    json m = meta;
    m["passes_done"] = passes_done;
    if (o.cancel && o.cancel->load()) pending = checkpoint_file{m, state};
    else save_checkpoint({m, state});
  };
  rec.out = solver->run(control);
  bar.finish();

  // Stopped before a single photon or pass (a signal just after loading): nothing to show, and
  // an earlier run's results in DIR stay as they were.
  if (!resuming && rec.out.passes_done == 0 && rec.out.photons.ledger.emitted == 0 &&
      o.cancel && o.cancel->load()) {
    std::fprintf(stderr, "interrupted before tracing started: nothing was written\n");
    return exit_interrupted;
  }
  run_report rep = reduce_run(rec);
  // The overrides of the spec given on the command line, beside the resolved spec they went
  // into (which stays a loadable spec). --threads is left out: results never depend on it, and
  // summary.json is byte-identical for any thread count; timing.json has the threads run.
  json given = json::object();
  if (o.photons) given["photons"] = *o.photons;
  if (o.seed) given["seed"] = *o.seed;
  rep.summary["command_line"] = given;
  const json& warnings = rep.summary["warnings"];
  for (size_t i = d.warnings.size(); i < warnings.size(); ++i)
    std::fprintf(stderr, "warning: %s\n", warnings[i].get<std::string>().c_str());
  std::string write_error;
  try {
    write_results(out.stage(), rec, rep, {.csv_grid = o.csv_grid});
    out.commit();
  } catch (const std::exception& e) {
    write_error = e.what();
  }
  const bool saved = pending && save_checkpoint(*pending);
  // A checkpoint of another run (one interrupted earlier into this folder) must not sit beside
  // these results, nor be offered for a resume that would replace them.
  if (!resuming && !wrote_checkpoint && write_error.empty()) remove_checkpoint(o.out);
  if (!write_error.empty()) {
    std::fprintf(stderr, "error: the results could not be written (%s): %s\n",
                 out.swap_started() ? "the folder holds part of them and no summary.json"
                                    : "the folder keeps the previous ones",
                 write_error.c_str());
    if (saved)
      std::fprintf(stderr, "the solver state is saved: %s\n",
                   o.resume_hint.empty() ? ("lightguide run --resume " + o.out).c_str() : o.resume_hint.c_str());
    return 1;
  }
  if (rec.out.complete) remove_checkpoint(o.out);
  // A signal that came once the solver had finished (while the results were written) stopped
  // nothing: the results are complete, as summary.json says, and there is nothing to resume.
  if (o.cancel && o.cancel->load() && rec.out.complete) {
    std::fprintf(stderr, "interrupted after the run had finished: wrote the complete results to %s\n",
                 o.out.c_str());
    return 0;
  }
  if (o.cancel && o.cancel->load()) {
    if (!o.resume_hint.empty()) {
      std::fprintf(stderr, "interrupted; continue with: %s\n", o.resume_hint.c_str());
      return exit_interrupted;
    }
    std::fprintf(stderr, "interrupted: wrote what was computed (\"complete\": false) to %s\n",
                 o.out.c_str());
    if (saved || (!rec.out.complete && std::filesystem::exists(checkpoint_path(o.out))))
      std::fprintf(stderr, "continue with: lightguide run --resume %s\n", o.out.c_str());
    return exit_interrupted;
  }
  if (!o.quiet) print_table(rec, rep, o.out);
  else std::printf("results in %s\n", o.out.c_str());
  return 0;
}

}  // namespace lg
