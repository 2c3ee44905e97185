#include "lightguide/scene_checks.h"
#include "lightguide/design.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <tbb/info.h>

#include "core/input_file.h"
#include "lightguide/spec_build.h"

namespace lg {

namespace {

// Detector memory: every cell and pixel holds estimates, and the photon tracers keep one
// counter per cell (detector, far-field and angular) and batch in each worker thread, plus
// the merged copies (core/memory_budget.h). The cells are capped in all, the counters by the
// memory budget for all threads together, so that a typo in "cells" or "batches" is an error
// naming the detector, not an allocation of tens of gigabytes.
constexpr uint64_t max_cells = 4096ull * 4096ull;    // all detectors and cameras together

uint64_t cells_of(const json& e, const char* key) {
  return e.contains(key) && e[key].is_array() && e[key].size() == 2
             ? e[key][0].get<uint64_t>() * e[key][1].get<uint64_t>()
             : 0;
}

// Counter bytes of one copy (one thread's tallies), checked detector by detector against
// the budget for one worker thread (the least a run takes).
uint64_t check_detector_budget(const spec_node& root, const solver_settings& s) {
  if (!root.has("detectors")) return 0;
  const json& list = root.value()["detectors"];
  uint64_t cells = 0, tallied = 0;
  const memory_budget& budget = root.context().budget;
  for (size_t i = 0; i < list.size(); ++i) {
    const json& e = list[i];
    const char* key = e.contains("cells") ? "cells" : e.contains("pixels") ? "pixels" : nullptr;
    if (!key) continue;
    // Read and range-checked by the detector reader already.
    const uint64_t n = cells_of(e, key);
    cells += n;
    if (std::string(key) == "cells" && s.method != solver_method::path) tallied += n + cells_of(e, "angular_cells");
    const std::string at = "/detectors/" + std::to_string(i) + "/" + key;
    if (cells > max_cells)
      throw spec_error(root.context().file, at,
                       "the detectors and cameras hold " + std::to_string(cells) +
                           " cells and pixels up to here (at most " + std::to_string(max_cells) +
                           " in all)");
    const uint64_t copy = 8 * tallied * uint64_t(s.batches);
    if (!budget.fits(copy * (1 + counter_copies)))
      throw spec_error(root.context().file, at,
                       std::to_string(tallied) + " detector cells x " + std::to_string(s.batches) +
                           " batches need " + memory_text(copy) + " of counters per thread and " +
                           memory_text(copy * (1 + counter_copies)) + " on one thread with the merged copies" +
                           (budget.used() > 0 ? " besides the " + memory_text(budget.used()) + " the spec's files take" : "") +
                           ", beyond lightguide's memory budget of " + memory_text(budget.limit()) +
                           " (all threads together): use fewer cells or batches");
  }
  return 8 * tallied * uint64_t(s.batches);
}

void read_solver(const spec_node& root, const std::shared_ptr<spec_context>& ctx, const scene& scn,
                 solver_settings& s) {
  const json empty = json::object();
  const spec_node solver = root.has("solver") ? root.child("solver")
                                              : spec_node(ctx, &empty, json::json_pointer("/solver"));
  solver.require_object();
  const std::string method = solver.string("method", "auto");
  if (method == "auto") s.method = solver_method::automatic;
  else if (method == "sppm") s.method = solver_method::sppm;
  else if (method == "forward") s.method = solver_method::forward;
  else if (method == "path") s.method = solver_method::path;
  else solver.fail_key("method", "unknown method '" + method + "' (valid: auto, sppm, forward, path)");
  const bool forward = s.method == solver_method::forward, path = s.method == solver_method::path;
  const bool merging = !forward && !path;
  // A key that the method does not read is an error naming the method.
  const auto only = [&](const char* key, bool allowed, const char* who) {
    if (!allowed && solver.has(key))
      solver.fail_key(key, std::string("is ") + who + " setting; method is '" + method + "'");
    return allowed;
  };
  s.seed = uint64_t(solver.integer_in("seed", int64_t(s.seed), 0, INT64_MAX));
  s.threads = int(solver.integer_in("threads", s.threads, 0, 1024));
  s.time_limit_s = solver.number_in("time_limit_s", 0.0, 0.0, 1e9);
  s.target_error = solver.number_in("target_error", 0.0, 0.0, 1.0, false, true);
  // Near 1 the normal quantile of 0.5 + confidence / 2 becomes infinite (an infinite bound);
  // below 0.5 a bound says little.
  s.confidence = solver.number_in("confidence", s.confidence, 0.5, 0.999999);
  // With a time limit or a target error, passes and photons are upper bounds (0: none).
  const bool limited = s.time_limit_s > 0.0 || s.target_error > 0.0;
  const int64_t lowest = limited ? 0 : 1;
  if (only("max_bounces", !path, "a photon")) {
    s.max_bounces = int(solver.integer_in("max_bounces", s.max_bounces, 1, 100'000'000));
    s.batches = int(solver.integer_in("batches", s.batches, 2, 1024));
  }
  only("batches", !path, "a photon");
  only("photons", !path, "a photon");
  if (forward)
    s.photons = uint64_t(solver.integer_in("photons", limited ? 0 : int64_t(s.photons), lowest,
                                           1'000'000'000'000));
  if (only("passes", !forward, "an eye-path")) {
    s.passes = int(solver.integer_in("passes", limited && !solver.has("photons") ? 0 : s.passes,
                                     lowest, 1'000'000));
    s.replicates = int(solver.integer_in("replicates", s.replicates, 2, 256));
  }
  only("replicates", !forward, "an eye-path");
  if (only("samples_per_pass", path, "a path"))
    s.samples_per_pass = int(solver.integer_in("samples_per_pass", 1, 1, 1'000'000));
  if (only("guiding", path || s.method == solver_method::automatic, "a path/auto"))
    s.guiding = solver.boolean("guiding", s.guiding);
  if (only("max_depth", !forward, "an eye-path"))
    s.max_depth = int(solver.integer_in("max_depth", s.max_depth, 1, 1'000'000));
  if (only("photons_per_pass", merging, "an sppm/auto")) {
    const bool given_photons = solver.has("photons");
    const uint64_t photons = given_photons ? uint64_t(solver.integer_in("photons", std::nullopt, lowest,
                                                                        1'000'000'000'000))
                                           : 0;
    size_t eye_points = 0;
    for (const auto& c : scn.cameras()) eye_points += size_t(c.pixel_count());
    for (const auto& det : scn.detectors()) eye_points += size_t(det.cell_count());
    // auto without a photon budget: the program picks and adapts the pass size (0).
    const bool automatic = s.method == solver_method::automatic && photons == 0;
    uint64_t fallback = automatic ? 0 : s.pass_photons(eye_points);
    if (s.passes > 0 && photons > 0) fallback = (photons + uint64_t(s.passes) - 1) / uint64_t(s.passes);
    else if (s.passes > 0 && !limited && !automatic)
      fallback = (s.photons + uint64_t(s.passes) - 1) / uint64_t(s.passes);
    s.photons_per_pass = uint64_t(solver.integer_in("photons_per_pass", int64_t(fallback),
                                                    automatic ? 0 : 1, 1'000'000'000'000));
    // Both may be given when they agree (as in a resolved spec written by a run).
    if (photons > 0 && solver.has("photons_per_pass") && s.passes > 0 &&
        s.photons_per_pass * uint64_t(s.passes) != photons)
      solver.fail_key("photons_per_pass", "photons must equal passes x photons_per_pass (" +
                                              std::to_string(s.photons_per_pass * uint64_t(s.passes)) +
                                              "), or give only one of them");
    if (s.passes == 0 && photons > 0 && s.photons_per_pass > 0) {
      s.passes = int(std::min<uint64_t>(1'000'000, (photons + s.photons_per_pass - 1) / s.photons_per_pass));
      solver.record("passes", s.passes);
    }
    s.photons = uint64_t(s.passes) * s.photons_per_pass;
    solver.record("photons", s.photons);
  }
  if (!path && s.photons > 0 && uint64_t(s.batches) > s.photons && s.photons_per_pass != 0)
    solver.fail_key("batches", "must not exceed the photon count (" + std::to_string(s.photons) + ")");
  if (only("kernel_schedule", merging, "an sppm/auto")) {
    const std::string k = solver.string("kernel_schedule", "adaptive");
    if (k == "adaptive") s.schedule = kernel_schedule::adaptive;
    else if (k == "classic") s.schedule = kernel_schedule::classic;
    else solver.fail_key("kernel_schedule", "unknown schedule '" + k + "' (valid: adaptive, classic)");
  }
  const bool classic = merging && s.schedule == kernel_schedule::classic;
  if (merging && !classic)
    for (const char* key : {"alpha", "alpha_cone"})
      if (solver.has(key)) solver.fail_key(key, "is a kernel_schedule 'classic' setting (the schedule is 'adaptive')");
  // An alpha near 0 shrinks r^2 by up to that factor per pass: kernels would underflow to 0
  // within a few dozen passes. The smallest radius and cone keep areas and solid angles normal.
  if (only("alpha", classic, "an sppm"))
    s.alpha = solver.number_in("alpha", s.alpha, 0.01, 1.0, false, true);
  if (only("alpha_cone", classic, "an sppm"))
    s.alpha_cone = solver.number_in("alpha_cone", s.alpha_cone, 0.01, 1.0, false, true);
  if (only("initial_radius_mm", merging, "an sppm/auto") && solver.has("initial_radius_mm"))
    s.initial_radius_mm = solver.length("initial_radius_mm");
  if (only("initial_cone_deg", merging, "an sppm/auto") && solver.has("initial_cone_deg"))
    s.initial_cone_deg =
        solver.number_in("initial_cone_deg", std::nullopt, 1e-3, 90.0, false, true);
  if (only("max_specular_depth", merging, "an sppm/auto"))
    s.max_specular_depth = int(solver.integer_in("max_specular_depth", s.max_specular_depth, 1, 100000));
  if (only("cone_gathering", merging, "an sppm/auto")) s.cone_gathering = solver.boolean("cone_gathering", true);
  if (path && !scn.far_fields().empty()) {
    const json& list = root.value()["detectors"];
    for (size_t i = 0; i < list.size(); ++i)
      if (list[i].value("type", "") == "far_field")
        throw spec_error(root.context().file, "/detectors/" + std::to_string(i),
                         "a far_field detector bins the photons that leave the scene, and method "
                         "'path' traces none: use method 'forward', 'sppm' or 'auto'");
  }
  // Forward: meters read the photons crossing their apertures; cameras need eye paths.
  if (forward && !scn.cameras().empty()) {
    const json& list = root.value()["detectors"];
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string type = list[i].value("type", "");
      const std::string at = "/detectors/" + std::to_string(i);
      if (type == "luminance_camera")
        throw spec_error(root.context().file, at, "a luminance camera needs eye paths: method 'auto', 'sppm' or 'path'");
      if (type == "luminance_meter" && !(list[i].value("aperture_radius_mm", 0.0) > 0.0))
        throw spec_error(root.context().file, at + "/aperture_radius_mm",
                         "method 'forward' counts the photons crossing a meter's aperture: it needs "
                         "aperture_radius_mm > 0 (a point meter needs eye paths: method 'auto', 'sppm' or 'path')");
    }
  }
  try {
    s.check();
  } catch (const std::invalid_argument& e) {
    solver.fail(e.what());
  }
}

}  // namespace

uint64_t run_photon_total(const solver_settings& s) {
  if (s.method == solver_method::path) return 0;
  if (s.method == solver_method::forward) return s.photons;
  return s.passes > 0 && s.photons_per_pass > 0 ? uint64_t(s.passes) * s.photons_per_pass : 0;
}

void check_ray_file_limits(const design& d, uint64_t total, const std::string& given) {
  const std::string by = given.empty() ? "solver photons" : given;
  for (const ray_file_limit& r : d.ray_limits) {
    if (r.reuse) continue;
    if (total > r.rays)
      throw spec_error(d.file, r.pointer,
                       r.file + " holds " + std::to_string(r.rays) + " rays, and the run traces " +
                           std::to_string(total) + " photons" + (given.empty() ? "" : " (" + given + ")") +
                           ": rays are taken without replacement, so lower " + by + " to at most " +
                           std::to_string(r.rays) + " or set \"reuse\": true");
    if (total == 0)
      throw spec_error(d.file, r.pointer,
                       r.file + " holds " + std::to_string(r.rays) + " rays, and the run's photon count is "
                       "not fixed (time_limit_s, target_error or a pass size the program picks): give solver "
                       "photons (at most " + std::to_string(r.rays) + ") or set \"reuse\": true to reuse "
                       "the rays once the file is exhausted");
  }
}

void fit_threads_to_budget(design& d, const std::string& given) {
  if (d.counter_bytes == 0) return;
  const uint64_t room = memory_budget_bytes - std::min(memory_budget_bytes, d.budget_used);
  const uint64_t fit = room / d.counter_bytes;  // copies that fit; at least 1 + counter_copies (checked)
  const uint64_t most = fit > counter_copies ? fit - counter_copies : 0;
  if (d.solver.threads == 0) {
    // All cores, as many as the counters leave room for (results never depend on threads).
    const uint64_t cores = uint64_t(tbb::info::default_concurrency());
    if (cores > most) d.solver.threads = int(std::max<uint64_t>(1, most));
    return;
  }
  if (uint64_t(d.solver.threads) > most)
    throw spec_error(d.file + ": " + (given == "solver threads" ? "/solver/threads" : given) + ": " +
                     std::to_string(d.solver.threads) + " threads need " + memory_text(d.counter_bytes) + " of detector counters each, " +
                         memory_text(d.counter_bytes * (uint64_t(d.solver.threads) + counter_copies)) +
                         " with the merged copies, beyond lightguide's memory budget of " +
                         memory_text(memory_budget_bytes) + " (all threads together): at most " +
                         std::to_string(most) + " threads fit, or use fewer cells or batches");
}

json with_absolute_paths(json spec, const std::string& base_dir) {
  const std::filesystem::path base = std::filesystem::absolute(base_dir.empty() ? "." : base_dir);
  for (const char* list : {"geometry", "sources"}) {
    if (!spec.is_object() || !spec.contains(list) || !spec[list].is_array()) continue;
    for (json& e : spec[list])
      if (e.is_object() && e.contains("file") && e["file"].is_string() &&
          std::filesystem::path(e["file"].get<std::string>()).is_relative())
        e["file"] = (base / e["file"].get<std::string>()).lexically_normal().string();
  }
  return spec;
}

design load_design(const std::string& path) {
  std::string text;
  try {
    text = read_input_file(path, max_spec_bytes, "a spec file");
  } catch (const input_file_error& e) {
    throw spec_error(e.what());
  }
  std::string base = std::filesystem::path(path).parent_path().string();
  return load_design_from_text(text, path, base.empty() ? "." : base);
}

design load_design_from_text(const std::string& text, const std::string& file,
                             const std::string& base_dir) {
  auto ctx = std::make_shared<spec_context>();
  ctx->file = file;
  ctx->base_dir = base_dir;
  ctx->root = parse_spec_text(text, file);
  const spec_node root(ctx, &ctx->root, json::json_pointer());
  root.require_object();

  design d;
  d.file = file;
  d.name = root.string("name");
  d.scn = std::make_unique<scene>();
  build_state st{*d.scn, {}, {}};

  if (root.has("materials")) read_materials(root.child("materials"), st);

  const auto read_list = [&](const char* key, bool required, auto&& read_entry) {
    if (!root.has(key)) {
      if (required) root.fail_key(key, "is required");
      return;
    }
    const spec_node list = root.child(key);
    if (!list.is_array()) list.fail("must be an array, got " + json_type_name(list.value()));
    if (required && list.size() == 0) list.fail("must not be empty");
    for (size_t i = 0; i < list.size(); ++i) read_entry(list.element(i), st);
  };
  read_list("geometry", false, read_geometry_entry);
  read_list("sources", true, read_source_entry);
  read_list("detectors", false, read_detector_entry);

  solver_settings& s = d.solver;
  read_solver(root, ctx, *d.scn, s);
  d.counter_bytes = check_detector_budget(root, s);
  d.budget_used = ctx->budget.used();
  fit_threads_to_budget(d, "solver threads");
  d.ray_limits = ctx->ray_limits;
  check_ray_file_limits(d, run_photon_total(s), "");
  d.variants = read_variants(root);
  // lightguide optimize reads this block (cli/optimize_spec.h); run ignores it, validate checks it.
  root.has("optimize");
  report_unknown_keys(*ctx);
  try {
    d.scn->commit();
  } catch (const detector_placement_error& e) {
    // The spec entry of the detector (its index in the list counts cameras and far fields).
    std::string at = "/detectors";
    const json& list = root.value()["detectors"];
    const std::string& id = d.scn->detectors()[size_t(e.detector)].id;
    for (size_t i = 0; i < list.size(); ++i)
      if (list[i].is_object() && list[i].value("id", "") == id) at += "/" + std::to_string(i);
    throw spec_error(file, at, e.what());
  }
  d.resolved = ctx->resolved;
  d.inputs = ctx->inputs;
  d.warnings = scene_warnings(*d.scn);
  return d;
}

}  // namespace lg
