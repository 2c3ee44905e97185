// libFuzzer target: JSON text -> load_design_from_text (what `lightguide validate` runs: parse,
// read and check every section, build the scene and commit it to Embree). A clean rejection is
// a spec_error; anything else (another exception, a sanitizer report, a hang, an allocation
// beyond -rss_limit_mb) is a finding. Mesh geometry entries resolve against
// LIGHTGUIDE_FUZZ_MESH_DIR, which holds a few small meshes the seeds refer to.
//
// Inputs the loader accepts but that take long to build are skipped, so that the fuzzer spends
// its time on the readers and checks: counts over max_count (segments, rings, ...) or
// max_holes, bend steps under 1 degree (many rings) and pitches giving many holes or prisms.
// The loader's own limits (triangle and detector budgets) are far higher; robustness_test.cpp
// tests them.
#include <cmath>
#include <cstdint>
#include <string>

#include "lightguide/design.h"

namespace {

constexpr double max_count = 64;
constexpr double max_holes = 8;  // each a CGAL boolean, about 0.2 s under ASan

struct scale {
  double min_hole_pitch = HUGE_VAL, min_pitch = HUGE_VAL, max_length = 0.0;
};

bool slow_to_build(const lg::json& v, scale& s, bool in_holes = false) {
  if (v.is_array()) {
    for (const auto& e : v)
      if (slow_to_build(e, s)) return true;
  } else if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      const std::string& k = it.key();
      const lg::json& x = it.value();
      if (x.is_number()) {
        const double d = x.get<double>();
        if ((k == "segments" || k == "rings" || k == "prisms" || k == "length_segments" ||
             k == "count" || k == "steps") &&
            d > max_count)
          return true;
        if (in_holes && k == "count" && d > max_holes) return true;
        if (k == "bend_step_deg" && d < 1.0) return true;
        double& pitch = in_holes ? s.min_hole_pitch : s.min_pitch;
        if (k == "pitch") pitch = std::min(pitch, d);
        if (k == "length" || k == "radius") s.max_length = std::max(s.max_length, std::abs(d));
      } else if (in_holes && k == "positions" && x.is_array() && x.size() > max_holes) {
        return true;
      } else if ((k == "cells" || k == "pixels") && x.is_array()) {
        for (const auto& n : x)
          if (n.is_number() && n.get<double>() > max_count) return true;
      }
      if (slow_to_build(x, s, k == "holes")) return true;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The cap looks at the parsed JSON; text that does not parse goes straight to the loader.
  const lg::json parsed = lg::json::parse(text, nullptr, false);
  if (!parsed.is_discarded()) {
    scale s;
    if (slow_to_build(parsed, s)) return -1;  // -1: not added to the corpus
    // A hole pitch gives length / pitch holes (each a CGAL boolean), a prism pitch about
    // 2 pi radius / pitch prisms (cheap: a few triangles each).
    if (s.max_length > max_holes * s.min_hole_pitch || s.max_length > 1000.0 * s.min_pitch)
      return -1;
  }
  try {
    const lg::design d = lg::load_design_from_text(text, "fuzz.json", LIGHTGUIDE_FUZZ_MESH_DIR);
  } catch (const lg::spec_error&) {
  }
  return 0;
}
