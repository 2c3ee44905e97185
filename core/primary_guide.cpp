#include "core/primary_guide.h"

#include "core/rng.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lg {

namespace {

constexpr size_t cell_budget = size_t(1) << 22;  // 4 Mi cells: 48 MiB of guide state

int bins_for(size_t pixels) {
  for (int g : {16, 8, 4})
    if (pixels * size_t(g * g) <= cell_budget) return g;
  return 0;
}

// Inverts a piecewise-constant distribution of n cells with probabilities p (sum ~1) at u:
// the cell, and u's position inside it in [0,1).
int invert(const float* p, int n, double u, double& frac) {
  double c = 0.0;
  for (int i = 0; i < n - 1; ++i) {
    const double next = c + double(p[i]);
    if (u < next) {
      frac = p[i] > 0.0f ? (u - c) / double(p[i]) : 0.0;
      return i;
    }
    c = next;
  }
  frac = p[n - 1] > 0.0f ? (u - c) / double(p[n - 1]) : 0.0;
  return n - 1;
}

double below_one(double x) { return std::clamp(x, 0.0, 0x1.fffffffffffffp-1); }

}  // namespace

primary_guide::primary_guide(const std::vector<image>& images) : images_(images) {
  for (const image& im : images) {
    image_offset_.push_back(pixels_);
    pixels_ += size_t(im.width) * size_t(im.height);
  }
  g_ = bins_for(pixels_);
  if (g_ == 0 || pixels_ == 0) {
    g_ = 0;
    return;
  }
  const size_t cells = pixels_ * size_t(g_ * g_);
  sum_.assign(cells, 0.0);
  hits_.assign(pixels_, 0);
  samples_.assign(pixels_, 0);
  cell_p_.assign(cells, 0.0f);
  row_p_.assign(pixels_ * size_t(g_), 0.0f);
  guided_.assign(pixels_, 0);
}

primary_guide::warped primary_guide::warp(size_t k, double a, double b) const {
  if (g_ == 0 || !guided_[k]) return {a, b, 1.0, g_ > 0 ? cell_of(a, b) : 0};
  const size_t n = size_t(g_) * size_t(g_);
  const float* rows = &row_p_[k * size_t(g_)];
  double fy = 0.0, fx = 0.0;
  const int iy = invert(rows, g_, b, fy);
  // The row's cells, renormalised: invert the conditional by scaling u instead.
  const float* cells = &cell_p_[k * n + size_t(iy) * size_t(g_)];
  const int ix = invert(cells, g_, a * double(rows[iy]), fx);
  const double p = double(cells[ix]) * double(n);
  return {below_one((ix + fx) / g_), below_one((iy + fy) / g_), p, iy * g_ + ix};
}

void primary_guide::record(size_t k, int cell, double value) {
  if (g_ == 0) return;
  ++samples_[k];
  if (!(value > 0.0)) return;
  sum_[k * size_t(g_) * size_t(g_) + size_t(cell)] += value;
  ++hits_[k];
}

void primary_guide::rebuild() {
  if (g_ == 0) return;
  // A pixel's density reads only the sums, never another pixel's density: any order will do.
  std::vector<double> h(size_t(g_) * size_t(g_));
  for (size_t i = 0; i < images_.size(); ++i)
    for (int y = 0; y < images_[i].height; ++y)
      for (int x = 0; x < images_[i].width; ++x) rebuild_pixel(i, x, y, h);
}

bool primary_guide::rebuild_if_due(double samples_per_pixel) {
  if (g_ == 0 || samples_per_pixel < next_) return false;
  rebuild();
  next_ = 2.0 * samples_per_pixel;
  ++epoch_;
  return true;
}

uint64_t primary_guide::epoch_seed(uint64_t seed) const {
  return epoch_ > 0 ? hash_combine(seed, 0x6e70c400ull + epoch_) : seed;
}

void primary_guide::rebuild_pixel(size_t i, int px, int py, std::vector<double>& h) {
  const int g = g_;
  const size_t n = size_t(g) * size_t(g);
  const image& im = images_[i];
  const size_t k = image_offset_[i] + size_t(py) * size_t(im.width) + size_t(px);
  std::fill(h.begin(), h.end(), 0.0);
  uint64_t hits = 0, samples = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int x = px + dx, y = py + dy;
      if (x < 0 || y < 0 || x >= im.width || y >= im.height) continue;
      const size_t q = image_offset_[i] + size_t(y) * size_t(im.width) + size_t(x);
      hits += hits_[q];
      samples += samples_[q];
      const double* s = &sum_[q * n];
      for (size_t c = 0; c < n; ++c) h[c] += s[c];
    }
  if (hits == 0) return;  // nothing seen: stays as it is
  if (double(hits) >= max_hit_share * double(samples)) {
    guided_[k] = 0;
    return;
  }
  // A spot seen in one cell usually spills into its neighbours: each cell shares its light
  // with its 4 neighbours equally (on the rod, 1.7x less MSE than keeping it, 1.3x less than
  // sharing half as much).
  std::vector<double>& b = blur_;
  b.assign(n, 0.0);
  double total = 0.0;
  for (int y = 0; y < g; ++y)
    for (int x = 0; x < g; ++x) {
      double v = h[size_t(y * g + x)];
      if (x > 0) v += h[size_t(y * g + x - 1)];
      if (x + 1 < g) v += h[size_t(y * g + x + 1)];
      if (y > 0) v += h[size_t((y - 1) * g + x)];
      if (y + 1 < g) v += h[size_t((y + 1) * g + x)];
      b[size_t(y * g + x)] = v;
      total += v;
    }
  if (!(total > 0.0)) return;
  const double a = std::max(a_min, hits_half / (hits_half + double(hits)));
  float* cp = &cell_p_[k * n];
  float* rp = &row_p_[k * size_t(g)];
  for (int y = 0; y < g; ++y) {
    double row = 0.0;
    for (int x = 0; x < g; ++x) {
      cp[y * g + x] = float(a / double(n) + (1.0 - a) * b[size_t(y * g + x)] / total);
      row += double(cp[y * g + x]);
    }
    rp[y] = float(row);
  }
  guided_[k] = 1;
}

std::vector<double> primary_guide::state() const {
  std::vector<double> out;
  out.reserve(1 + sum_.size() + 4 * pixels_ + cell_p_.size() + row_p_.size());
  out.push_back(double(g_));
  out.push_back(next_);
  out.push_back(double(epoch_));
  out.insert(out.end(), sum_.begin(), sum_.end());
  for (size_t k = 0; k < pixels_; ++k) out.push_back(double(hits_[k]));
  for (size_t k = 0; k < pixels_; ++k) out.push_back(double(samples_[k]));
  for (size_t k = 0; k < pixels_; ++k) out.push_back(double(guided_[k]));
  for (float p : cell_p_) out.push_back(double(p));
  for (float p : row_p_) out.push_back(double(p));
  return out;
}

void primary_guide::restore(const std::vector<double>& st) {
  const size_t n = size_t(g_) * size_t(g_);
  const size_t expect = 3 + pixels_ * n * 2 + pixels_ * 3 + pixels_ * size_t(g_);
  if (st.size() < 3 || st[0] != double(g_) || st.size() != (g_ == 0 ? 3 : expect))
    throw std::invalid_argument("the lens guide does not fit this scene");
  if (!(st[1] >= 0.0 && st[1] < 1e19) || !(st[2] >= 0.0 && st[2] < 1e6) || st[2] != std::floor(st[2]))
    throw std::invalid_argument("the lens guide holds an impossible schedule");
  next_ = st[1];
  epoch_ = uint64_t(st[2]);
  size_t i = 3;
  for (double& v : sum_) {
    v = st[i++];
    if (!(v >= 0.0 && v < 1e300)) throw std::invalid_argument("the lens guide holds an impossible sum");
  }
  for (size_t k = 0; k < pixels_; ++k) {
    const double h = st[i++];
    if (!(h >= 0.0 && h < 1e19)) throw std::invalid_argument("the lens guide holds an impossible count");
    hits_[k] = uint64_t(h);
  }
  for (size_t k = 0; k < pixels_; ++k) {
    const double m = st[i++];
    if (!(m >= double(hits_[k]) && m < 1e19)) throw std::invalid_argument("the lens guide holds an impossible count");
    samples_[k] = uint64_t(m);
  }
  for (size_t k = 0; k < pixels_; ++k) guided_[k] = st[i++] != 0.0;
  for (float& p : cell_p_) {
    const double v = st[i++];
    if (!(v >= 0.0 && v <= 1.0)) throw std::invalid_argument("the lens guide holds an impossible density");
    p = float(v);
  }
  for (float& p : row_p_) {
    const double v = st[i++];
    if (!(v >= 0.0 && v <= 1.0 + 1e-5)) throw std::invalid_argument("the lens guide holds an impossible density");
    p = float(v);
  }
}

}  // namespace lg
