// Stratified sample streams for eye paths (pixel position, lens, and the first scattering
// decisions of every path), so that the N samples of one pixel cover each dimension evenly
// instead of i.i.d.: the variance of a Fresnel coin flip averaged over N samples falls like
// 1/N^2 rather than 1/N (DESIGN.md, "Combining with path tracing").
//
// Construction (pbrt-v4's padded Sobol sampler, written here from the papers):
//   * every dimension (1-D) or dimension pair (2-D) d uses the sample index permuted by a
//     nested random permutation that keeps each dyadic block [2^(m-1), 2^m) in place, seeded
//     by (seed, point, d); so each dimension is a stratified sequence by itself and different
//     dimensions are paired at random ("padding");
//   * 1-D: the van der Corput sequence; 2-D: the first two Sobol dimensions (a (0,2)-sequence);
//     each coordinate Owen-scrambled with the hash-based Laine-Karras permutation (Burley 2020,
//     "Practical hash-based Owen scrambling").
// Every prefix of 2^k samples of a dimension is then a (0, k, 1)- or (0, k, 2)-net, whatever k,
// so progressive runs stay stratified. Dimensions past `stratified_dims` come from a PCG32
// stream of (seed, point, index). Everything is a pure function of (seed, point, index): no
// state is shared between threads.
#pragma once

#include <array>
#include <cstdint>
#include <climits>

#include "core/rng.h"

namespace lg {

inline constexpr int sample_stratified_dims = 24;

// The scrambling seeds of one point's dimensions, hashed once for all of its samples (they
// depend on (seed, point) only; hashing them per sample cost a fifth of a path sample). Filled
// as the dimensions are first used; one object per thread.
class stream_keys {
 public:
  static constexpr int count = 2 * sample_stratified_dims;
  stream_keys(uint64_t seed, uint64_t point) : seed_(seed), point_(point) {}
  uint64_t seed() const { return seed_; }
  uint64_t point() const { return point_; }
  uint32_t get(int m);

 private:
  uint64_t seed_, point_;
  uint64_t filled_ = 0;
  uint32_t key_[count];
};

class sample_stream {
 public:
  static constexpr int stratified_dims = sample_stratified_dims;

  sample_stream(uint64_t seed, uint64_t point, uint64_t index);
  // The same stream as sample_stream(keys.seed(), keys.point(), index); `keys` must outlive it.
  sample_stream(stream_keys& keys, uint64_t index);

  double get1d();
  std::array<double, 2> get2d();
  // Four dimensions stratified jointly (the first four Sobol dimensions, one index permutation):
  // pixel position and lens together, so a thin-lens pixel's 4-D integral is sampled as a
  // whole (Burley 2020 pads Sobol in 4-D blocks for the same reason).
  std::array<double, 4> get4d();
  int dimension() const { return dim_; }

 private:
  uint64_t seed_, point_;
  uint64_t index_;
  stream_keys* keys_ = nullptr;  // key(m) = hash of (seed, point, m), cached there if given
  uint32_t key(int m);
  int dim_ = 0;
  pcg32 rng_;
};

// Building blocks, exposed for tests.
uint32_t reverse_bits32(uint32_t v);
// Nested (Owen) scrambling of the bits of v, most significant first: bit b flips according to a
// hash of the bits above it and the seed.
uint32_t owen_scramble32(uint32_t v, uint32_t seed);
// A permutation of the naturals that maps each block [2^(m-1), 2^m) onto itself (and 0 to 0).
uint32_t block_permute32(uint32_t i, uint32_t seed);
// Second Sobol dimension (the generator matrix of the Pascal triangle mod 2), as a 32-bit
// fraction.
uint32_t sobol_dim1(uint32_t i);
// Sobol dimension d in [0, 4) (direction numbers of Joe & Kuo 2008), as a 32-bit fraction.
uint32_t sobol32(uint32_t i, int d);

}  // namespace lg
