// The cells of a surface receiver (core/face_attachments.h) over the faces it counts at.
//
// Frame: faces that lie in one plane get a plane frame (normal: their winding normal, outward
// on a solid; the cells span the bounding rectangle of the faces in it); faces on the side of a
// cylinder get a cylinder frame (x along the axis from the middle of the faces' axial extent,
// y = radius x azimuth from `up`, over the whole circumference). Any other set of faces has no
// such frame and is refused. `up` fixes the frame's y (plane) or azimuth 0 (cylinder); by
// default, for a plane the world axis Y, Z or X along which the faces extend farthest (within
// 1 %, the first in that order), projected into the plane; for a cylinder world Y (else Z).
// The cylinder's axis points along its largest world component.
//
// Cells are those of an irradiance_plane or cylinder_surface with that frame; a cell's area is
// the exact area of the faces inside it (each triangle clipped by the cell's bounding planes:
// for a cylinder, planes through the axis at the cell's azimuths), so an irradiance is flux
// over face area, and a cell with no face has no area.
#pragma once

#include <optional>
#include <stdexcept>
#include <vector>

#include "core/detector.h"

namespace lg {

struct receiver_face {
  vec3 v[3];
  unsigned geom = 0, prim = 0;  // Embree geometry and triangle
};

// The parts of the faces inside each cell (clipped triangles, fanned), for sampling points on
// the faces of a cell by area.
struct receiver_pieces {
  struct piece {
    vec3 a, b, c;
    double area = 0.0;
    unsigned geom = 0, prim = 0;
  };
  std::vector<uint32_t> cell_first;  // pieces of cell k: [cell_first[k], cell_first[k + 1])
  std::vector<piece> pieces;
};

// Sets d's frame (shape, center, normal, up, width, height, radius) for d.nx x d.ny cells over
// the faces, its face_area_mm2 and pieces. Throws std::invalid_argument when the faces are
// neither flat nor the side of a cylinder (or `up` lies along the normal or axis).
void layout_receiver(irradiance_detector& d, const std::vector<receiver_face>& faces,
                     const std::optional<vec3>& up, double tolerance);

}  // namespace lg
