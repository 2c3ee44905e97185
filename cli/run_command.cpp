#include "cli/run_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "analysis/results.h"
#include "cli/checkpoint_file.h"
#include "cli/output_dir.h"
#include "cli/signals.h"
#include "cli/progress_bar.h"
#include "core/checkpoint.h"
#include "core/integrator.h"
#include "lightguide/design.h"

namespace lg {

namespace {

using nlohmann::json;

// Uniformity metrics per detector, value ± stderr, with pass/FAIL where a target is set.
void print_uniformity(const run_report& rep) {
  std::printf("  %-20s", "uniformity");
  for (const char* m : uniformity_metric_names) std::printf(" %19s", m);
  std::printf("\n");
  for (const auto& d : rep.detectors) {
    const auto& u = rep.summary["detectors"][d.id]["uniformity"];
    std::printf("  %-20s", d.id.c_str());
    for (const char* m : uniformity_metric_names) {
      const auto& e = u[m];
      char cell[64];
      // Undefined statistics are null in the summary: printed as "-", never read as numbers.
      const auto num = [](const json& v, const char* fmt) {
        char b[32];
        if (!v.is_number()) return std::string("-");
        std::snprintf(b, sizeof b, fmt, v.get<double>());
        return std::string(b);
      };
      if (!e["value"].is_number()) std::snprintf(cell, sizeof cell, "-");
      else
        std::snprintf(cell, sizeof cell, "%s±%s%s", num(e["value"], "%.3f").c_str(),
                      num(e["stderr"], "%.3f").c_str(),
                      e.contains("pass") ? (e["pass"].get<bool>() ? " ok" : " FAIL") : "");
      std::printf(" %19s", cell);
    }
    std::printf("\n");
    if (u.contains("warning"))
      std::printf("  %-20s warning: %s\n", "", u["warning"].get<std::string>().c_str());
  }
}
void print_table(const run_record& r, const run_report& rep, const std::string& dir) {
  // Undefined numbers (e.g. the error bound of a single replicate) print as "-", never nan.
  const auto fmt = [](double v, const char* f) {
    char b[32];
    if (!std::isfinite(v)) return std::string("-");
    std::snprintf(b, sizeof b, f, v);
    return std::string(b);
  };
  const auto& L = rep.summary["ledger"];
  const std::string work = r.method == "path" ? std::to_string(r.out.passes_done) + " passes"
                           : r.method == "forward"
                               ? std::to_string(r.out.photons.ledger.emitted) + " photons"
                               : std::to_string(r.out.passes_done) + " passes, " +
                                     std::to_string(r.out.photons.ledger.emitted) + " photons";
  std::printf("%s: %s, %s in %.2f s (%s%s)\n", r.spec_name.c_str(), r.method.c_str(), work.c_str(),
              r.out.seconds, r.out.complete ? "complete" : "INCOMPLETE",
              r.out.stopped_by == "time_limit_s"   ? ", time limit"
              : r.out.stopped_by == "target_error" ? ", target error reached"
                                                   : "");
  if (!L.is_null())
    std::printf("  emitted %.6g lm = detected %.6g + absorbed %.6g + escaped %.6g + returned "
                "%.6g + terminated %.6g\n",
                L["emitted_lm"].get<double>(), L["detected_lm"].get<double>(),
                L["absorbed_lm"].get<double>(), L["escaped_lm"].get<double>(),
                L["returned_lm"].get<double>(), L["terminated_lm"].get<double>());
  const int conf = int(std::lround(100.0 * r.confidence));
  if (!rep.detectors.empty()) {
    std::printf("  %-20s %12s %18s %11s %12s %12s %12s\n", "detector", "flux_lm", "efficiency",
                ("error(" + std::to_string(conf) + "%)").c_str(), "mean_lux", "min_lux", "max_lux");
    for (const auto& d : rep.detectors)
      std::printf("  %-20s %12s %9s±%-7s %11s %12s %12s %12s\n", d.id.c_str(),
                  fmt(d.flux_lm.value, "%.5g").c_str(), fmt(d.efficiency.value, "%.5f").c_str(),
                  fmt(d.efficiency.stderr_, "%.5f").c_str(), fmt(d.efficiency.error, "%.5f").c_str(),
                  fmt(d.mean_lux, "%.5g").c_str(), fmt(d.min_lux, "%.5g").c_str(),
                  fmt(d.max_lux, "%.5g").c_str());
    print_uniformity(rep);
  }
  for (const auto& c : rep.cameras) {
    if (c.meter) {
      std::printf("  meter  %-13s %s cd/m^2, error bound %s (%d%%), bias %s\n", c.id.c_str(),
                  fmt(c.mean.value, "%.5g").c_str(), fmt(c.mean.error, "%.3g").c_str(), conf,
                  fmt(c.mean.bias, "%+.3g").c_str());
      continue;
    }
    std::printf("  camera %-13s mean %s cd/m^2, error bound %s (%d%%), bias %s (min %s, max %s) "
                "over %d x %d pixels\n",
                c.id.c_str(), fmt(c.mean.value, "%.5g").c_str(), fmt(c.mean.error, "%.3g").c_str(),
                conf, fmt(c.mean.bias, "%+.3g").c_str(), fmt(c.min_cd_m2, "%.5g").c_str(),
                fmt(c.max_cd_m2, "%.5g").c_str(), c.width, c.height);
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
  // Format 4: the path and auto states carry the lens guide (core/primary_guide.h).
  json m{{"format", 4},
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
    if (m.at("format").get<int>() != 4)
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

// --photons: the forward tracer traces that many; the pass-based methods spread them over
// their passes (open-ended runs: over passes of the size the spec or the program chose).
void apply_photon_option(design& d, uint64_t n) {
  solver_settings& s = d.solver;
  if (n < uint64_t(s.batches)) throw spec_error(d.file + ": --photons must be at least the batch count");
  if (s.method == solver_method::forward) {
    s.photons = n;
    return;
  }
  if (s.method == solver_method::path) throw spec_error(d.file + ": --photons needs a photon method (this spec uses path)");
  if (s.passes > 0) {
    s.photons_per_pass = std::max<uint64_t>(1, (n + uint64_t(s.passes) - 1) / uint64_t(s.passes));
  } else {
    s.passes = int(std::min<uint64_t>(1'000'000, (n + s.photons_per_pass - 1) / s.photons_per_pass));
  }
  s.photons = s.photons_per_pass * uint64_t(s.passes);
}

}  // namespace

int run_command(run_options o) {
  checkpoint_file resumed;
  const bool resuming = !o.resume.empty();
  std::string spec_as_given = o.spec;
  if (resuming) resumed = prepare_resume(o, spec_as_given);
  design d = load_design(o.spec);  // spec errors surface before anything is written
  if (o.photons) apply_photon_option(d, *o.photons);
  if (o.seed) d.solver.seed = *o.seed;
  if (o.threads) d.solver.threads = *o.threads;
  const std::string spec_path = std::filesystem::absolute(o.spec).lexically_normal().string();
  const json meta = checkpoint_meta(o, d, spec_path, spec_as_given);
  if (resuming) {
    for (const char* k : {"method", "photons", "passes", "photons_per_pass"})
      if (resumed.meta.at(k) != meta.at(k))
        throw checkpoint_error(checkpoint_path(o.resume) + ": the run's " + k + " was " +
                               resumed.meta.at(k).dump() + ", the spec now gives " + meta.at(k).dump());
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
  rec.detectors = d.scn->detectors();
  rec.cameras = d.scn->cameras();
  rec.emitted_lm = d.scn->total_flux_lm();
  rec.seed = d.solver.seed;
  rec.threads = d.solver.threads;
  rec.confidence = d.solver.confidence;
  rec.method = method_name(d.solver.method);
  rec.warnings = d.warnings;
  for (const std::string& w : d.warnings) std::fprintf(stderr, "warning: %s: %s\n", o.spec.c_str(), w.c_str());

  run_control control;
  control.cancel = o.cancel;
  control.checkpoint_every = o.checkpoint_every;
  control.progress = [&](const progress_info& p) {
    const uint64_t scale = 1000;
    bar.update(uint64_t(std::lround(p.fraction * scale)), scale);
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
  const run_report rep = reduce_run(rec);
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
    if (saved) std::fprintf(stderr, "the solver state is saved: lightguide run --resume %s\n", o.out.c_str());
    return 1;
  }
  if (rec.out.complete) remove_checkpoint(o.out);
  if (o.cancel && o.cancel->load()) {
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
