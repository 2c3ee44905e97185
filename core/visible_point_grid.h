// Spatial hash of visible points (pbrt-v4 SPPM habit), with direction bins for cone kernels:
// each point is entered in every grid cell its kernel sphere touches, and a cone kernel also
// in every direction bin its cone touches, so a photon hit looks up one cell and, for cones,
// one direction bin. Without the bins, wide kernels on a light guide's walls (where every
// visible point sees the same few millimetres) make each photon test thousands of cones that
// point elsewhere. Rebuilt every pass; memory is proportional to the number of visible points,
// never to the number of photons.
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"

namespace lg {

class visible_point_grid {
 public:
  // positions[i] with kernel radius radii[i] (points with radius <= 0 are left out); for a
  // cone kernel, axes[i] (unit, towards the light) and the sine of its outer half-angle;
  // axes[i] = 0 accepts every direction.
  void build(const std::vector<vec3>& positions, const std::vector<double>& radii,
             const std::vector<vec3>& axes, const std::vector<double>& sin_outer);

  // Calls f(i) for every point whose cell matches the cell of p and whose cone may hold
  // `towards_light` (a superset: callers test distance and angle).
  template <class F>
  void for_each_candidate(const vec3& p, const vec3& towards_light, F&& f) const {
    if (entries_.empty()) return;
    const cell c = cell_of(p);
    // Each point is visited from the one lookup it was entered for, so a hash collision between
    // the two buckets can never offer it twice.
    uint64_t b = bucket(c, any_direction);
    for (uint32_t k = offsets_[b]; k < offsets_[b + 1]; ++k)
      if (!binned_[entries_[k]]) f(entries_[k]);
    if (!has_cones_) return;
    b = bucket(c, direction_bin(towards_light));
    for (uint32_t k = offsets_[b]; k < offsets_[b + 1]; ++k)
      if (binned_[entries_[k]]) f(entries_[k]);
  }

 private:
  static constexpr uint32_t any_direction = 0xffffffffu;
  struct cell {
    int64_t x, y, z;
  };
  cell cell_of(const vec3& p) const {
    const vec3 q = (p - origin_) * inv_size_;
    return {int64_t(std::floor(q.x())), int64_t(std::floor(q.y())), int64_t(std::floor(q.z()))};
  }
  uint64_t bucket(const cell& c, uint32_t dir) const;
  // Cube-map bin of a unit direction: face x n x n.
  uint32_t direction_bin(const vec3& d) const;

  vec3 origin_ = vec3::Zero();
  double inv_size_ = 1.0;
  uint64_t mask_ = 0;
  int bins_ = 1;  // per cube face side
  bool has_cones_ = false;
  std::vector<uint32_t> offsets_;  // bucket -> first entry; size = buckets + 1
  std::vector<uint32_t> entries_;  // visible point indices, grouped by bucket
  std::vector<char> binned_;       // per point: entered by direction bins
};

}  // namespace lg
