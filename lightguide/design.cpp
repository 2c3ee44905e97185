#include "lightguide/scene_checks.h"
#include "lightguide/design.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lightguide/spec_build.h"

namespace lg {

design load_design(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw spec_error(path + ": cannot open the spec file");
  std::ostringstream text;
  text << in.rdbuf();
  std::string base = std::filesystem::path(path).parent_path().string();
  return load_design_from_text(text.str(), path, base.empty() ? "." : base);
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
  const json empty = json::object();
  const spec_node solver = root.has("solver") ? root.child("solver")
                                              : spec_node(ctx, &empty, json::json_pointer("/solver"));
  solver.require_object();
  const std::string method = solver.string("method", "sppm");
  if (method == "sppm")
    s.method = solver_method::sppm;
  else if (method == "forward")
    s.method = solver_method::forward;
  else if (method == "path")
    s.method = solver_method::path;
  else
    solver.fail_key("method", "unknown method '" + method + "' (valid: sppm, forward, path)");
  s.seed = uint64_t(solver.integer_in("seed", int64_t(s.seed), 0, INT64_MAX));
  s.threads = int(solver.integer_in("threads", s.threads, 0, 1024));
  if (s.method == solver_method::path) {
    for (const char* key : {"photons", "max_bounces", "batches"})
      if (solver.has(key)) solver.fail_key(key, "is a photon setting; method 'path' traces none");
  } else {
    s.photons = uint64_t(solver.integer_in("photons", int64_t(s.photons), 1, 1'000'000'000'000));
    s.max_bounces = int(solver.integer_in("max_bounces", s.max_bounces, 1, 100'000'000));
    s.batches = int(solver.integer_in("batches", s.batches, 2, 1024));
    if (uint64_t(s.batches) > s.photons)
      solver.fail_key("batches", "must not exceed the photon count (" + std::to_string(s.photons) + ")");
  }

  sppm_settings& p = s.sppm;
  const bool sppm = s.method == solver_method::sppm, path = s.method == solver_method::path;
  const auto sppm_only = [&](const char* key) {
    if (!sppm && solver.has(key)) solver.fail_key(key, "is an sppm setting; method is '" + method + "'");
    return sppm;
  };
  const auto path_only = [&](const char* key) {
    if (!path && solver.has(key)) solver.fail_key(key, "is a path setting; method is '" + method + "'");
    return path;
  };
  if (path) {
    path_settings& q = s.path;
    q.passes = int(solver.integer_in("passes", q.passes, 1, 1'000'000));
    q.time_limit_s = solver.number_in("time_limit_s", 0.0, 0.0, HUGE_VAL);
    q.seed = s.seed;
    q.threads = s.threads;
  } else if (sppm_only("passes")) {
    p.passes = int(solver.integer_in("passes", p.passes, 1, 1'000'000));
  }
  if (path_only("samples_per_pass"))
    s.path.samples_per_pass = int(solver.integer_in("samples_per_pass", 1, 1, 1'000'000));
  if (path_only("max_depth")) s.path.max_depth = int(solver.integer_in("max_depth", 1000, 1, 1'000'000));
  if (sppm_only("photons_per_pass")) {
    const bool both = solver.has("photons_per_pass") && solver.has("photons");
    const int64_t fallback = int64_t((s.photons + uint64_t(p.passes) - 1) / uint64_t(p.passes));
    p.photons_per_pass = uint64_t(solver.integer_in("photons_per_pass", fallback, 1, 1'000'000'000'000));
    // Both may be given when they agree (as in a resolved spec written by a run).
    if (both && p.photons_per_pass * uint64_t(p.passes) != s.photons)
      solver.fail_key("photons_per_pass", "photons must equal passes x photons_per_pass (" +
                                              std::to_string(p.photons_per_pass * uint64_t(p.passes)) +
                                              "), or give only one of them");
    s.photons = p.photons_per_pass * uint64_t(p.passes);
    solver.record("photons", s.photons);
  }
  if (sppm_only("alpha")) p.alpha = solver.number_in("alpha", p.alpha, 0.0, 1.0, true, true);
  if (sppm_only("alpha_cone")) p.alpha_cone = solver.number_in("alpha_cone", p.alpha_cone, 0.0, 1.0, true, true);
  if (sppm_only("initial_radius_mm") && solver.has("initial_radius_mm"))
    p.initial_radius_mm = solver.number_in("initial_radius_mm", std::nullopt, 0.0, HUGE_VAL, true);
  if (sppm_only("initial_cone_deg") && solver.has("initial_cone_deg"))
    p.initial_cone_deg = solver.number_in("initial_cone_deg", std::nullopt, 0.0, 90.0, true, true);
  if (sppm_only("max_specular_depth"))
    p.max_specular_depth = int(solver.integer_in("max_specular_depth", p.max_specular_depth, 1, 100000));
  if (!path && sppm_only("time_limit_s")) p.time_limit_s = solver.number_in("time_limit_s", 0.0, 0.0, HUGE_VAL);
  if (sppm_only("cone_gathering")) p.cone_gathering = solver.boolean("cone_gathering", true);
  p.seed = s.seed;
  p.threads = s.threads;
  p.max_bounces = s.max_bounces;
  p.batches = s.batches;
  if (s.method == solver_method::forward && !d.scn->cameras().empty())
    root.fail_key("detectors", "luminance cameras need method 'sppm' or 'path'");

  d.variants = read_variants(root);
  report_unknown_keys(*ctx);
  d.scn->commit();
  d.resolved = ctx->resolved;
  d.warnings = scene_warnings(*d.scn);
  return d;
}

}  // namespace lg
