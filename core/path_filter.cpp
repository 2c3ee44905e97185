#include "core/path_filter.h"

#include <algorithm>

#include "core/photon_paths.h"

namespace lg {

bool path_filter::keeps(const path_record& r, photon_fate f) const {
  if (fate >= 0 && int(f) != fate) return false;
  if (r.bounces < min_bounces) return false;
  for (const auto& any : hit)
    if (std::none_of(any.begin(), any.end(), [&](int s) { return r.has_met(s); })) return false;
  for (int s : not_hit)
    if (r.has_met(s)) return false;
  if (!last.empty() && std::find(last.begin(), last.end(), r.last_surface) == last.end()) return false;
  if (detector >= 0) {
    bool reached = false;
    for (const path_record::detector_hit& h : r.hits) {
      if (h.detector != detector) continue;
      const int ix = h.cell % nx, iy = h.cell / nx;
      if (ix >= x0 && ix <= x1 && iy >= y0 && iy <= y1) reached = true;
    }
    if (!reached) return false;
  }
  return true;
}

}  // namespace lg
