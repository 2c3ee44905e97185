#include "cli/run_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/results.h"
#include "cli/checkpoint_file.h"
#include "cli/progress_bar.h"
#include "core/checkpoint.h"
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
void print_table(const run_record& r, const run_report& rep, const std::string& dir) {
  const auto& L = rep.summary["ledger"];
  const std::string work = r.method == "path"
                               ? std::to_string(r.sppm->passes_done) + " passes"
                               : std::to_string(r.result.ledger.emitted) + " photons";
  std::printf("%s: %s, %s in %.2f s (%s)\n", r.spec_name.c_str(), r.method.c_str(), work.c_str(),
              r.result.seconds, r.result.complete ? "complete" : "INCOMPLETE");
  if (!L.is_null())
    std::printf("  emitted %.6g lm = detected %.6g + absorbed %.6g + escaped %.6g + returned "
                "%.6g + terminated %.6g\n",
                L["emitted_lm"].get<double>(), L["detected_lm"].get<double>(),
                L["absorbed_lm"].get<double>(), L["escaped_lm"].get<double>(),
                L["returned_lm"].get<double>(), L["terminated_lm"].get<double>());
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

// Where a run stands, for the checkpoint header; resume refuses anything that differs.
json checkpoint_meta(const run_options& o, const design& d, const std::string& spec_path) {
  json m{{"format", 1},
         {"spec", spec_path},
         {"spec_fingerprint", file_fingerprint(spec_path)},
         {"method", d.solver.method == solver_method::forward ? "forward" : "sppm"},
         {"photons_option", o.photons ? json(*o.photons) : json()},
         {"seed_option", o.seed ? json(*o.seed) : json()},
         {"csv_grid", o.csv_grid},
         {"checkpoint_every", o.checkpoint_every},
         {"photons", d.solver.photons},
         {"passes", d.solver.sppm.passes},
         {"photons_per_pass", d.solver.sppm.photons_per_pass}};
  return m;
}

// Reads the checkpoint in o.resume and turns o into the options of the run it came from.
checkpoint_file prepare_resume(run_options& o) {
  checkpoint_file c = read_checkpoint(o.resume);
  const json& m = c.meta;
  const std::string where = checkpoint_path(o.resume);
  try {
    if (m.at("format").get<int>() != 1) throw checkpoint_error(where + ": unknown format");
    o.spec = m.at("spec").get<std::string>();
    if (!std::filesystem::exists(o.spec))
      throw spec_error(where + ": the run's spec " + o.spec + " no longer exists");
    if (file_fingerprint(o.spec) != m.at("spec_fingerprint").get<std::string>())
      throw spec_error(o.spec + ": changed since the checkpoint in " + where +
                       " was written; run it afresh");
    if (!m.at("photons_option").is_null()) o.photons = m["photons_option"].get<uint64_t>();
    if (!m.at("seed_option").is_null()) o.seed = m["seed_option"].get<uint64_t>();
    o.csv_grid = o.csv_grid || m.at("csv_grid").get<bool>();
    if (o.checkpoint_every == 0) o.checkpoint_every = m.at("checkpoint_every").get<int>();
  } catch (const json::exception& e) {
    throw checkpoint_error(where + ": bad header: " + e.what());
  }
  if (o.out.empty()) o.out = o.resume;
  return c;
}

// The forward tracer in rounds: the photons are a prefix of the run's streams after every
// round, so its tallies are a valid checkpoint; integer sums make the pieces exact.
trace_result run_forward(const design& d, const run_options& o, progress_bar& bar,
                         const checkpoint_file* resume, const json& meta) {
  const scene& s = *d.scn;
  const uint64_t total = d.solver.photons;
  const uint64_t round = std::max<uint64_t>(65536, (total + 63) / 64);
  trace_result acc = empty_trace_result(s, d.solver.batches);
  uint64_t done = 0;
  if (resume) {
    byte_reader r(resume->state);
    done = r.u64();
    acc = read_tallies(r, acc);
    if (done != acc.ledger.emitted || done > total)
      throw checkpoint_error(checkpoint_path(o.resume) + ": photon count does not fit the run");
  }
  const auto save = [&] {
    byte_writer w;
    w.u64(done);
    write_tallies(w, acc);
    json m = meta;
    m["photons_done"] = done;
    write_checkpoint(o.out, {m, w.bytes()});
  };
  trace_settings ts;
  ts.seed = d.solver.seed;
  ts.threads = d.solver.threads;
  ts.max_bounces = d.solver.max_bounces;
  ts.batches = d.solver.batches;
  ts.cancel = o.cancel;
  bool partial = false;
  for (uint64_t rounds = 0; done < total;) {
    if (o.cancel && o.cancel->load()) {
      save();
      break;
    }
    ts.first_photon = done;
    ts.photons = std::min(round, total - done);
    ts.progress = [&](uint64_t k, uint64_t) { bar.update(done + k, total); };
    const trace_result r = trace_photons(s, ts);
    if (!r.complete) {  // interrupted inside the round: results keep it, the checkpoint not
      save();
      merge_results(acc, r, s.total_flux_lm());
      partial = true;
      break;
    }
    merge_results(acc, r, s.total_flux_lm());
    done += ts.photons;
    ++rounds;
    if (o.stop_after > 0 && done >= uint64_t(o.stop_after) * round && o.cancel)
      o.cancel->store(true);
    if (o.checkpoint_every > 0 && rounds % uint64_t(o.checkpoint_every) == 0 && done < total) save();
  }
  acc.photons_requested = total;
  acc.complete = done == total && !partial;
  return acc;
}

sppm_result run_sppm_checkpointed(const design& d, const run_options& o, progress_bar& bar,
                                  const checkpoint_file* resume, const json& meta) {
  sppm_settings ss = d.solver.sppm;
  sppm_state state;
  if (resume) {
    byte_reader r(resume->state);
    state.passes_done = int(r.u64());
    state.statistics = r.f64s();
    state.photons = read_tallies(r, empty_trace_result(*d.scn, ss.batches));
    ss.resume = &state;
  }
  ss.progress = [&](int done, int total) {
    bar.update(uint64_t(done), uint64_t(total));
    if (o.stop_after > 0 && done >= o.stop_after && o.cancel) o.cancel->store(true);
  };
  ss.cancel = o.cancel;
  ss.checkpoint_every = o.checkpoint_every;
  ss.checkpoint = [&](const sppm_state& st) {
    byte_writer w;
    w.u64(uint64_t(st.passes_done));
    w.f64s(st.statistics);
    write_tallies(w, st.photons);
    json m = meta;
    m["passes_done"] = st.passes_done;
    write_checkpoint(o.out, {m, w.bytes()});
  };
  return run_sppm(*d.scn, ss);
}

}  // namespace

int run_command(run_options o) {
  checkpoint_file resumed;
  const bool resuming = !o.resume.empty();
  if (resuming) resumed = prepare_resume(o);
  design d = load_design(o.spec);  // spec errors surface before anything is written
  if (o.photons) {
    if (*o.photons < uint64_t(d.solver.batches))
      throw spec_error(o.spec + ": --photons must be at least the batch count");
    d.solver.photons = *o.photons;
    // SPPM spreads the photons over its passes.
    auto& p = d.solver.sppm;
    p.photons_per_pass = std::max<uint64_t>(1, (*o.photons + uint64_t(p.passes) - 1) / uint64_t(p.passes));
  }
  if (o.seed) d.solver.seed = d.solver.sppm.seed = d.solver.path.seed = *o.seed;
  if (o.threads) d.solver.threads = d.solver.sppm.threads = d.solver.path.threads = *o.threads;
  if (d.solver.method == solver_method::path && (o.checkpoint_every > 0 || o.stop_after > 0))
    throw spec_error(o.spec + ": --checkpoint-every needs the sppm or forward solver (this spec "
                              "uses path)");
  const std::string spec_path = std::filesystem::absolute(o.spec).lexically_normal().string();
  const json meta = d.solver.method == solver_method::path ? json() : checkpoint_meta(o, d, spec_path);
  if (resuming) {
    for (const char* k : {"method", "photons", "passes", "photons_per_pass"})
      if (resumed.meta.at(k) != meta.at(k))
        throw checkpoint_error(checkpoint_path(o.resume) + ": the run's " + k + " was " +
                               resumed.meta.at(k).dump() + ", the spec now gives " + meta.at(k).dump());
  }

  progress_bar bar(!o.quiet, d.solver.method == solver_method::forward ? "photons" : "passes");
  run_record rec;
  rec.spec_name = d.name;
  rec.spec_file = o.spec;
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
  rec.warnings = d.warnings;
  for (const std::string& w : d.warnings) std::fprintf(stderr, "warning: %s: %s\n", o.spec.c_str(), w.c_str());
  const checkpoint_file* from = resuming ? &resumed : nullptr;

  if (d.solver.method == solver_method::forward) {
    rec.method = "forward";
    rec.result = run_forward(d, o, bar, from, meta);
  } else if (d.solver.method == solver_method::path) {
    rec.method = "path";
    path_settings ps = d.solver.path;
    ps.progress = [&](int done, int total) { bar.update(uint64_t(done), uint64_t(total)); };
    ps.cancel = o.cancel;
    const path_result pr = run_path_tracer(*d.scn, ps);
    // Same shape as the SPPM output; cells of a path-traced detector are independent.
    sppm_result as;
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
    rec.resolved_spec["solver"]["photons_per_pass"] = d.solver.sppm.photons_per_pass;
    rec.sppm = run_sppm_checkpointed(d, o, bar, from, meta);
    rec.result = rec.sppm->photons;
    rec.result.seconds = rec.sppm->seconds;
  }
  bar.finish();

  const run_report rep = reduce_run(rec);
  const json& warnings = rep.summary["warnings"];
  for (size_t i = d.warnings.size(); i < warnings.size(); ++i)
    std::fprintf(stderr, "warning: %s\n", warnings[i].get<std::string>().c_str());
  write_results(o.out, rec, rep, {.csv_grid = o.csv_grid});
  if (rec.result.complete) remove_checkpoint(o.out);
  if (o.cancel && o.cancel->load()) {
    std::fprintf(stderr, "interrupted: wrote what was computed (\"complete\": false) to %s\n",
                 o.out.c_str());
    if (rec.method != "path" && !rec.result.complete)
      std::fprintf(stderr, "continue with: lightguide run --resume %s\n", o.out.c_str());
    return exit_interrupted;
  }
  if (!o.quiet) print_table(rec, rep, o.out);
  else std::printf("results in %s\n", o.out.c_str());
  return 0;
}

}  // namespace lg
