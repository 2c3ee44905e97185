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
#include "lightguide/path_filter_spec.h"
#include "lightguide/scene_obj.h"

namespace lg {
namespace {

struct rays_options {
  std::string spec, out;
  std::optional<uint64_t> photons, seed, keep, min_bounces;
  std::vector<std::string> hit, last;
  std::string fate, detector, cells;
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
  // The filters, each alone (to count what passes it) and all together (what is drawn).
  std::vector<std::pair<std::string, path_filter>> filters;
  path_filter all;
  const scene& s = *d.scn;
  try {
    for (const std::string& h : o.hit) {
      path_filter f;
      add_hit(f, s, h);
      add_hit(all, s, h);
      filters.push_back({"--hit " + h, f});
    }
    if (!o.fate.empty()) {
      path_filter f;
      set_fate(f, o.fate);
      set_fate(all, o.fate);
      filters.push_back({"--fate " + o.fate, f});
    }
    if (o.min_bounces) {
      path_filter f;
      f.min_bounces = int(*o.min_bounces);
      all.min_bounces = f.min_bounces;
      filters.push_back({"--min-bounces " + std::to_string(*o.min_bounces), f});
    }
    if (!o.cells.empty() && o.detector.empty()) throw path_filter_error("--cells needs --detector");
    if (!o.detector.empty()) {
      path_filter f;
      set_detector(f, s, o.detector, o.cells);
      set_detector(all, s, o.detector, o.cells);
      filters.push_back({"--detector " + o.detector + (o.cells.empty() ? "" : " --cells " + o.cells), f});
    }
    if (!o.last.empty()) {
      path_filter f;
      for (const std::string& l : o.last) add_last(f, s, l), add_last(all, s, l);
      std::string names;
      for (const std::string& l : o.last) names += (names.empty() ? "" : " ") + l;
      filters.push_back({"--last " + names, f});
    }
  } catch (const path_filter_error& e) {
    throw spec_error(o.spec + ": " + e.what());
  }
  const std::vector<photon_path> paths = trace_photon_paths(s, ts, 0.15 * diagonal);

  scene_obj_content content;
  content.detectors = true;
  for (photon_fate f : all_photon_fates)
    content.lines.push_back({std::string("rays/") + fate_name(f), fate_colour(f), {}});
  size_t untouched = 0, kept = 0, passed = 0;  // untouched: left the scene on the first segment
  std::vector<size_t> passing(filters.size(), 0);
  const size_t keep = o.keep ? size_t(*o.keep) : paths.size();
  for (const photon_path& p : paths) {
    for (size_t k = 0; k < filters.size(); ++k) passing[k] += filters[k].second.keeps(p.record, p.fate);
    if (!all.keeps(p.record, p.fate)) continue;
    ++passed;
    if (kept >= keep) continue;
    ++kept;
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
              o.spec.c_str(), kept, static_cast<unsigned long long>(ts.seed),
              o.out.c_str(), mtl.c_str());
  if (!filters.empty()) {
    const double traced = double(paths.size());
    std::printf("  of %zu photons traced:\n", paths.size());
    for (size_t k = 0; k < filters.size(); ++k)
      std::printf("    %-40s %8zu  %5.1f %%\n", filters[k].first.c_str(), passing[k],
                  100.0 * double(passing[k]) / traced);
    if (filters.size() > 1)
      std::printf("    %-40s %8zu  %5.1f %%\n", "all of them", passed, 100.0 * double(passed) / traced);
    if (kept < passed) std::printf("  drawn: the first %zu of them (--keep)\n", kept);
  }
  const double n = double(std::max<size_t>(kept, 1));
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
  app->add_option("--hit", opts->hit,
                  "draw only paths that met this surface (GEOMETRY_ID/ROLE, or a geometry id for "
                  "any of its roles); !NAME: never met it; repeatable, all must hold");
  app->add_option("--fate", opts->fate, "draw only paths that ended so: detected, absorbed, escaped, returned, terminated");
  add_count(app, "--min-bounces", opts->min_bounces, 0, 100'000'000,
            "draw only paths with at least this many surface interactions");
  app->add_option("--detector", opts->detector, "draw only paths that reached this detector's front");
  app->add_option("--cells", opts->cells, "with --detector: only those cells, X0:X1,Y0:Y1 (inclusive, 0-based)");
  app->add_option("--last", opts->last,
                  "draw only paths whose last surface met is this one (where escaped light left); "
                  "none: met none; repeatable: any of them");
  add_count(app, "--keep", opts->keep, 0, max_paths,
            "write at most this many of the paths that pass (default: all); -n sets how many are traced");
  return {app, [opts] { return run_rays(*opts); }};
}

}  // namespace lg
