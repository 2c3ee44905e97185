// A plain eye path tracer with next-event estimation, for comparison with SPPM (method
// "path"). Paths follow specular surfaces, sample Lambertian lobes by their cosine and connect
// every diffuse vertex to a light by a shadow ray; emission is counted directly only at the
// end of a purely specular chain (the light sample covers it otherwise). It cannot connect a
// light through glass or mirrors: the paths light guides live on are left to chance, which is
// why SPPM exists.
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
