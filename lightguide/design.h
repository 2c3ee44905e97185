// A design: a JSON spec loaded into a ready-to-trace scene plus solver settings.
//
// Top-level keys of a spec (millimetres, lumens, degrees):
//   name       string  required  shown in outputs
//   materials  object  {}        name -> material (see spec_materials.cpp)
//   geometry   array   required  geometry entries (see spec_geometry.cpp)
//   sources    array   required  at least one source (see spec_sources.cpp)
//   detectors  array   []        detectors (see spec_detectors.cpp)
//   solver     object  {}        see solver_settings below
//   variants   array   []        design variants for lightguide compare (lightguide/variants.h)
//   sweep      object or array   parameter sweeps for lightguide compare (lightguide/variants.h)
#pragma once

#include <memory>
#include <string>

#include "core/scene.h"
#include "core/solver_settings.h"
#include "lightguide/spec_node.h"
#include "lightguide/variants.h"

namespace lg {

// Solver keys (defaults in core/solver_settings.h):
//   method              string   "auto"   auto | sppm | forward | path (core/integrator.h)
//   seed                integer  1        >= 0; same spec and seed, same result
//   threads             integer  0        [0, 1024], 0 = all cores
//   passes              integer  32       sppm, auto, path: passes (an upper bound when a time
//                                         limit or target error is set; then 0 = none)
//   photons             integer  1000000  forward: photons in all; sppm, auto: spread over the
//                                         passes unless photons_per_pass is set
//   photons_per_pass    integer  photons / passes (open-ended runs: chosen by the program)
//   time_limit_s        number   0        >= 0, 0 = none: stop after the pass that crosses it
//   target_error        number   0        [0, 1), 0 = none: stop once the error bound of every
//                                         camera mean and detector flux is below this share of it
//   confidence          number   0.95     [0.5, 0.999999]: of every error bound
//   max_bounces         integer  10000    photon surface interactions before termination
//   batches             integer  16       [2, 1024] photon batches for histogram errors
//   replicates          integer  8        [2, 256] sppm, auto, path: independent groups of
//                                         passes for error bars (core/replicate_stats.h)
//   kernel_schedule     string   "adaptive"  sppm, auto: adaptive | classic (core/kernel_estimate.h)
//   alpha               number   2/3      classic: [0.01, 1) surface kernel shrink factor
//   alpha_cone          number   1/2      classic: [0.01, 1) cone kernel (4-D) shrink factor
//   initial_radius_mm   number   auto     [1e-6, 1e7]: first kernel radius (auto: the eye sample's
//                                         footprint; classic: from scene area and photons)
//   initial_cone_deg    number   auto     [0.001, 90): first cone half-angle (auto: the footprint;
//                                         classic: 20 degrees)
//   max_specular_depth  integer  8        >= 1: specular vertices before merging photons
//   cone_gathering      boolean  true     false drops paths at the depth limit (pbrt-v4 SPPM)
//   samples_per_pass    integer  1        path: samples per pixel or detector cell per pass
//   max_depth           integer  1000     path, auto: vertices per eye path
// With only time_limit_s or target_error (no passes or photons), a run goes on pass after pass
// until it is met.

struct design {
  std::string name;
  std::string file;  // as given
  std::unique_ptr<scene> scn;
  solver_settings solver;
  json resolved;  // the spec as used, defaults filled in
  std::vector<variant> variants;  // "base" first, then variants and sweep points
  std::vector<std::string> warnings;  // lightguide/scene_checks.h: runs, but probably wrong
  std::vector<std::string> inputs;    // files read besides the spec (meshes, photometric and ray files), as opened
  std::vector<ray_file_limit> ray_limits;  // the ray_file sources' count rules
  uint64_t counter_bytes = 0;  // detector counters of one worker thread (core/memory_budget.h)
  uint64_t budget_used = 0;    // the memory budget the spec's files take (tables, rays)
};

// The photon total the settings fix (forward: photons; sppm, auto: passes x photons per
// pass); 0 when it is open (a time limit, a target error, a pass size the program picks).
uint64_t run_photon_total(const solver_settings& s);
// Throws spec_error naming the ray_file source when a run of `total` photons (0: open-ended)
// would take a file's rays more than once without "reuse": true. `given` names what set the
// count when it is not the spec ("--photons 5000", "-n 300"; "" for the spec's solver).
void check_ray_file_limits(const design& d, uint64_t total, const std::string& given);
// Worker threads within the memory budget: solver.threads 0 (all cores) becomes at most the
// count whose detector counters fit; an explicit count that does not fit is a spec_error
// naming `given` ("solver threads", or the option that set it: "--threads 64").
void fit_threads_to_budget(design& d, const std::string& given);

// The spec with every file it names made absolute against base_dir (the spec's folder): the
// "file" of each geometry entry (meshes) and of each source (ies, ray_file). compare and
// optimize write their runs' specs into run folders; a relative path there would point into
// the run folder.
json with_absolute_paths(json spec, const std::string& base_dir);

// Throws spec_error ("FILE: /pointer: message") on any problem, including unreadable files.
design load_design(const std::string& path);
design load_design_from_text(const std::string& text, const std::string& file,
                             const std::string& base_dir);

}  // namespace lg
