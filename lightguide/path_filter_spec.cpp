#include "lightguide/path_filter_spec.h"

#include <algorithm>
#include <cstdio>

#include "core/photon_paths.h"

namespace lg {

std::vector<int> surfaces_named(const scene& s, const std::string& name) {
  std::vector<int> out;
  const auto& sf = s.surfaces();
  for (size_t i = 0; i < sf.size(); ++i) {
    if (sf[i].object < 0) continue;  // detectors are not met, they count
    if (sf[i].name == name || s.objects()[size_t(sf[i].object)].id == name) out.push_back(int(i));
  }
  if (out.empty()) {
    std::string valid;
    for (const auto& x : sf)
      if (x.object >= 0) valid += (valid.empty() ? "" : ", ") + x.name;
    throw path_filter_error("no surface '" + name + "' (surfaces: " + (valid.empty() ? "none" : valid) +
                            "; a geometry id names all its roles)");
  }
  return out;
}

void add_hit(path_filter& f, const scene& s, const std::string& name) {
  if (!name.empty() && name[0] == '!') {
    for (int id : surfaces_named(s, name.substr(1))) f.not_hit.push_back(id);
    return;
  }
  f.hit.push_back(surfaces_named(s, name));
}

void set_fate(path_filter& f, const std::string& fate) {
  for (photon_fate x : all_photon_fates)
    if (fate == fate_name(x)) {
      f.fate = int(x);
      return;
    }
  throw path_filter_error("unknown fate '" + fate + "' (valid: detected, absorbed, escaped, returned, terminated)");
}

void add_last(path_filter& f, const scene& s, const std::string& name) {
  if (name == "none") {
    f.last.push_back(-1);
    return;
  }
  for (int id : surfaces_named(s, name)) f.last.push_back(id);
}

void set_detector_cells(path_filter& f, const irradiance_detector& d, int x0, int x1, int y0, int y1) {
  if (x0 < 0 || y0 < 0 || x1 < x0 || y1 < y0 || x1 >= d.nx || y1 >= d.ny) {
    char b[200];
    std::snprintf(b, sizeof b, "cells %d:%d,%d:%d do not fit detector '%s' (%d x %d cells: x in [0, %d], y in [0, %d])",
                  x0, x1, y0, y1, d.id.c_str(), d.nx, d.ny, d.nx - 1, d.ny - 1);
    throw path_filter_error(b);
  }
  f.nx = d.nx;
  f.x0 = x0, f.x1 = x1, f.y0 = y0, f.y1 = y1;
}

void set_detector(path_filter& f, const scene& s, const std::string& id, const std::string& cells) {
  const auto& ds = s.detectors();
  for (size_t i = 0; i < ds.size(); ++i) {
    if (ds[i].id != id) continue;
    f.detector = int(i);
    f.nx = ds[i].nx;
    if (!cells.empty()) {
      int x0, x1, y0, y1;
      char tail;
      if (std::sscanf(cells.c_str(), "%d:%d,%d:%d%c", &x0, &x1, &y0, &y1, &tail) != 4)
        throw path_filter_error("cells must be X0:X1,Y0:Y1 (inclusive cell indices), got '" + cells + "'");
      set_detector_cells(f, ds[i], x0, x1, y0, y1);
    }
    return;
  }
  std::string valid;
  for (const auto& d : ds) valid += (valid.empty() ? "" : ", ") + d.id;
  throw path_filter_error("no detector '" + id + "' (detectors: " + (valid.empty() ? "none" : valid) + ")");
}

std::string describe(const path_filter& f, const scene& s) {
  std::vector<std::string> parts;
  const auto names = [&](const std::vector<int>& ids) {
    std::string out;
    for (int id : ids) out += (out.empty() ? "" : "|") + (id < 0 ? std::string("none") : s.surfaces()[size_t(id)].name);
    return out;
  };
  for (const auto& h : f.hit) parts.push_back("met " + names(h));
  if (!f.not_hit.empty()) parts.push_back("never met " + names(f.not_hit));
  if (f.fate >= 0) parts.push_back(std::string("fate ") + fate_name(photon_fate(f.fate)));
  if (f.min_bounces > 0) parts.push_back("at least " + std::to_string(f.min_bounces) + " bounces");
  if (!f.last.empty()) parts.push_back("last met " + names(f.last));
  if (f.detector >= 0) {
    std::string d = "reached " + s.detectors()[size_t(f.detector)].id;
    if (f.x1 < (1 << 30)) d += " cells " + std::to_string(f.x0) + ":" + std::to_string(f.x1) + "," +
                               std::to_string(f.y0) + ":" + std::to_string(f.y1);
    parts.push_back(d);
  }
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : ", ") + p;
  return out.empty() ? "every path" : out;
}

}  // namespace lg
