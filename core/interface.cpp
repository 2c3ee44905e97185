#include "core/interface.h"


namespace lg {
namespace {

void cross(media_stack& m, int solid, bool entering) {
  if (entering)
    m.push(solid);
  else
    m.remove(solid);
}

}  // namespace

surface_crossing resolve_crossing(const scene& s, const ray_hit& h, const vec3& o, const vec3& d,
                                  const media_stack& media) {
  const surface& sf = s.surfaces()[h.surface];
  const double cos_d = d.dot(h.ng);  // < 0: arriving on the side the normal points to
  surface_crossing c{{d, cos_d < 0.0 ? h.ng : vec3(-h.ng), 1.0, 1.0}, sf.material, h.surface, media};
  if (sf.solid < 0) return c;

  const auto& mediums = s.media();
  const int cur = media.top();
  // Outward normals: arriving against the normal means entering the solid.
  const bool entering = cos_d < 0.0;
  const int here = entering || cur == sf.solid ? cur : sf.solid;
  cross(c.after, sf.solid, entering);
  // Touching solids: a coincident face of another solid changes the medium beyond.
  if (s.solids_may_touch()) {
    const double tol = scene::coincidence_tolerance(h.p, cos_d);
    ray_hit h2;
    if (s.intersect_excluding(o, d, h.geom, h.t - tol, h.t + tol, h2)) {
      const surface& s2 = s.surfaces()[h2.surface];
      if (s2.solid >= 0 && s2.solid != sf.solid) {
        cross(c.after, s2.solid, d.dot(h2.ng) < 0.0);
        if (!s.materials()[s2.material]->is_dielectric()) {  // opaque wins
          c.material = s2.material;
          c.surface = h2.surface;
        }
      }
    }
  }
  c.it.n1 = here >= 0 ? mediums[here].ior : 1.0;
  c.it.n2 = c.after.top() >= 0 ? mediums[c.after.top()].ior : 1.0;
  return c;
}

bool absorbing_layer(const scene& s, const ray_hit& h, int side, int own) {
  if (h.attach < 0) return false;
  const face_attachment* a = s.attachments(h.attach);
  const uint32_t n = s.attachment_list_at(h.attach).count;
  for (uint32_t i = 0; i < n; ++i)
    if (a[i].kind == attach_kind::layer && a[i].side == side && a[i].detector != own &&
        s.detectors()[size_t(a[i].detector)].absorbing &&
        s.detector_frame(size_t(a[i].detector)).covers(h.p))
      return true;
  return false;
}

}  // namespace lg
