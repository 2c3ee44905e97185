// Smooth patches of the scene's surfaces, so density-estimation kernels can be clipped to the
// patch a visible point lies on. A patch is a connected set of triangles of one surface id
// joined across edges that turn by less than 10 degrees (a flat wall, a smoothly tessellated
// sphere); its boundary is every other edge. Photons only land on the patch, so a kernel disc
// that hangs over its boundary gathers from less than pi r^2: on the 5 mm wide TIR wall of a
// light-guide rod a 6 mm kernel centred on the wall keeps 58 of its 113 mm^2 (less towards the
// wall's edges), so measured as a whole disc it would read half the light. The area of a disc
// clipped to the patch is exact for flat patches (the circle-polygon sum over the boundary
// edges near the disc) and, for curved ones, computed in the tangent plane.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/math.h"

namespace lg {

class surface_regions {
 public:
  // One mesh per Embree geometry: its vertices, triangles and per-triangle surface id.
  void add_mesh(const std::vector<vec3f>& vertices, const std::vector<std::array<uint32_t, 3>>& tris,
                const std::vector<int32_t>& face_surface);
  void finish();  // builds the search structure over all boundary edges

  int region(unsigned geom, unsigned prim) const { return region_of_[geom][prim]; }
  size_t region_count() const { return regions_; }
  size_t boundary_edge_count() const { return edges_.size(); }

  // Areas (mm^2) of the discs of radius r[i] (ascending, up to 3) around p that lie on region
  // g, in the plane of unit normal n (the winding normal of the triangle p lies on).
  void clipped_disc_areas(int g, const vec3& p, const vec3& n, const double* r, int count,
                          double* area) const;

 private:
  struct edge {
    vec3 a, b;  // directed: the region lies on the left, seen from its winding normal
    int32_t region;
  };
  struct node {
    Eigen::AlignedBox3d box;
    uint32_t first = 0, count = 0;  // leaf: edges [first, first + count); inner: count = 0
    uint32_t left = 0, right = 0;
  };
  uint32_t build_node(uint32_t first, uint32_t count, int depth);
  template <class F>
  void for_each_near(const vec3& p, double r, F&& f) const;

  std::vector<std::vector<int32_t>> region_of_;  // per geometry, per triangle
  size_t regions_ = 0;
  std::vector<edge> edges_;
  std::vector<node> nodes_;
};

// Signed area of the disc of radius r around the origin intersected with the triangle
// (origin, a, b) (2-D; positive when a, b turn counter-clockwise). Exposed for tests.
double disc_triangle_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r);

}  // namespace lg
