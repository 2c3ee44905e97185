// Forward photon tracing: photons leave the sources and are followed through reflections,
// refractions and media until they are detected, absorbed, escape or hit the bounce cap.
// Every interaction is sampled analogously, so all photons carry the same flux and the tallies
// are integer counts: sums are exact and independent of thread count and order.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/scene.h"

namespace lg {

struct trace_settings {
  uint64_t photons = 1'000'000;
  uint64_t first_photon = 0;  // traces photons [first_photon, first_photon + photons)
  uint64_t seed = 1;
  int threads = 0;           // 0 = all cores
  int max_bounces = 10'000;  // surface interactions before a photon is terminated
  int batches = 16;          // independent batches for standard errors (photon i -> i % batches)
  // Count the photons crossing each luminance meter's aperture within its acceptance cone
  // (method forward: its meters read photons; the eye-path methods trace meters instead).
  bool meters = false;
  // Keep each photon's path record (core/path_filter.h; lightguide rays filters on them).
  bool record_paths = false;
  const std::atomic<bool>* cancel = nullptr;
  // Called on the calling thread about ten times a second with photons done so far.
  std::function<void(uint64_t done, uint64_t total)> progress;
};

// Where every photon ended. emitted = detected + absorbed + escaped + returned + terminated
// exactly.
struct photon_ledger {
  uint64_t emitted = 0;
  uint64_t detected = 0;    // stopped by an absorbing detector's front side
  uint64_t escaped = 0;     // left the scene
  uint64_t returned = 0;    // left the scene back out through an entrance port
  uint64_t terminated = 0;  // bounce cap
  std::vector<uint64_t> absorbed_surface;  // per material
  std::vector<uint64_t> absorbed_bulk;     // per medium
  uint64_t absorbed_detector_back = 0;     // reached an absorbing detector from behind
  // Where: absorbed per surface record (object and role: the scene's surfaces()); escaped per
  // the last object surface the photon met before it left, [0] for none, [1 + s] for surface
  // s; returned per entrance port.
  std::vector<uint64_t> absorbed_by_surface, escaped_by, returned_by;
  uint64_t absorbed() const;
  bool closes() const { return emitted == detected + absorbed() + escaped + returned + terminated; }
  // The breakdowns by place add up to their channels exactly.
  bool places_close() const;
  void merge(const photon_ledger& o);
};

struct detector_counts {
  int cells = 0;
  int batches = 0;
  std::vector<uint64_t> counts;  // [batch * cells + cell]
  uint64_t total() const;
  uint64_t cell_total(int cell) const;
};

struct trace_result {
  double photon_flux_lm = 0.0;  // flux carried by each photon
  uint64_t photons_requested = 0;
  bool complete = true;         // false if cancelled
  int batches = 0;
  std::vector<uint64_t> batch_photons;  // photons traced per batch
  photon_ledger ledger;
  std::vector<detector_counts> detectors;
  std::vector<detector_counts> far_fields;  // escaped photons by direction (core/far_field.h)
  // Per irradiance detector, its counted photons by arriving direction (core/detector.h
  // angular cells); 0 cells for a detector without.
  std::vector<detector_counts> angular;
  // Per irradiance detector, its counted photons within its luminance cone (core/detector.h);
  // 0 cells for a detector without.
  std::vector<detector_counts> luminance;
  // Per luminance meter (with trace_settings::meters): the photons through its aperture within
  // its cone, one cell; none otherwise.
  std::vector<detector_counts> meters;
  uint64_t segments = 0;  // ray segments traced (rtcIntersect1 calls)
  double seconds = 0.0;
};

trace_result trace_photons(const scene& s, const trace_settings& settings);

// A result of no photons with the tallies shaped for scene s.
// meters: shaped for trace_settings::meters too.
trace_result empty_trace_result(const scene& s, int batches, bool meters = false);

// Adds the photons of `more` (a later photon range of the same run) to `into`, shaped alike
// (start from empty_trace_result). The counts are
// integers, so tracing a run in pieces gives exactly the tallies of tracing it at once.
void merge_results(trace_result& into, const trace_result& more, double total_flux_lm);

}  // namespace lg
