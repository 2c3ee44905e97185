// A design: a JSON spec loaded into a ready-to-trace scene plus solver settings.
//
// Top-level keys of a spec (millimetres, lumens, degrees):
//   name       string  required  shown in outputs
//   materials  object  {}        name -> material (see spec_materials.cpp)
//   geometry   array   required  geometry entries (see spec_geometry.cpp)
//   sources    array   required  at least one source (see spec_sources.cpp)
//   detectors  array   []        detectors (see spec_detectors.cpp)
//   solver     object  {}        see solver_settings below
#pragma once

#include <memory>
#include <string>

#include "core/scene.h"
#include "lightguide/spec_node.h"

namespace lg {

// Solver keys, with their defaults in one place.
//   photons      integer  1000000  [1, 1e12]  photons traced
//   seed         integer  1        >= 0       random seed; same seed, same result
//   threads      integer  0        [0, 1024]  worker threads, 0 = all cores
//   max_bounces  integer  10000    >= 1       surface interactions before a photon is terminated
//   batches      integer  16       [2, 1024]  independent batches for standard errors
struct solver_settings {
  uint64_t photons = 1'000'000;
  uint64_t seed = 1;
  int threads = 0;
  int max_bounces = 10'000;
  int batches = 16;
};

struct design {
  std::string name;
  std::string file;  // as given
  std::unique_ptr<scene> scn;
  solver_settings solver;
  json resolved;  // the spec as used, defaults filled in
};

// Throws spec_error ("FILE: /pointer: message") on any problem, including unreadable files.
design load_design(const std::string& path);
design load_design_from_text(const std::string& text, const std::string& file,
                             const std::string& base_dir);

}  // namespace lg
