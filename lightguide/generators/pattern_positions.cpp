// Pattern positions along a guide, shared by perforated_solid_guide's holes and dots.
//
//   key            type     default   unit / range   meaning
//   distribution   string   uniform   uniform | linear | exponential | zones | list
//   count          integer  -         [1, 100000]    uniform (or pitch), linear, exponential, zones
//   pitch          number   -         mm, > 0        uniform: spacing instead of count, centred;
//                                                    at most 100000 positions, as count
//   start, end     number   0, length mm             the zone along the guide holding the pattern
//   density_ratio  number   4         > 0            linear/exponential: per mm at end / at start
//   zone_density   array    -         > 0 each       zones: relative density per equal-length
//                                                    zone of [start, end] (zone_density.h)
//   positions      array    -                        list: [{"z": mm, "diameter": mm, ...}]
//
// A density gradient places feature k at F^-1((k + 1/2) / count), F the cumulative density
// over [start, end].
#include "lightguide/pattern_positions.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lightguide/generators.h"
#include "lightguide/zone_density.h"

namespace lg {

std::vector<double> hole_positions(const std::string& distribution, int count, double pitch,
                                   double start, double end, double ratio) {
  std::vector<double> z;
  const double span = end - start;
  if (distribution == "uniform" && pitch > 0.0) {
    // At most max_pattern_count (read_pattern_positions refuses more before calling): an int,
    // and no more positions than a count could ask for.
    const int n = int(std::min(std::floor(span / pitch + 1e-9), double(max_pattern_count)));
    const double first = start + 0.5 * (span - (n - 1) * pitch);
    for (int k = 0; k < n; ++k) z.push_back(first + k * pitch);
    return z;
  }
  for (int k = 0; k < count; ++k) {
    const double F = (k + 0.5) / count;  // cumulative share of the holes
    double u = F;                        // uniform
    if (distribution == "linear" && std::abs(ratio - 1.0) > 1e-12) {
      // density 1 + (ratio - 1) u: solve u + (ratio - 1) u^2 / 2 = F (1 + (ratio - 1) / 2).
      const double a = 0.5 * (ratio - 1.0), c = F * (1.0 + a);
      u = 2.0 * c / (1.0 + std::sqrt(1.0 + 4.0 * a * c));
    } else if (distribution == "exponential" && std::abs(ratio - 1.0) > 1e-12) {
      u = std::log1p(F * (ratio - 1.0)) / std::log(ratio);  // density ratio^u
    }
    z.push_back(start + u * span);
  }
  return z;
}

pattern_layout read_pattern_positions(const spec_node& p, double length,
                                      std::optional<double> diameter, const std::string& what,
                                      const std::function<void(const spec_node&)>& on_entry) {
  pattern_layout out;
  const std::string dist = p.string("distribution", "uniform");
  out.distribution = dist;
  if (dist == "list") {
    const spec_node list = p.child("positions");
    if (!list.is_array() || list.size() == 0) list.fail("must be a non-empty array of {\"z\": mm}");
    for (size_t k = 0; k < list.size(); ++k) {
      const spec_node e = list.element(k);
      e.require_object();
      pattern_column c;
      c.z = e.number_in("z", std::nullopt, 0.0, length);
      c.diameter = e.number_in("diameter", diameter, 0.0, HUGE_VAL, true);
      if (on_entry) on_entry(e);
      out.columns.push_back(c);
    }
    out.end = length;
    return out;
  }
  if (dist != "uniform" && dist != "linear" && dist != "exponential" && dist != "zones")
    p.fail_key("distribution",
               "must be uniform, linear, exponential, zones or list, got '" + dist + "'");
  if (!diameter) p.fail_key("diameter", "is required");
  int count = 0;
  double pitch = 0.0, ratio = 1.0;
  if (dist == "uniform" && p.has("pitch")) {
    if (p.has("count")) p.fail_key("count", "give count or pitch, not both");
    pitch = p.number_in("pitch", std::nullopt, 0.0, HUGE_VAL, true);
  } else {
    count = int(p.integer_in("count", std::nullopt, 1, max_pattern_count));
  }
  if (dist == "linear" || dist == "exponential")
    ratio = p.number_in("density_ratio", 4.0, 0.0, HUGE_VAL, true);
  // zones: every density positive and finite, each error at its own element.
  if (dist == "zones") {
    const spec_node zd = p.child("zone_density");
    if (!zd.is_array() || zd.size() == 0)
      zd.fail("must be a non-empty array of relative densities (> 0), got " +
              json_type_name(zd.value()));
    for (size_t i = 0; i < zd.size(); ++i) {
      const json& v = zd.value()[i];
      if (!v.is_number() || !std::isfinite(v.get<double>()) || !(v.get<double>() > 0.0))
        throw spec_error(zd.context().file, zd.pointer() + "/" + std::to_string(i),
                         "a zone density must be a positive finite number, got " + v.dump());
      out.zone_density.push_back(v.get<double>());
    }
    p.record("zone_density", zd.value());
  }
  out.start = p.number_in("start", 0.0, 0.0, length);
  out.end = p.number_in("end", length, 0.0, length);
  if (!(out.end > out.start)) p.fail_key("end", "must be greater than start");
  // A pitch holds count's limit too, checked before a single position is made: a tiny pitch
  // would otherwise build billions of them (and overflow the count).
  if (pitch > 0.0) {
    const double n = std::floor((out.end - out.start) / pitch + 1e-9);
    if (!(n <= double(max_pattern_count))) {
      char b[200];
      std::snprintf(b, sizeof b, "makes %.6g %ss between start and end (at most %d, as for count): use a larger pitch",
                    n, what.c_str(), max_pattern_count);
      p.fail_key("pitch", b);
    }
  }
  const std::vector<double> zs =
      dist == "zones" ? zone_hole_positions(out.zone_density, count, out.start, out.end)
                      : hole_positions(dist, count, pitch, out.start, out.end, ratio);
  for (double z : zs) out.columns.push_back({z, *diameter});
  if (out.columns.empty()) p.fail_key("pitch", "no " + what + " fits between start and end");
  return out;
}

}  // namespace lg
