// The eye path tracer with next-event estimation (method "path"; core/path_sampler.h has the
// path itself). Each point (detector cell, camera pixel) draws its samples from one stratified
// sequence (core/sampler.h), sample p * samples_per_pass + j in pass p, so results depend only
// on the seed. It cannot connect a light through glass or mirrors at a diffuse vertex: such
// paths are left to chance, which is what photon merging is for.
#pragma once

#include <atomic>
#include <functional>

#include "core/scene.h"
#include "core/sppm.h"

namespace lg {

struct path_settings {
  int passes = 32;            // one sample per pixel (or detector cell) per pass
  int samples_per_pass = 1;   // samples per pixel per pass
  int max_depth = 1000;       // vertices per path
  double time_limit_s = 0.0;  // 0: none
  uint64_t seed = 1;
  int threads = 0;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int pass_done, int passes)> progress;
};

struct path_result {
  int passes_done = 0;
  bool complete = true;
  double seconds = 0.0;
  std::vector<sppm_image> detectors;  // lux: E = pi x mean radiance over the cosine lobe
  std::vector<sppm_image> cameras;    // cd/m^2
  uint64_t segments = 0;
};

path_result run_path_tracer(const scene& s, const path_settings& settings);

}  // namespace lg
