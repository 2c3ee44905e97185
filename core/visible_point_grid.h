// Spatial hash of visible points (pbrt-v4 SPPM habit): each point is entered in every grid
// cell its kernel sphere touches, so a photon hit looks up one cell. Rebuilt every pass;
// memory is proportional to the number of visible points, never to the number of photons.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"

namespace lg {

class visible_point_grid {
 public:
  // positions[i] with kernel radius radii[i]; points with radius <= 0 are left out.
  void build(const std::vector<vec3>& positions, const std::vector<double>& radii);

  // Calls f(i) for every point whose cell matches the cell of p (a superset of the points
  // within their radius of p; callers test the distance).
  template <class F>
  void for_each_candidate(const vec3& p, F&& f) const {
    if (entries_.empty()) return;
    const uint64_t b = bucket(cell_of(p));
    for (uint32_t k = offsets_[b]; k < offsets_[b + 1]; ++k) f(entries_[k]);
  }

 private:
  struct cell {
    int64_t x, y, z;
  };
  cell cell_of(const vec3& p) const {
    const vec3 q = (p - origin_) * inv_size_;
    return {int64_t(std::floor(q.x())), int64_t(std::floor(q.y())), int64_t(std::floor(q.z()))};
  }
  uint64_t bucket(const cell& c) const;

  vec3 origin_ = vec3::Zero();
  double inv_size_ = 1.0;
  uint64_t mask_ = 0;
  std::vector<uint32_t> offsets_;  // bucket -> first entry; size = buckets + 1
  std::vector<uint32_t> entries_;  // visible point indices, grouped by bucket
};

}  // namespace lg
