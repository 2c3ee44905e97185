#include "core/visible_point_grid.h"

#include <algorithm>

#include "core/rng.h"

namespace lg {

uint64_t visible_point_grid::bucket(const cell& c) const {
  return mix64(uint64_t(c.x) * 73856093ull ^ uint64_t(c.y) * 19349663ull ^
               uint64_t(c.z) * 83492791ull) & mask_;
}

void visible_point_grid::build(const std::vector<vec3>& positions, const std::vector<double>& radii) {
  entries_.clear();
  offsets_.clear();
  double r_max = 0.0;
  Eigen::AlignedBox3d box;
  size_t active = 0;
  for (size_t i = 0; i < positions.size(); ++i)
    if (radii[i] > 0.0) {
      r_max = std::max(r_max, radii[i]);
      box.extend(positions[i]);
      ++active;
    }
  if (active == 0) return;
  // Cells as large as the largest kernel: every point touches at most 8 cells of its size.
  origin_ = box.min() - vec3::Constant(r_max);
  inv_size_ = 1.0 / r_max;
  uint64_t buckets = 1;
  while (buckets < 4 * active) buckets <<= 1;
  mask_ = buckets - 1;

  std::vector<std::pair<uint64_t, uint32_t>> pairs;  // (bucket, point)
  pairs.reserve(active * 8);
  for (size_t i = 0; i < positions.size(); ++i) {
    if (radii[i] <= 0.0) continue;
    const vec3 r = vec3::Constant(radii[i]);
    const cell lo = cell_of(positions[i] - r), hi = cell_of(positions[i] + r);
    for (int64_t z = lo.z; z <= hi.z; ++z)
      for (int64_t y = lo.y; y <= hi.y; ++y)
        for (int64_t x = lo.x; x <= hi.x; ++x) pairs.push_back({bucket({x, y, z}), uint32_t(i)});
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
