// The one seam between the CLI and the solvers (pbrt's Integrator): every method runs passes
// (the forward tracer: rounds of photons) under a cancel flag, reports progress, can be
// snapshot and restored for checkpoints, and returns one result shape.
//
//   forward  photon histogram on the detectors (no cameras)
//   sppm     photon merging at the first diffuse vertex or the max_specular_depth-th specular
//            vertex of each eye path (cone gathering), with bias-aware error bars
//   path     eye path tracing with next-event estimation
//   auto     cameras: sppm's merge and the eye path's continuation to the emitters combined by
//            multiple importance sampling; detectors: the photon histogram and path-traced
//            samples combined by their variances (core/integrators/sppm.cpp)
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/estimate.h"
#include "core/photon_tracer.h"
#include "core/scene.h"
#include "core/solver_settings.h"

namespace lg {

struct progress_info {
  int passes_done = 0;
  int passes_total = 0;    // 0: open-ended (time limit or target error)
  double fraction = 0.0;   // best guess of the share done, in [0, 1]
};

struct run_control {
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const progress_info&)> progress;  // after every pass or round
  // Called with the state every checkpoint_every passes or rounds (0: never) and when the run
  // is cancelled; a failure to write it must not stop the run (the callback catches).
  int checkpoint_every = 0;
  std::function<void(const std::string& state, int passes_done)> checkpoint;
};

// A grid of estimates (row-major; detectors: row 0 at the -y edge, cameras: row 0 at the top)
// with the estimate of its mean, whose error keeps the correlations between cells.
struct image_estimate {
  int width = 0, height = 0;
  std::vector<estimate> pixels;
  estimate mean;
};

struct detector_estimate {
  std::string estimator;  // what produced the cells: "sppm", "path", "histogram+path", ...
  image_estimate cells;   // lux
  estimate flux_lm;
  double path_share = 0.0;  // auto: mean weight of the path-traced samples over the cells
};

struct solver_output {
  solver_method method = solver_method::automatic;
  int passes_done = 0;
  bool complete = true;
  std::string stopped_by;  // "passes", "photons", "time_limit_s", "target_error", "interrupt"
  double seconds = 0.0;
  std::vector<detector_estimate> detectors;  // empty for forward (analysis reads the histogram)
  std::vector<image_estimate> cameras;       // cameras and meters, in scene order (cd/m^2)
  trace_result photons;                      // every photon traced (none for path)
  uint64_t eye_segments = 0;
  // Kernels (sppm, auto): medians over the camera pixels of the first and last pass.
  double initial_radius_mm = 0.0, initial_cone_deg = 0.0;
  double final_radius_mm = 0.0, final_cone_deg = 0.0;
  double path_share = 0.0;  // auto cameras: mean MIS weight of the eye-path continuation
};

class integrator {
 public:
  virtual ~integrator() = default;
  // Continue from a state written by an earlier run's checkpoint callback (same scene and
  // settings); throws checkpoint_error when it does not fit.
  virtual void restore(const std::string& state) = 0;
  virtual solver_output run(const run_control& control) = 0;
};

// The integrator for settings.method; throws std::invalid_argument when the scene and the
// method do not fit (cameras without eye paths).
std::unique_ptr<integrator> make_integrator(const scene& s, const solver_settings& settings);
// Convenience for tests and benchmarks: make, run, return.
solver_output run_solver(const scene& s, const solver_settings& settings,
                         const run_control& control = {});

// Implementations (core/integrators/*.cpp).
std::unique_ptr<integrator> make_forward_integrator(const scene& s, const solver_settings& st);
std::unique_ptr<integrator> make_path_integrator(const scene& s, const solver_settings& st);
std::unique_ptr<integrator> make_merging_integrator(const scene& s, const solver_settings& st);

}  // namespace lg
