#include "core/sampler.h"

#include <bit>

namespace lg {

uint32_t reverse_bits32(uint32_t v) {
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
  v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
  return (v >> 16) | (v << 16);
}

namespace {

// Laine-Karras style permutation: each step changes a bit only as a function of the bits
// below it (x ^= x * even, + seed, * odd), so on bit-reversed values it is a nested scramble.
uint32_t laine_karras(uint32_t x, uint32_t seed) {
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return x;
}

uint32_t hash32(uint64_t a, uint64_t b, uint64_t c) {
  return uint32_t(mix64(hash_combine(hash_combine(a, b), c)) >> 32);
}

double to_unit(uint32_t v) {
  // 32 random bits are plenty for a stratified dimension; stay strictly below 1.
  return std::min(double(v) * 0x1.0p-32, 0x1.fffffffffffffp-1);
}

}  // namespace

uint32_t owen_scramble32(uint32_t v, uint32_t seed) {
  return reverse_bits32(laine_karras(reverse_bits32(v), seed));
}

uint32_t block_permute32(uint32_t i, uint32_t seed) {
  if (i < 2) return i;
  const int m = std::bit_width(i);           // i lies in [2^(m-1), 2^m)
  const uint32_t low = (1u << (m - 1)) - 1u;  // the bits a block may permute
  return (i & ~low) | (owen_scramble32(i, seed) & low);
}

uint32_t sobol_dim1(uint32_t i) {
  uint32_t v = 1u << 31, x = 0;
  for (; i; i >>= 1, v ^= v >> 1)
    if (i & 1u) x ^= v;
  return x;
}

namespace {

// Direction numbers of the first four Sobol dimensions: x (van der Corput), the Pascal matrix,
// then the primitive polynomials x^2 + x + 1 (m = 1, 3) and x^3 + x + 1 (m = 1, 3, 1), by the
// Bratley-Fox recurrence v_k = a_1 v_(k-1) ^ ... ^ v_(k-s) ^ (v_(k-s) >> s).
struct sobol_table {
  uint32_t v[4][32];
  sobol_table() {
    for (int k = 0; k < 32; ++k) v[0][k] = 1u << (31 - k);
    v[1][0] = 1u << 31;
    for (int k = 1; k < 32; ++k) v[1][k] = v[1][k - 1] ^ (v[1][k - 1] >> 1);
    const struct {
      int s;
      uint32_t a;  // inner coefficients a_1 .. a_(s-1), a_1 the highest bit
      uint32_t m[3];
    } poly[2] = {{2, 1, {1, 3, 0}}, {3, 1, {1, 3, 1}}};
    for (int d = 0; d < 2; ++d) {
      uint32_t* w = v[2 + d];
      const int s = poly[d].s;
      for (int k = 0; k < s; ++k) w[k] = poly[d].m[k] << (31 - k);
      for (int k = s; k < 32; ++k) {
        uint32_t x = w[k - s] ^ (w[k - s] >> s);
        for (int j = 1; j < s; ++j)
          if ((poly[d].a >> (s - 1 - j)) & 1u) x ^= w[k - j];
        w[k] = x;
      }
    }
  }
};

const sobol_table& sobol_directions() {
  static const sobol_table t;
  return t;
}

}  // namespace

uint32_t sobol32(uint32_t i, int d) {
  const uint32_t* v = sobol_directions().v[d];
  uint32_t x = 0;
  for (int k = 0; i; i >>= 1, ++k)
    if (i & 1u) x ^= v[k];
  return x;
}

uint32_t stream_keys::get(int m) {
  if (!((filled_ >> m) & 1u)) {
    key_[m] = hash32(seed_, point_, uint64_t(m));
    filled_ |= uint64_t(1) << m;
  }
  return key_[m];
}

sample_stream::sample_stream(uint64_t seed, uint64_t point, uint64_t index)
    : seed_(seed), point_(point), index_(index),
      rng_(seed, hash_combine(0x5a3c1e0full + point, index)) {}

sample_stream::sample_stream(stream_keys& keys, uint64_t index)
    : sample_stream(keys.seed(), keys.point(), index) {
  keys_ = &keys;
}

uint32_t sample_stream::key(int m) { return keys_ ? keys_->get(m) : hash32(seed_, point_, uint64_t(m)); }

double sample_stream::get1d() {
  if (dim_ >= stratified_dims || index_ > UINT32_MAX) return rng_.uniform();
  const int d = dim_++;
  const uint32_t i = block_permute32(uint32_t(index_), key(2 * d));
  return to_unit(owen_scramble32(reverse_bits32(i), key(2 * d + 1)));
}

std::array<double, 2> sample_stream::get2d() {
  if (dim_ + 1 >= stratified_dims || index_ > UINT32_MAX) {
    dim_ = stratified_dims;
    const double a = rng_.uniform();
    return {a, rng_.uniform()};
  }
  const int d = dim_;
  dim_ += 2;
  const uint32_t i = block_permute32(uint32_t(index_), key(2 * d));
  return {to_unit(owen_scramble32(reverse_bits32(i), key(2 * d + 1))),
          to_unit(owen_scramble32(sobol_dim1(i), key(2 * d + 3)))};
}

}  // namespace lg

namespace lg {

std::array<double, 4> sample_stream::get4d() {
  if (dim_ + 3 >= stratified_dims || index_ > UINT32_MAX) {
    dim_ = stratified_dims;
    std::array<double, 4> r;
    for (double& x : r) x = rng_.uniform();
    return r;
  }
  const int d = dim_;
  dim_ += 4;
  const uint32_t i = block_permute32(uint32_t(index_), key(2 * d));
  std::array<double, 4> r;
  for (int k = 0; k < 4; ++k)
    r[std::size_t(k)] = to_unit(owen_scramble32(sobol32(i, k), key(2 * d + 1 + 2 * k)));
  return r;
}

}  // namespace lg
