// Every variant of a spec checked as a full spec before anything runs: a value the design cannot
// take (a negative size, a reflectance of 2) is an error at once, not when its turn comes in
// `lightguide compare`. `lightguide validate` runs the same check.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "lightguide/design.h"

namespace lg {

// Re-reads d.file and loads it with each of d.variants applied (mesh files relative to the
// spec's folder, as for the spec itself). Returns those specs, one per variant, "base" first.
// Throws one spec_error naming each variant that fails (up to 10), its values and the error.
// photons: compare's --photons, applied to each as its run will (and held to the ray files'
// count rule).
std::vector<json> check_variants(const design& d, std::optional<uint64_t> photons = std::nullopt);

}  // namespace lg
