// What a ray meets at a surface: the indices on both sides, the material that acts, and the
// media beyond if it crosses. Shared by photon and eye paths so both track media identically.
#pragma once

#include "core/scene.h"

namespace lg {

struct surface_crossing {
  interaction it;      // direction, facing normal, n1 (arriving side), n2 (beyond)
  int material;        // the material that decides reflection/transmission
  int surface;         // the surface record whose material that is (the ledger books there)
  media_stack after;   // media the ray is in if it crosses
};

// h is the hit of the ray o + t d; media is what the ray travels in.
surface_crossing resolve_crossing(const scene& s, const ray_hit& h, const vec3& o, const vec3& d,
                                  const media_stack& media);

// Eye paths: whether an absorbing detector lying on the face of hit h, on `side` of it (+1:
// where its winding normal points), covers the hit point (core/face_attachments.h). A ray
// arriving from that side meets it before the face, one leaving into it after: to the eye it
// is black. Detector `own` is skipped (the one an eye path starts from).
bool absorbing_layer(const scene& s, const ray_hit& h, int side, int own = -1);

}  // namespace lg
