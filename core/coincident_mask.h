// Where a detector lies on object faces, in the detector's own 2-D coordinates (a plane: its
// frame's x, y; a cylinder: x along the axis from its middle, y = radius x azimuth in
// [-pi r, pi r)). The region is the union of the coincident triangles, mapped through the
// same coordinates; a uniform grid of bins keeps the point query to a few triangle tests.
// A point within `slack` (mm) of a triangle counts as inside it, so that the seams between
// neighbouring triangles leave no crack through which a ray would meet the detector itself.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace lg {

class coincident_mask {
 public:
  struct triangle {
    Eigen::Vector2d a, b, c;  // in the detector's 2-D coordinates
    unsigned geom = 0, prim = 0;  // the Embree geometry and triangle it came from
  };

  bool empty() const { return tris_.empty(); }
  size_t size() const { return tris_.size(); }
  // Builds the bins over [x0, x1] x [y0, y1]; periodic: y wraps with period y1 - y0 (a
  // cylinder's circumference), and triangles crossing the seam are split between both ends.
  void build(std::vector<triangle> tris, double x0, double y0, double x1, double y1, bool periodic,
             double slack);
  // Index of a triangle containing (x, y), or -1.
  int find(double x, double y) const;
  const triangle& at(int i) const { return tris_[size_t(i)]; }

 private:
  bool inside(const triangle& t, double x, double y) const;
  std::vector<triangle> tris_;
  std::vector<uint32_t> bin_first_, bin_items_;  // CSR: the triangles overlapping each bin
  double x0_ = 0, y0_ = 0, inv_bx_ = 1, inv_by_ = 1, period_ = 0, slack_ = 0;
  int nbx_ = 0, nby_ = 0;
  bool periodic_ = false;
};

}  // namespace lg
