#include "core/solver_settings.h"

#include <algorithm>
#include <stdexcept>

namespace lg {

const char* method_name(solver_method m) {
  switch (m) {
    case solver_method::automatic: return "auto";
    case solver_method::sppm: return "sppm";
    case solver_method::forward: return "forward";
    case solver_method::path: return "path";
  }
  return "?";
}

void solver_settings::check() const {
  if (passes < 0) throw std::invalid_argument("passes: must be >= 0");
  if (passes == 0 && time_limit_s <= 0.0 && target_error <= 0.0 && method != solver_method::forward)
    throw std::invalid_argument("passes: 0 (open-ended) needs time_limit_s or target_error");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("confidence: must lie in (0, 1)");
  if (replicates < 2) throw std::invalid_argument("replicates: at least 2 are needed for errors");
  if (batches < 2) throw std::invalid_argument("batches: at least 2 are needed for errors");
  if (max_specular_depth < 1) throw std::invalid_argument("max_specular_depth: must be >= 1");
}

uint64_t solver_settings::pass_photons(size_t eye_points) const {
  if (photons_per_pass > 0) return photons_per_pass;
  // Enough photons that a pass is not dominated by the eye paths and the grid build.
  return std::clamp<uint64_t>(uint64_t(eye_points) * 25, 100'000, 2'000'000);
}

}  // namespace lg
