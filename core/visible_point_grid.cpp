#include "core/visible_point_grid.h"

#include <algorithm>

#include "core/rng.h"

namespace lg {

uint64_t visible_point_grid::bucket(const cell& c, uint32_t dir) const {
  return mix64(uint64_t(c.x) * 73856093ull ^ uint64_t(c.y) * 19349663ull ^
               uint64_t(c.z) * 83492791ull ^ (uint64_t(dir) + 1) * 0x9e3779b97f4a7c15ull) & mask_;
}

uint32_t visible_point_grid::direction_bin(const vec3& d) const {
  const vec3 a = d.cwiseAbs();
  int axis = a.x() >= a.y() ? (a.x() >= a.z() ? 0 : 2) : (a.y() >= a.z() ? 1 : 2);
  const double m = a[axis];
  const double u = d[(axis + 1) % 3] / m, v = d[(axis + 2) % 3] / m;  // in [-1, 1]
  const int face = 2 * axis + (d[axis] < 0.0 ? 1 : 0);
  const int iu = std::clamp(int((u + 1.0) * 0.5 * bins_), 0, bins_ - 1);
  const int iv = std::clamp(int((v + 1.0) * 0.5 * bins_), 0, bins_ - 1);
  return uint32_t((face * bins_ + iu) * bins_ + iv);
}

void visible_point_grid::build(const std::vector<vec3>& positions, const std::vector<double>& radii,
                               const std::vector<vec3>& axes, const std::vector<double>& sin_outer) {
  entries_.clear();
  offsets_.clear();
  double r_max = 0.0;
  Eigen::AlignedBox3d box;
  size_t active = 0;
  std::vector<double> cone_sines;
  for (size_t i = 0; i < positions.size(); ++i)
    if (radii[i] > 0.0) {
      r_max = std::max(r_max, radii[i]);
      box.extend(positions[i]);
      ++active;
      if (axes[i].squaredNorm() > 0.0) cone_sines.push_back(sin_outer[i]);
    }
  if (active == 0) return;
  // Cells as large as the largest kernel: every point touches at most 8 cells of its size.
  origin_ = box.min() - vec3::Constant(r_max);
  inv_size_ = 1.0 / r_max;
  // Direction bins about four median cone radii wide (at most 256 a cube side): a typical
  // cone touches a few bins; cones wider than half a bin accept every direction.
  has_cones_ = !cone_sines.empty();
  bins_ = 1;
  if (has_cones_) {
    std::nth_element(cone_sines.begin(), cone_sines.begin() + long(cone_sines.size() / 2), cone_sines.end());
    const double theta = std::asin(std::min(1.0, cone_sines[cone_sines.size() / 2]));
    bins_ = std::clamp(int(0.5 / std::max(theta, 1e-3)), 1, 256);
  }
  const double bin_angle = 2.0 / bins_;  // tangent-plane width: the angle at a face centre
  uint64_t buckets = 1;
  while (buckets < 4 * active) buckets <<= 1;
  mask_ = buckets - 1;

  std::vector<std::pair<uint64_t, uint32_t>> pairs;  // (bucket, point)
  pairs.reserve(active * 8);
  std::vector<uint32_t> dirs;
  binned_.assign(positions.size(), 0);
  for (size_t i = 0; i < positions.size(); ++i) {
    if (radii[i] <= 0.0) continue;
    // Direction bins of the cone: its axis and 16 directions just outside its rim (bins
    // are wider than the cone, so no bin lies inside it untouched by these).
    dirs.clear();
    const double theta = axes[i].squaredNorm() > 0.0 ? std::asin(std::min(1.0, sin_outer[i])) : HUGE_VAL;
    if (bins_ > 1 && theta < 0.5 * bin_angle) {
      const frame f(axes[i]);
      dirs.push_back(direction_bin(axes[i]));
      const double t = std::min(1.05 * theta + 1e-6, 0.5 * pi), st = std::sin(t), ct = std::cos(t);
      for (int k = 0; k < 16; ++k) {
        const double phi = 2.0 * pi * k / 16.0;
        dirs.push_back(direction_bin(f.to_world(vec3(st * std::cos(phi), st * std::sin(phi), ct)).normalized()));
      }
      std::sort(dirs.begin(), dirs.end());
      dirs.erase(std::unique(dirs.begin(), dirs.end()), dirs.end());
      binned_[i] = 1;
    } else {
      dirs.push_back(any_direction);
    }
    const vec3 r = vec3::Constant(radii[i]);
    const cell lo = cell_of(positions[i] - r), hi = cell_of(positions[i] + r);
    for (int64_t z = lo.z; z <= hi.z; ++z)
      for (int64_t y = lo.y; y <= hi.y; ++y)
        for (int64_t x = lo.x; x <= hi.x; ++x)
          for (uint32_t dir : dirs) pairs.push_back({bucket({x, y, z}, dir), uint32_t(i)});
  }
  // Sorted by bucket, then point (deterministic); a point can land twice in one bucket
  // through hash collisions of its cells: drop the repeats.
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  offsets_.assign(buckets + 1, 0);
  for (const auto& p : pairs) ++offsets_[p.first + 1];
  for (uint64_t b = 0; b < buckets; ++b) offsets_[b + 1] += offsets_[b];
  entries_.resize(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) entries_[i] = pairs[i].second;
}

}  // namespace lg
