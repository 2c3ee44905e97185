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
#include "core/path_tracer.h"
#include "core/sppm.h"
#include "lightguide/spec_node.h"
#include "lightguide/variants.h"

namespace lg {

// Solver keys, with their defaults in one place (sppm_settings holds the SPPM ones).
//   method              string   "sppm"   sppm | forward (histogram photon tracer) | path (eye
//                                         path tracer with next-event estimation, to compare)
//   photons             integer  1000000  total photons: forward traces them; sppm splits
//                                         them over its passes unless photons_per_pass is set
//   seed                integer  1        >= 0; same spec and seed, same result
//   threads             integer  0        [0, 1024], 0 = all cores
//   max_bounces         integer  10000    photon surface interactions before termination
//   batches             integer  16       [2, 1024] batches for histogram standard errors
//   passes              integer  32       sppm passes
//   photons_per_pass    integer  photons / passes
//   alpha               number   2/3      (0, 1) surface kernel shrink factor
//   alpha_cone          number   1/2      (0, 1) cone kernel (4-D) shrink factor
//   initial_radius_mm   number   auto     > 0: from scene area and photons per pass
//   initial_cone_deg    number   auto     (0, 90): 20 degrees
//   max_specular_depth  integer  8        >= 1: specular vertices before the cone estimate
//   time_limit_s        number   0        >= 0, 0 = none: stop after the pass that crosses it
//   cone_gathering      boolean  true     false drops paths at the depth limit (pbrt-v4 SPPM)
//   samples_per_pass    integer  1        path: samples per pixel or detector cell per pass
//   max_depth           integer  1000     path: vertices per eye path (Russian roulette too)
// passes and time_limit_s apply to path as well.
enum class solver_method { sppm, forward, path };

struct solver_settings {
  solver_method method = solver_method::sppm;
  uint64_t photons = 1'000'000;
  uint64_t seed = 1;
  int threads = 0;
  int max_bounces = 10'000;
  int batches = 16;
  sppm_settings sppm;  // passes, photons_per_pass, kernels, depth, time limit
  path_settings path;  // passes, samples_per_pass, max_depth, time limit
};

struct design {
  std::string name;
  std::string file;  // as given
  std::unique_ptr<scene> scn;
  solver_settings solver;
  json resolved;  // the spec as used, defaults filled in
  std::vector<variant> variants;  // "base" first, then variants and sweep points
  std::vector<std::string> warnings;  // lightguide/scene_checks.h: runs, but probably wrong
};

// Throws spec_error ("FILE: /pointer: message") on any problem, including unreadable files.
design load_design(const std::string& path);
design load_design_from_text(const std::string& text, const std::string& file,
                             const std::string& base_dir);

}  // namespace lg
