#include "lightguide/design.h"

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
  s.photons = uint64_t(solver.integer_in("photons", int64_t(s.photons), 1, 1'000'000'000'000));
  s.seed = uint64_t(solver.integer_in("seed", int64_t(s.seed), 0, INT64_MAX));
  s.threads = int(solver.integer_in("threads", s.threads, 0, 1024));
  s.max_bounces = int(solver.integer_in("max_bounces", s.max_bounces, 1, 100'000'000));
  s.batches = int(solver.integer_in("batches", s.batches, 2, 1024));
  if (uint64_t(s.batches) > s.photons)
    solver.fail_key("batches", "must not exceed the photon count (" + std::to_string(s.photons) + ")");

  report_unknown_keys(*ctx);
  d.scn->commit();
  d.resolved = ctx->resolved;
  return d;
}

}  // namespace lg
