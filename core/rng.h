// PCG32 random streams. Every stream is a pure function of (seed, stream index), so results
// never depend on how work is split over threads (pbrt-v4 habit).
#pragma once

#include <cstdint>

namespace lg {

// SplitMix64 finaliser: a good 64-bit mixing function for deriving stream ids.
inline uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

inline uint64_t hash_combine(uint64_t a, uint64_t b) { return mix64(a ^ mix64(b + 0x632be59bd9b4e019ull)); }

class pcg32 {
 public:
  pcg32(uint64_t seed, uint64_t stream) { set_sequence(seed, stream); }

  void set_sequence(uint64_t seed, uint64_t stream) {
    state_ = 0;
    inc_ = (mix64(stream) << 1u) | 1u;
    next_u32();
    state_ += mix64(seed ^ 0xda3e39cb94b95bdbull);
    next_u32();
  }

  uint32_t next_u32() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
  }

  // Uniform double in [0, 1) with 53 random bits.
  double uniform() {
    const uint64_t hi = next_u32() >> 5;  // 27 bits
    const uint64_t lo = next_u32() >> 6;  // 26 bits
    return static_cast<double>((hi << 26) | lo) * 0x1.0p-53;
  }

 private:
  uint64_t state_ = 0;
  uint64_t inc_ = 1;
};

}  // namespace lg
