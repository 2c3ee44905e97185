// Stochastic progressive photon mapping with a specular depth limit and cone gathering
// (DESIGN.md §1). Each pass traces eye/detector paths to visible points, traces photons, and
// counts the photons each visible point can use; kernels shrink between passes, so the
// estimate is consistent while memory stays bounded by the number of visible points.
#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include "core/photon_tracer.h"
#include "core/scene.h"

namespace lg {

// The solver's state after whole passes, for checkpoints (cli/checkpoint_file.cpp writes it):
// the progressive statistics of every visible point, detector cell and detector flux
// (7 doubles each) and the photon tallies so far.
struct sppm_state {
  int passes_done = 0;
  std::vector<double> statistics;
  trace_result photons;
};

// Defaults in one place; the spec reader (lightguide/design.cpp) documents the keys.
struct sppm_settings {
  int passes = 32;
  uint64_t photons_per_pass = 100'000;
  double alpha = 2.0 / 3.0;          // surface kernels: r'^2 = r^2 (N + alpha M) / (N + M)
  double alpha_cone = 0.5;           // cone kernels: the 4-D volume shrinks by the same rule
  double initial_radius_mm = 0.0;    // 0: from scene area and photon density
  double initial_cone_deg = 0.0;     // 0: automatic (20 degrees)
  int max_specular_depth = 8;        // D: specular vertices followed before the cone estimate
  double time_limit_s = 0.0;         // 0: no limit; otherwise stop after the pass that crosses it
  bool cone_gathering = true;        // false: eye paths reaching D are dropped (pbrt-v4 SPPM)
  uint64_t seed = 1;
  int threads = 0;
  int max_bounces = 10'000;          // photon bounce cap
  int batches = 16;                  // for the histogram cross-check
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(int pass_done, int passes)> progress;  // called after each pass
  // Called with the state every checkpoint_every passes (0: never) and when cancelled.
  int checkpoint_every = 0;
  std::function<void(const sppm_state&)> checkpoint;
  const sppm_state* resume = nullptr;  // continue from this state (same scene and settings)
};

// A grid of estimates with standard errors from the spread of the per-pass estimates.
struct sppm_image {
  int width = 0, height = 0;
  std::vector<double> value, stderr_;
};

struct sppm_result {
  int passes_done = 0;
  bool complete = true;
  double seconds = 0.0;
  double initial_radius_mm = 0.0, initial_cone_deg = 0.0;
  // Irradiance detectors in lux, cells row-major with row 0 at the detector's -y edge
  // (as detector_counts); flux per detector with its per-pass standard error.
  std::vector<sppm_image> detectors;
  std::vector<double> detector_flux_lm, detector_flux_stderr_lm;
  // Cameras in cd/m^2, row 0 at the image top.
  std::vector<sppm_image> cameras;
  // The same photons tallied by the histogram tracer (cross-check) and their ledger.
  trace_result photons;
};

sppm_result run_sppm(const scene& s, const sppm_settings& settings);

// Area (mm^2) of the disc of radius r centred at (x, y) inside the rectangle [x0,x1] x [y0,y1].
double disc_rect_overlap(double x, double y, double r, double x0, double x1, double y0, double y1);

}  // namespace lg
