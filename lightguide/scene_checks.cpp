#include "lightguide/scene_checks.h"

#include <cstdio>

namespace lg {

namespace {

std::string point_text(const vec3& p) {
  char b[96];
  std::snprintf(b, sizeof b, "[%g, %g, %g]", p.x(), p.y(), p.z());
  return b;
}

// Moller-Trumbore: does the ray o + t d (t > 0) cross triangle abc?
bool ray_crosses(const vec3& o, const vec3& d, const vec3& a, const vec3& b, const vec3& c) {
  const vec3 e1 = b - a, e2 = c - a, pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) < 1e-300) return false;
  const double inv = 1.0 / det;
  const vec3 tv = o - a;
  const double u = tv.dot(pv) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const vec3 qv = tv.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  return e2.dot(qv) * inv > 0.0;
}

}  // namespace

bool point_inside_closed_mesh(const triangle_mesh& m, const vec3& p) {
  // An irrational-ish direction avoids running exactly along edges of axis-aligned meshes.
  const vec3 d = vec3(0.5773, 0.5871, 0.5679).normalized();
  int crossings = 0;
  for (const auto& t : m.triangles)
    crossings += ray_crosses(p, d, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
  return crossings % 2 == 1;
}

std::vector<std::string> scene_warnings(const scene& s) {
  std::vector<std::string> w;
  for (const scene_object& o : s.objects()) {
    bool black = !o.role_material.empty();
    for (int m : o.role_material) black = black && s.materials()[size_t(m)]->absorbs_everything();
    if (!black || check_closed(o.mesh)) continue;  // only closed, all-black objects
    for (size_t i = 0; i < s.sources().size(); ++i) {
      const vec3 p = s.sources()[i]->reference_point();
      if (point_inside_closed_mesh(o.mesh, p))
        w.push_back("source " + std::to_string(i) + " at " + point_text(p) +
                    " lies inside the closed absorber '" + o.id +
                    "': all of its light is absorbed there");
    }
    for (const irradiance_detector& d : s.detectors()) {
      const vec3 p = d.surface_point(0.0, 0.0);
      if (point_inside_closed_mesh(o.mesh, p))
        w.push_back("detector '" + d.id + "' lies inside the closed absorber '" + o.id +
                    "': no light can reach it");
    }
  }
  return w;
}

}  // namespace lg
