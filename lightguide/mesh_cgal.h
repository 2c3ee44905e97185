// Mesh checks and booleans on CGAL's Polygon_mesh_processing, kept behind plain lightguide types
// so that only mesh_cgal.cpp pays CGAL's compile time.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/mesh.h"

namespace lg {

class mesh_boolean_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct cgal_mesh_report {
  bool manifold = true;          // every face could be added to a halfedge mesh
  bool closed = false;           // no border edges
  bool self_intersects = false;  // some faces intersect other than at shared edges or vertices
  double volume = 0.0;           // mm^3, only when closed
  double area = 0.0;             // mm^2
};

// CGAL's view of a mesh: manifoldness, closure, does_self_intersect, volume and area.
cgal_mesh_report cgal_inspect(const triangle_mesh& m);

// Checks a mesh meant to bound a solid, first problem only, as "face F: what is wrong": vertex
// coordinates not finite, a degenerate (zero-area) face, a boundary edge (open), an edge or
// vertex where the surface is not a 2-manifold, a face intersecting another ("face 17:
// self-intersects face 203"). Returns nothing for a valid solid boundary.
std::optional<std::string> check_solid_mesh(const triangle_mesh& m);

// a minus b by corefinement (Polygon_mesh_processing::corefine_and_compute_difference). Both
// must be closed, free of self-intersections and bound a volume. Face roles survive: faces of
// a keep their role, faces from b's boundary keep b's role (roles merged by name). Throws
// mesh_boolean_error saying which check failed.
triangle_mesh mesh_difference(const triangle_mesh& a, const triangle_mesh& b);

// Triangulates a convex polygon minus convex holes in the plane (constrained Delaunay, no
// added points): outer and each hole as vertex loops in either orientation, holes disjoint and
// strictly inside. Returns counter-clockwise triangles indexing the points in the order outer,
// holes[0], holes[1], ... Throws mesh_boolean_error on coincident points.
std::vector<std::array<uint32_t, 3>> triangulate_with_holes(
    const std::vector<Eigen::Vector2d>& outer,
    const std::vector<std::vector<Eigen::Vector2d>>& holes);

}  // namespace lg
