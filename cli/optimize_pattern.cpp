#include "cli/optimize_pattern.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/text_lines.h"

namespace lg {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

profile_axis axis_of(const design& d, const optimize_settings& s) {
  const irradiance_detector* det = nullptr;
  for (const irradiance_detector& x : d.scn->detectors())
    if (x.id == s.detector) det = &x;
  const json& g = d.resolved["geometry"][s.geometry_index];
  const auto v3 = [&](const char* k, vec3 def) {
    if (!g.contains(k) || !g[k].is_array() || g[k].size() != 3) return def;
    return vec3(g[k][0].get<double>(), g[k][1].get<double>(), g[k][2].get<double>());
  };
  const vec3 origin = v3("origin", vec3::Zero()), axis = v3("axis", vec3::UnitZ()).normalized();
  const vec3 right = det->right_axis(), up = det->up_axis();
  profile_axis a;
  const bool along_y = std::abs(up.dot(axis)) >= std::abs(right.dot(axis));
  a.axis = along_y ? "y" : "x";
  const vec3 dir = along_y ? up : right;
  a.scale = dir.dot(axis);
  a.z0 = (det->center - origin).dot(axis);
  a.half_along = 0.5 * (along_y ? det->height : det->width);
  a.half_across = 0.5 * (along_y ? det->width : det->height);
  if (std::abs(a.scale) < 0.5)
    throw spec_error(d.file, "/optimize/detector", "detector '" + s.detector + "' does not run along the guide '" + s.geometry + "'");
  return a;
}

// The judged part along the guide: region, else the detector's rectangular ROI, else all.
std::pair<double, double> judged_region(const design& d, const optimize_settings& s, const profile_axis& a) {
  if (s.region) return *s.region;
  double lo = -a.half_along, hi = a.half_along;
  for (const json& det : d.resolved.value("detectors", json::array()))
    if (det.value("id", "") == s.detector && det.contains("uniformity_roi_mm") &&
        det["uniformity_roi_mm"].is_array() && det["uniformity_roi_mm"].size() == 4) {
      const json& r = det["uniformity_roi_mm"];
      lo = r[a.axis == "y" ? 1 : 0].get<double>();
      hi = r[a.axis == "y" ? 3 : 2].get<double>();
    }
  double z0 = a.z0 + a.scale * lo, z1 = a.z0 + a.scale * hi;
  if (z0 > z1) std::swap(z0, z1);
  return {z0, z1};
}

}  // namespace

std::vector<profile_point> read_profile(const fs::path& run_dir, const std::string& id, const profile_axis& a) {
  const fs::path file = run_dir / (id + "_profile.csv");
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": missing");
  std::vector<profile_point> p;
  std::string line;
  std::getline(in, line);  // header
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (f.size() < 4 || f[0] != a.axis) continue;
    const auto val = [&](const std::string& t) {
      if (t == "undefined") return double(NAN);
      double v = 0.0;
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v))
        throw std::runtime_error(file.string() + ":" + std::to_string(line_no) + ": '" + printable_excerpt(t) +
                                 "' is not a number (a damaged profile)");
      return v;
    };
    p.push_back({a.z0 + a.scale * val(f[1]), val(f[2]), val(f[3])});
  }
  std::sort(p.begin(), p.end(), [](const auto& x, const auto& y) { return x.z < y.z; });
  return p;
}




// The spec without the optimize block, every file it names made absolute (the runs' specs
// live in run folders).
json base_spec(const json& spec, const std::string& base_dir) {
  json base = spec;
  if (base.is_object()) base.erase("optimize");
  return with_absolute_paths(std::move(base), base_dir);
}

plan make_plan(const json& spec, const std::string& file, const std::string& base_dir, const json& base,
               const design& d, const optimize_settings& s) {
  plan p;
  p.spec = spec;
  p.file = file;
  p.base_dir = base_dir;
  p.base = base;
  p.s = s;
  p.axis = axis_of(d, p.s);
  p.region = judged_region(d, p.s, p.axis);
  const json& h = d.resolved["geometry"][p.s.geometry_index][p.s.feature];
  const double length = d.resolved["geometry"][p.s.geometry_index].value("length", 0.0);
  p.start = h.value("start", 0.0);
  p.end = h.value("end", length);
  std::vector<double> zd;
  if (h.contains("zone_density")) zd = h["zone_density"].get<std::vector<double>>();
  p.initial = initial_zone_density(h.value("distribution", "uniform"), h.value("density_ratio", 1.0), zd, p.s.zones);
  return p;
}

// The run's spec: the base with the zone densities (and the region as the detector's ROI).
json run_spec(const plan& p, const std::vector<double>& density) {
  json j = p.base;
  write_zone_pattern(j, p.s.geometry_index, p.s.feature, density, p.start, p.end);
  if (p.s.region)
    for (json& det : j["detectors"])
      if (det.value("id", "") == p.s.detector) {
        double lo = (p.region.first - p.axis.z0) / p.axis.scale, hi = (p.region.second - p.axis.z0) / p.axis.scale;
        if (lo > hi) std::swap(lo, hi);
        const double w = p.axis.half_across;
        det["uniformity_roi_mm"] = p.axis.axis == "y" ? json{-w, lo, w, hi} : json{lo, -w, hi, w};
      }
  return j;
}

// Densities that load (holes that fit): a step that makes holes overlap is halved (in the
// log) until they fit, at most 8 times; nullopt when even the smallest does not.
std::optional<std::vector<double>> fitting(const plan& p, const std::vector<double>& from, std::vector<double> to) {
  for (int k = 0; k < 9; ++k) {
    try {
      load_design_from_text(run_spec(p, to).dump(), p.file, p.base_dir);
      return to;
    } catch (const spec_error&) {
      for (size_t i = 0; i < to.size(); ++i) to[i] = std::sqrt(to[i] * from[i]);
      to = normalised(to);
    }
  }
  return std::nullopt;
}

}  // namespace lg
