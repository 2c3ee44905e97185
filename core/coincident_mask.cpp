#include "core/coincident_mask.h"

#include <algorithm>
#include <cmath>

namespace lg {

void coincident_mask::build(std::vector<triangle> tris, double x0, double y0, double x1, double y1,
                            bool periodic, double slack) {
  periodic_ = periodic;
  period_ = y1 - y0;
  slack_ = slack;
  // A triangle mapped across a cylinder's seam has corners near both ends of y: unwrap it onto
  // the side of its first corner, then add a copy shifted by one period so that queries at
  // either end find it.
  if (periodic) {
    const size_t n = tris.size();
    for (size_t i = 0; i < n; ++i) {
      triangle& t = tris[i];
      for (Eigen::Vector2d* v : {&t.b, &t.c}) {
        if ((*v).y() - t.a.y() > 0.5 * period_) (*v).y() -= period_;
        if (t.a.y() - (*v).y() > 0.5 * period_) (*v).y() += period_;
      }
      const double lo = std::min({t.a.y(), t.b.y(), t.c.y()}), hi = std::max({t.a.y(), t.b.y(), t.c.y()});
      if (lo < y0 || hi > y1) {
        triangle s = t;
        const double shift = lo < y0 ? period_ : -period_;
        s.a.y() += shift;
        s.b.y() += shift;
        s.c.y() += shift;
        tris.push_back(s);
      }
    }
  }
  tris_ = std::move(tris);
  x0_ = x0;
  y0_ = y0;
  // About two triangles a bin on average, at most 256 x 256 bins.
  const int side = std::clamp(int(std::sqrt(double(tris_.size()) / 2.0)) + 1, 1, 256);
  nbx_ = nby_ = side;
  inv_bx_ = nbx_ / std::max(x1 - x0, 1e-300);
  inv_by_ = nby_ / std::max(y1 - y0, 1e-300);
  const auto bin_x = [&](double x) { return std::clamp(int(std::floor((x - x0_) * inv_bx_)), 0, nbx_ - 1); };
  const auto bin_y = [&](double y) { return std::clamp(int(std::floor((y - y0_) * inv_by_)), 0, nby_ - 1); };
  std::vector<uint32_t> count(size_t(nbx_) * size_t(nby_) + 1, 0);
  const auto for_bins = [&](const triangle& t, auto&& f) {
    const int bx0 = bin_x(std::min({t.a.x(), t.b.x(), t.c.x()}) - slack_);
    const int bx1 = bin_x(std::max({t.a.x(), t.b.x(), t.c.x()}) + slack_);
    const int by0 = bin_y(std::min({t.a.y(), t.b.y(), t.c.y()}) - slack_);
    const int by1 = bin_y(std::max({t.a.y(), t.b.y(), t.c.y()}) + slack_);
    for (int by = by0; by <= by1; ++by)
      for (int bx = bx0; bx <= bx1; ++bx) f(size_t(by) * size_t(nbx_) + size_t(bx));
  };
  for (const triangle& t : tris_) for_bins(t, [&](size_t b) { ++count[b + 1]; });
  for (size_t b = 1; b < count.size(); ++b) count[b] += count[b - 1];
  bin_first_ = count;
  bin_items_.assign(count.back(), 0);
  for (size_t i = 0; i < tris_.size(); ++i)
    for_bins(tris_[i], [&](size_t b) { bin_items_[count[b]++] = uint32_t(i); });
}

bool coincident_mask::inside(const triangle& t, double x, double y) const {
  // Signed distances to the three edges (positive inside, either winding).
  const Eigen::Vector2d p(x, y);
  const auto edge = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    return len > 0.0 ? (e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x())) / len : 0.0;
  };
  const double orient = (t.b - t.a).x() * (t.c - t.a).y() - (t.b - t.a).y() * (t.c - t.a).x();
  const double s = orient >= 0.0 ? 1.0 : -1.0;
  return s * edge(t.a, t.b) >= -slack_ && s * edge(t.b, t.c) >= -slack_ && s * edge(t.c, t.a) >= -slack_;
}

int coincident_mask::find(double x, double y) const {
  if (tris_.empty()) return -1;
  if (periodic_) y = y0_ + std::fmod(std::fmod(y - y0_, period_) + period_, period_);
  const int bx = int(std::floor((x - x0_) * inv_bx_)), by = int(std::floor((y - y0_) * inv_by_));
  if (bx < 0 || by < 0 || bx >= nbx_ || by >= nby_) {
    // Outside the bins by less than the slack still counts (bins cover the detector only).
    if (bx < -1 || by < -1 || bx > nbx_ || by > nby_) return -1;
  }
  const size_t b = size_t(std::clamp(by, 0, nby_ - 1)) * size_t(nbx_) + size_t(std::clamp(bx, 0, nbx_ - 1));
  for (uint32_t k = bin_first_[b]; k < bin_first_[b + 1]; ++k)
    if (inside(tris_[bin_items_[k]], x, y)) return int(bin_items_[k]);
  return -1;
}

}  // namespace lg
