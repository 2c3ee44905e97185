// Recorded photon paths: the first photons of a forward run, each with the points where it
// was emitted, hit something and ended, and its fate. For looking at a design (lightguide
// rays), not for estimates: the tallies of trace_photons never keep paths.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/path_filter.h"
#include "core/photon_tracer.h"

namespace lg {

// The ledger's columns, in the ledger's order.
enum class photon_fate { detected, absorbed, escaped, returned, terminated };
inline constexpr std::array<photon_fate, 5> all_photon_fates = {
    photon_fate::detected, photon_fate::absorbed, photon_fate::escaped, photon_fate::returned,
    photon_fate::terminated};
const char* fate_name(photon_fate f);

struct photon_path {
  photon_fate fate = photon_fate::escaped;
  // Emission point, then every hit (detectors a photon passes through included), then where it
  // ended: the absorbing point, or escape_length_mm along its last direction out of the scene.
  std::vector<vec3> points;
  path_record record;  // what it met, its bounces, last surface and detector cells
};

// Photons [st.first_photon, st.first_photon + st.photons) on the very random streams that
// trace_photons gives them, so they are the run's own first photons (same seed, same paths).
// Single-threaded; st.threads, progress and batches other than for the stream are ignored.
std::vector<photon_path> trace_photon_paths(const scene& s, const trace_settings& st,
                                            double escape_length_mm);

}  // namespace lg
