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
  // Counting sort by bucket, keeping point order inside a bucket (deterministic).
  offsets_.assign(buckets + 1, 0);
  for (const auto& p : pairs) ++offsets_[p.first + 1];
  for (uint64_t b = 0; b < buckets; ++b) offsets_[b + 1] += offsets_[b];
  entries_.resize(pairs.size());
  std::vector<uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (const auto& p : pairs) entries_[fill[p.first]++] = p.second;
  // A point can land twice in one bucket through hash collisions of its cells: drop repeats.
  std::vector<uint32_t> compact;
  compact.reserve(entries_.size());
  std::vector<uint32_t> new_offsets(buckets + 1, 0);
  for (uint64_t b = 0; b < buckets; ++b) {
    const size_t start = compact.size();
    for (uint32_t k = offsets_[b]; k < offsets_[b + 1]; ++k)
      if (std::find(compact.begin() + start, compact.end(), entries_[k]) == compact.end())
        compact.push_back(entries_[k]);
    new_offsets[b + 1] = uint32_t(compact.size());
  }
  entries_ = std::move(compact);
  offsets_ = std::move(new_offsets);
}

}  // namespace lg
