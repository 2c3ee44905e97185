// Counting light at object faces without changing how the faces act on it.
//
// Two things count at a face:
//   * A detector plane or cylinder that lies on faces of an object (within the scene's face
//     tolerance, scene::face_tolerance()). Traced as two surfaces at one place, the photon
//     would meet only one of them (Embree reports one hit, and the offset origin of the next
//     ray skips the other), so a detector on a rod's exit face read 0.66 instead of 0.83 of the
//     flux. Instead, the detector is taken to lie on the face, infinitesimally on one side of
//     it (a "layer"): outside a solid, or, for a sheet that bounds no solid, on the side its
//     front faces. That is the limit of the same detector moved off the face into the air
//     around it, which is what an engineer measuring "at the face" means. Where it lies on a
//     face its own triangles are cut away (an Embree filter rejects their hits inside the
//     coincident region, core/coincident_mask.h) and the face's hits carry the detector: a ray
//     arriving at the face from the detector's side passes the detector first; a ray leaving
//     the face into that side passes it after the face has acted (reflected or refracted it).
//     A pass is counted as any detector hit: at the front it is counted, an absorbing detector
//     stops the photon; at the back it is not counted, an absorbing detector absorbs it.
//   * A surface receiver (spec type surface_receiver): a tally on a geometry's own faces that
//     counts the light arriving at them ("incident"), leaving them ("exiting") or absorbed by
//     them, from or into one side of the faces or both. It never changes a photon.
// Sides are given relative to the face's winding normal: +1 the side it points to (outside a
// solid, whose normals point out), -1 the other, 0 both.
#pragma once

#include <cstdint>

namespace lg {

enum class attach_kind : uint8_t { layer, incident, exiting, absorbed };

struct face_attachment {
  int32_t detector = -1;  // index into scene::detectors()
  attach_kind kind = attach_kind::layer;
  int8_t side = 0;  // layer: the side the detector lies on (+1 or -1); receivers: 0 for both
};

// The attachments of a set of triangles: [first, first + count) of scene::attachments().
struct attachment_list {
  uint32_t first = 0, count = 0;
};

// Whether a side of the face (+1 / -1) is one a receiver with `side` counts.
inline bool side_counts(int8_t side, int which) { return side == 0 || side == which; }

}  // namespace lg
