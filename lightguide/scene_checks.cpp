#include "lightguide/scene_checks.h"

#include <cstdio>

namespace lg {

namespace {

std::string point_text(const vec3& p) {
  char b[96];
  std::snprintf(b, sizeof b, "[%g, %g, %g]", p.x(), p.y(), p.z());
  return b;
}

// Faces of each object crossed by one ray from p out of the committed scene (Embree); an odd
// count means p lies inside that object when it is closed.
std::vector<int> crossings_from(const scene& s, const vec3& p) {
  // A direction unlikely to run along the edges of axis-aligned meshes.
  const vec3 d = vec3(0.5773, 0.5871, 0.5679).normalized();
  std::vector<int> n(s.objects().size(), 0);
  vec3 o = p;
  ray_hit h;
  for (int guard = 0; guard < 1'000'000 && s.intersect(o, d, h); ++guard) {
    const int obj = s.surfaces()[h.surface].object;
    if (obj >= 0) ++n[size_t(obj)];
    o = scene::offset_origin(h.p, h.ng, d);
  }
  return n;
}

}  // namespace

std::vector<std::string> scene_warnings(const scene& s) {
  // Closed objects that absorb on every face.
  std::vector<bool> black(s.objects().size(), false);
  bool any = false;
  for (size_t i = 0; i < s.objects().size(); ++i) {
    const scene_object& o = s.objects()[i];
    bool all = !o.role_material.empty();
    for (int m : o.role_material) all = all && s.materials()[size_t(m)]->absorbs_everything();
    black[i] = all && !check_closed(o.mesh);
    any = any || black[i];
  }
  std::vector<std::string> w;
  if (!any) return w;
  const auto enclosing = [&](const vec3& p, const auto& warn) {
    const std::vector<int> n = crossings_from(s, p);
    for (size_t i = 0; i < n.size(); ++i)
      if (black[i] && n[i] % 2 == 1) warn(s.objects()[i].id);
  };
  for (size_t i = 0; i < s.sources().size(); ++i) {
    const vec3 p = s.sources()[i]->reference_point();
    enclosing(p, [&](const std::string& id) {
      w.push_back("source " + std::to_string(i) + " at " + point_text(p) +
                  " lies inside the closed absorber '" + id + "': all of its light is absorbed there");
    });
  }
  for (const irradiance_detector& d : s.detectors())
    enclosing(d.surface_point(0.0, 0.0), [&](const std::string& id) {
      w.push_back("detector '" + d.id + "' lies inside the closed absorber '" + id +
                  "': no light can reach it");
    });
  return w;
}

}  // namespace lg
