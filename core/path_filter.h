// Which photon paths count: `lightguide rays` filters (--hit, --fate, --min-bounces, --detector
// with --cells, --last) and a detector's path_filter block, so a map can show only the light
// that, say, came via the end mirror. A path's record (what it met, how often it bounced,
// where it ended, which detector cells it reached) is kept while the photon is traced.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lg {

enum class photon_fate;

// What one photon's path did, as the tracer records it (core/photon_transport.h).
struct path_record {
  std::vector<uint64_t> met;  // a bit per surface record: the path met it
  int bounces = 0;            // surface interactions
  int last_surface = -1;      // the last object surface met, -1 none
  struct detector_hit {
    int detector, cell, angular;  // angular cell or -1
    bool in_cone;                 // within the detector's luminance cone
    bool deferred;                // its detector has a path_filter: counted once the path ends
  };
  std::vector<detector_hit> hits;  // front hits on detectors, in order

  void reset(size_t surfaces) {
    met.assign((surfaces + 63) / 64, 0);
    bounces = 0;
    last_surface = -1;
    hits.clear();
  }
  void meet(int surface) {
    met[size_t(surface) >> 6] |= uint64_t(1) << (surface & 63);
    ++bounces;
    last_surface = surface;
  }
  bool has_met(int surface) const { return (met[size_t(surface) >> 6] >> (surface & 63)) & 1u; }
};

struct path_filter {
  // Each entry: surface ids of which the path met at least one (an object: all its roles).
  std::vector<std::vector<int>> hit;
  std::vector<int> not_hit;  // surface ids it never met
  std::vector<int> last;     // the last surface it met is one of these (empty: any); -1: none
  int fate = -1;             // a photon_fate, or -1 for any
  int min_bounces = 0;
  // Reached these cells of a detector's front (detector -1: no such condition); cells
  // [x0, x1] x [y0, y1] inclusive, of a grid nx wide.
  int detector = -1, nx = 1, x0 = 0, x1 = 1 << 30, y0 = 0, y1 = 1 << 30;

  bool empty() const {
    return hit.empty() && not_hit.empty() && last.empty() && fate < 0 && min_bounces == 0 && detector < 0;
  }
  bool keeps(const path_record& r, photon_fate fate_of_path) const;
};

}  // namespace lg
