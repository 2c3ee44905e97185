// Design variants: a spec may hold
//   "variants": [{"name": "thin", "set": {"/geometry/0/radius": 5}}, ...]
//   "sweep": {"pointer": "/materials/silver/reflectance", "values": [0.9, 0.95]}
//        or  {"pointer": ..., "from": 0.5, "to": 1.0, "steps": 3}   (steps >= 2, ends included)
//        or  a list of those: several sweeps make a grid (every combination).
// Every pointer must exist in the spec (a spec_error names it). Variant names must be unique,
// non-empty and made of [A-Za-z0-9._-] (they become directory names); a sweep point is named
// from its last pointer tokens and values, e.g. "reflectance=0.95", with only [A-Za-z0-9.=+_-]
// (no shell quoting needed) and distinct for distinct values (axis_labels in variants.cpp). A
// from/to/steps point is the spec's end value as given or, between them, exact to 15 digits
// (no 0.30000000000000004). The base spec itself is always the first variant, "base".
#pragma once

#include <string>
#include <vector>

#include "lightguide/spec_node.h"

namespace lg {

struct variant {
  std::string name;
  std::vector<std::pair<std::string, json>> set;  // JSON pointer -> value, in order
};

// Reads and checks "variants" and "sweep" of the spec root (marks them known). Returns the
// base followed by the variants and the sweep grid.
std::vector<variant> read_variants(const spec_node& root);
// The spec with the variant's values set and "variants"/"sweep" removed.
json apply_variant(const json& spec, const variant& v);

}  // namespace lg
