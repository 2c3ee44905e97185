#include "cli/rays_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "cli/count_option.h"
#include "cli/private_write.h"
#include "cli/signals.h"
#include "core/photon_paths.h"
#include "lightguide/design.h"
#include "lightguide/scene_obj.h"

namespace lg {
namespace {

struct rays_options {
  std::string spec, out;
  std::optional<uint64_t> photons, seed;
};

constexpr uint64_t max_paths = 1'000'000;  // beyond that the file is too large to look at

std::array<double, 3> fate_colour(photon_fate f) {
  switch (f) {
    case photon_fate::detected: return {0.15, 0.75, 0.2};
    case photon_fate::absorbed: return {0.85, 0.15, 0.15};
    case photon_fate::escaped: return {0.25, 0.45, 1.0};
    case photon_fate::returned: return {0.8, 0.25, 0.8};
    case photon_fate::terminated: return {1.0, 0.6, 0.0};
  }
  return {0.5, 0.5, 0.5};
}

int run_rays(const rays_options& o) {
  if (std::filesystem::path(o.out).extension() != ".obj")
    throw spec_error(o.out + ": the rays file must end in .obj");
  check_writable_target(o.out);
  const design d = load_design(o.spec);
  if (d.scn->sources().empty()) throw spec_error(o.spec + ": /sources: the design has no sources");

  trace_settings ts;
  ts.photons = o.photons.value_or(200);
  // The first photons of a forward run: a ray file's rays are taken once each, as in run.
  check_ray_file_limits(d, ts.photons, "-n " + std::to_string(ts.photons));
  ts.seed = o.seed.value_or(d.solver.seed);
  ts.max_bounces = d.solver.max_bounces;
  ts.batches = d.solver.batches;
  const double diagonal = d.scn->bounds().isEmpty() ? 1.0 : d.scn->bounds().diagonal().norm();
  const std::vector<photon_path> paths = trace_photon_paths(*d.scn, ts, 0.15 * diagonal);

  scene_obj_content content;
  content.detectors = true;
  for (photon_fate f : all_photon_fates)
    content.lines.push_back({std::string("rays/") + fate_name(f), fate_colour(f), {}});
  size_t untouched = 0;  // left the scene on the first segment
  for (const photon_path& p : paths) {
    content.lines[size_t(p.fate)].lines.push_back(p.points);
    if (p.points.size() == 2 && (p.fate == photon_fate::escaped || p.fate == photon_fate::returned))
      ++untouched;
  }

  set_loading(false);  // from here the file is written whole, then a signal ends the command
  const std::string mtl = std::filesystem::path(mtl_path_for(o.out)).filename().string();
  write_privately(o.out, {mtl}, [&](const std::filesystem::path& tmp) {
    write_scene_obj(tmp.string(), *d.scn, content);
  });
  if (interrupted().load()) {
    std::fprintf(stderr, "interrupted: %s was written\n", o.out.c_str());
    return 130;
  }

  std::printf("%s: %zu photon paths (seed %llu) -> %s (with the scene; colours in %s)\n",
              o.spec.c_str(), paths.size(), static_cast<unsigned long long>(ts.seed),
              o.out.c_str(), mtl.c_str());
  const double n = double(paths.size());
  for (size_t f = 0; f < all_photon_fates.size(); ++f)
    std::printf("  %-11s %8zu  %5.1f %%  group %s\n", fate_name(all_photon_fates[f]),
                content.lines[f].lines.size(), 100.0 * double(content.lines[f].lines.size()) / n,
                content.lines[f].name.c_str());
  if (untouched > 0)
    std::printf("  %zu of them (%.1f %%) left the scene without touching anything%s\n", untouched,
                100.0 * double(untouched) / n,
                double(untouched) > 0.25 * n ? ": check that the sources face the guide" : "");
  return 0;
}

}  // namespace

rays_subcommand add_rays_command(CLI::App& parent) {
  auto opts = std::make_shared<rays_options>();
  CLI::App* app = parent.add_subcommand(
      "rays", "draw photon paths by fate over the scene (OBJ), to check sources and aim");
  app->add_option("spec", opts->spec, "design spec (JSON)")->required();
  app->add_option("-o,--output", opts->out, "OBJ file to write (FILE.mtl goes beside it)")
      ->required();
  add_count(app, "-n,--photons", opts->photons, 1, max_paths,
            "photon paths to draw: 200 (default), 1e3, ... up to 1e6");
  add_count(app, "--seed", opts->seed, 0, uint64_t(INT64_MAX),
            "random seed, overrides solver.seed: a whole number in [0, 2^63 - 1]");
  return {app, [opts] { return run_rays(*opts); }};
}

}  // namespace lg
