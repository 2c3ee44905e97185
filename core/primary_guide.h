// Guided sampling of the lens disc of every pixel of a thin-lens camera (or of a meter's
// aperture); pinholes are not guided (inside a pixel, stratified samples do well). A small LED
// seen through a lens and a light guide reaches a pixel only through a few spots of the lens,
// one per image of the LED in the guide's kaleidoscope, each a fraction of a millimetre
// across: uniform lens samples find it a few per cent of the time, which left the path tracer
// at parity with Cycles on the 1 mm rod scene of DESIGN.md.
//
// Each pixel keeps a G x G histogram over [0,1)^2 of its samples' values (the sum of f / p in
// a cell estimates N times the cell's integral of f, whatever densities drew the samples).
// The integrator calls rebuild() at fixed sample counts (the same for every thread count);
// the new density of a pixel is
//   p = a + (1 - a) G^2 h,  h the histograms of the pixel and its 8 neighbours (the light of
//       neighbouring pixels comes through nearly the same spots of the lens; 1.5x less MSE
//       than each pixel on its own), each cell shared equally with its 4 neighbours, normalised;
//   a = max(a_min, k / (k + hits)),  hits the pooled samples that found light,
// so a pixel that has seen little light stays near uniform and no region is ever left out
// (p >= a_min): the estimate f / p is unbiased for every density. A pixel where at least a
// quarter of the pooled samples found light is left uniform: guiding could gain at most 4x
// there, and a noisy density over light that fills the lens only adds noise. Samples are
// warped through the density's inverse CDF (the row by b, then the column within the row by
// a), a monotone map in each coordinate, so stratified points stay stratified within a
// density.
//
// Measured (tests/core/lens_guiding_test.cpp, bench/cycles): the rod 1.7-2x less MSE at 256 to
// 2048 samples per pixel, a 4 % spot of the lens 2x less; where the light comes through one
// compact spot that stratified uniform samples already resolve, up to 1.8x more. The solver
// key "guiding": false turns it off.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace lg {

// Samples per pixel (all replicates) at the first rebuild; later ones each time it doubles.
inline constexpr uint64_t primary_guide_first = 32;

class primary_guide {
 public:
  static constexpr double a_min = 0.2;    // smallest uniform share of a density
  static constexpr double hits_half = 128;  // k: pooled hits at which a density is half guided
  static constexpr double max_hit_share = 0.25;  // guided only below this share of hits

  struct image {
    int width, height;
  };

  primary_guide() = default;  // guides nothing
  // The pixels of `images` one after the other, row-major; G from the memory budget (16, 8 or
  // 4; 0: too many pixels to guide).
  explicit primary_guide(const std::vector<image>& images);

  bool active() const { return g_ > 0; }
  // Whether pixel k's density is not uniform (its samples must then come from a scramble
  // that drew none of the samples the density was learnt from).
  bool guided(size_t k) const { return g_ > 0 && guided_[k] != 0; }
  int bins() const { return g_; }

  struct warped {
    double a, b;    // the warped point in [0,1)^2
    double pdf;     // its density (1: uniform)
    int cell;       // histogram cell of the warped point
  };
  warped warp(size_t pixel, double a, double b) const;
  // The cell of a point drawn uniformly (by another technique), to record it.
  int cell_of(double a, double b) const {
    return std::min(g_ - 1, int(b * g_)) * g_ + std::min(g_ - 1, int(a * g_));
  }
  // A sample's value (f / p) in its cell; every sample must be recorded. Distinct pixels may
  // be recorded from different threads at once.
  void record(size_t pixel, int cell, double value);
  // New densities from everything recorded so far.
  void rebuild();
  // The integrators' schedule, called at the start of every round (so that all replicates of
  // a round draw from one density) with the samples per pixel so far: rebuilds from
  // primary_guide_first on, each time that count has doubled. True when it rebuilt: a new
  // epoch, whose guided samples must come from epoch_seed.
  bool rebuild_if_due(double samples_per_pixel);
  // The seed of guided pixels' samples in the current epoch: a new scramble for each density,
  // since a stratified sample avoids where the earlier ones fell, and drawn from a density
  // learnt from them it would be biased (+1 % on the rod in a first version).
  uint64_t epoch_seed(uint64_t seed) const;

  std::vector<double> state() const;
  // Throws std::invalid_argument when the state does not fit this guide.
  void restore(const std::vector<double>& state);

 private:
  void rebuild_pixel(size_t image, int x, int y, std::vector<double>& h);

  int g_ = 0;
  size_t pixels_ = 0;
  double next_ = double(primary_guide_first);  // samples per pixel at the next rebuild
  uint64_t epoch_ = 0;                         // rebuilds so far
  std::vector<image> images_;
  std::vector<size_t> image_offset_;
  std::vector<double> sum_;      // per pixel, G^2 cells: sum of recorded values
  std::vector<uint64_t> hits_;   // per pixel: recorded values > 0
  std::vector<uint64_t> samples_;  // per pixel: recorded values
  std::vector<float> cell_p_;    // per pixel, G^2 cells: cell probabilities (sum 1)
  std::vector<float> row_p_;     // per pixel, G rows: row probabilities
  std::vector<uint8_t> guided_;  // per pixel: 0 while uniform
  std::vector<double> blur_;     // rebuild's scratch
};

}  // namespace lg
