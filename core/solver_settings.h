// Solver settings with their defaults in one place (the spec reader, lightguide/design.cpp,
// documents the keys and checks their ranges; check() the cross-field rules).
#pragma once

#include <cstdint>
#include <string>

namespace lg {

enum class solver_method { automatic, sppm, forward, path };
enum class kernel_schedule { adaptive, classic };

const char* method_name(solver_method m);  // "auto", "sppm", "forward", "path"

struct solver_settings {
  solver_method method = solver_method::automatic;
  uint64_t seed = 1;
  int threads = 0;  // 0 = all cores

  // Work. passes = 0 means open-ended: passes go on until target_error or time_limit_s.
  int passes = 32;                 // sppm, auto, path
  uint64_t photons_per_pass = 0;   // sppm, auto; 0 = chosen by the program (auto: adapted
                                   // every pass to what the estimates need)
  uint64_t photons = 1'000'000;    // forward: photons in all; sppm/auto: passes x per pass
  double time_limit_s = 0.0;       // 0 = none; checked after every pass or round
  double target_error = 0.0;       // 0 = none; relative error bound of every mean to reach
  double confidence = 0.95;        // of every error bound

  int batches = 16;     // photon histogram batches (photon i -> i mod batches)
  int replicates = 8;   // independent groups of passes for error bars (pass p -> p mod R)
  int max_bounces = 10'000;

  // Density estimation (sppm, auto).
  kernel_schedule schedule = kernel_schedule::adaptive;
  double alpha = 2.0 / 3.0;        // classic: surface kernels r'^2 = r^2 (N + a M) / (N + M)
  double alpha_cone = 0.5;         // classic: cone kernels, split evenly between r^2 and angle
  double initial_radius_mm = 0.0;  // 0: from the eye sample's footprint / the scene
  double initial_cone_deg = 0.0;   // 0: from the eye sample's footprint
  int max_specular_depth = 8;      // specular vertices followed before merging
  bool cone_gathering = true;      // false: eye paths reaching the depth limit are dropped

  // Eye paths (path, and the eye side of auto).
  int samples_per_pass = 1;  // path: samples per pixel or cell per pass
  int max_depth = 1000;      // vertices per eye path
  bool guiding = true;       // path, auto: camera samples drawn from learned lens densities
                             // (core/primary_guide.h)

  // Throws std::invalid_argument naming the key when fields contradict each other.
  void check() const;
  // Photons traced per pass (sppm, auto): photons_per_pass or the program's choice.
  uint64_t pass_photons(size_t eye_points) const;
};

}  // namespace lg
