// Positions along a guide of a pattern of features (holes, printed dots): the "distribution"
// keys both share, read in one place so that holes and dots (and the optimiser, which writes
// "distribution": "zones" and "zone_density") mean exactly the same thing. Keys are
// documented in generators/pattern_positions.cpp.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lightguide/spec_node.h"

namespace lg {

// Features a pattern may hold along the guide (count's limit; a pitch may not make more).
inline constexpr int max_pattern_count = 100000;

struct pattern_column {
  double z;         // mm from the entrance face
  double diameter;  // mm
};

struct pattern_layout {
  std::string distribution;
  std::vector<pattern_column> columns;  // in spec order for "list", else along z
  double start = 0.0, end = 0.0;        // the zone holding the pattern (list: 0, length)
  std::vector<double> zone_density;     // "zones" only
};

// Reads distribution, count | pitch, start, end, density_ratio, zone_density, positions from
// p. diameter is the pattern's default size (required unless every list entry gives one).
// For "list", on_entry(element) is called after each element's z and diameter, for the
// caller's own per-entry keys (a hole's depth). what names a feature in messages ("hole").
pattern_layout read_pattern_positions(const spec_node& p, double length,
                                      std::optional<double> diameter, const std::string& what,
                                      const std::function<void(const spec_node&)>& on_entry = {});

}  // namespace lg
