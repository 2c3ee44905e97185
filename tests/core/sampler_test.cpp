// The stratified sample streams (core/sampler.h): exact net properties for every power-of-two
// prefix, block-preserving index permutations, independence of padded dimensions, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/sampler.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

TEST(sampler, block_permutation_keeps_every_dyadic_block) {
  for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
    for (int m = 1; m <= 12; ++m) {
      const uint32_t lo = 1u << (m - 1), hi = 1u << m;
      std::set<uint32_t> seen;
      for (uint32_t i = lo; i < hi; ++i) {
        const uint32_t p = block_permute32(i, seed);
        EXPECT_GE(p, lo);
        EXPECT_LT(p, hi);
        seen.insert(p);
      }
      EXPECT_EQ(seen.size(), size_t(hi - lo)) << "block " << m << " seed " << seed;
    }
    EXPECT_EQ(block_permute32(0, seed), 0u);
  }
}

TEST(sampler, permutation_is_not_the_identity) {
  int moved = 0;
  for (uint32_t i = 0; i < 1024; ++i) moved += block_permute32(i, 12345u) != i;
  EXPECT_GT(moved, 900);
}

TEST(sampler, one_d_prefixes_are_stratified) {
  // Each prefix of 2^k samples of one dimension puts exactly one sample in every interval of
  // length 2^-k: the Owen-scrambled van der Corput sequence with a block-preserving index.
  for (uint64_t point : {0ull, 7ull, 123456ull}) {
    for (int dim = 0; dim < 5; ++dim) {
      for (int k = 1; k <= 10; ++k) {
        const uint32_t n = 1u << k;
        std::vector<int> bins(n, 0);
        for (uint32_t i = 0; i < n; ++i) {
          sample_stream s(99, point, i);
          for (int d = 0; d < dim; ++d) s.get1d();
          const double u = s.get1d();
          ASSERT_GE(u, 0.0);
          ASSERT_LT(u, 1.0);
          ++bins[size_t(u * n)];
        }
        for (uint32_t b = 0; b < n; ++b)
          ASSERT_EQ(bins[b], 1) << "point " << point << " dim " << dim << " prefix " << n;
      }
    }
  }
}

TEST(sampler, two_d_prefixes_are_zero_nets) {
  // Every prefix of 2^k points of a 2-D pair is a (0, k, 2)-net: each elementary box of
  // 2^a x 2^b cells with a + b = k holds exactly one point.
  for (int pair = 0; pair < 3; ++pair) {
    for (int k = 2; k <= 9; ++k) {
      const uint32_t n = 1u << k;
      std::vector<std::array<double, 2>> pts;
      for (uint32_t i = 0; i < n; ++i) {
        sample_stream s(5, 42, i);
        for (int d = 0; d < pair; ++d) s.get2d();
        pts.push_back(s.get2d());
      }
      for (int a = 0; a <= k; ++a) {
        const uint32_t nu = 1u << a, nv = 1u << (k - a);
        std::vector<int> bins(size_t(nu) * nv, 0);
        for (const auto& p : pts) ++bins[size_t(p[0] * nu) * nv + size_t(p[1] * nv)];
        for (int c : bins) ASSERT_EQ(c, 1) << "pair " << pair << " prefix " << n << " shape " << nu << "x" << nv;
      }
    }
  }
}

TEST(sampler, four_d_blocks_are_stratified_in_every_dimension_and_jointly_uniform) {
  // Each coordinate of a 4-D block is a stratified sequence; the block is jointly uniform
  // (chi-square over a 4^4 grid of 4096 points).
  for (int k = 1; k <= 10; ++k) {
    const uint32_t n = 1u << k;
    std::vector<std::array<int, 4>> bins(n, {0, 0, 0, 0});
    for (uint32_t i = 0; i < n; ++i) {
      sample_stream s(9, 31, i);
      const auto p = s.get4d();
      for (int d = 0; d < 4; ++d) ++bins[size_t(p[size_t(d)] * n)][size_t(d)];
    }
    for (uint32_t b = 0; b < n; ++b)
      for (int d = 0; d < 4; ++d) ASSERT_EQ(bins[b][size_t(d)], 1) << "dim " << d << " prefix " << n;
  }
  std::vector<uint64_t> counts(256, 0);
  for (uint32_t i = 0; i < 4096; ++i) {
    sample_stream s(9, 32, i);
    const auto p = s.get4d();
    size_t cell = 0;
    for (int d = 0; d < 4; ++d) cell = cell * 4 + size_t(p[size_t(d)] * 4);
    ++counts[cell];
  }
  const test::chi_square_result r = test::chi_square(counts, std::vector<double>(256, 16.0));
  EXPECT_GT(r.p, test::false_alarm) << r.summary;
  // Sobol's 4-D nets are far more even than random points: the chi-square is well below its
  // 255 degrees of freedom.
  EXPECT_LT(r.chi2, 255.0) << r.summary;
}

TEST(sampler, padded_dimensions_are_independent) {
  // Dimensions 0 and 1 (two 1-D draws) of the same point over 4096 samples: each is
  // stratified, and padding pairs them at random, so the joint histogram is uniform.
  test::grid_histogram h(16, 16);
  for (uint32_t i = 0; i < 4096; ++i) {
    sample_stream s(3, 77, i);
    const double a = s.get1d(), b = s.get1d();
    h.add(a, b);
  }
  const test::chi_square_result r = h.uniform_test();
  EXPECT_GT(r.p, test::false_alarm) << r.summary;
  // Not the identity pairing either (that would put every sample on the diagonal).
  uint64_t diagonal = 0;
  for (int k = 0; k < 16; ++k) diagonal += h.counts[size_t(k) * 16 + k];
  EXPECT_LT(diagonal, 4096u / 4);
}

TEST(sampler, fresnel_coin_of_a_power_of_two_sample_count_is_exact_to_one_sample) {
  // The use that matters: the fraction of N stratified samples below p is within 1/N of p.
  for (double p : {0.0402, 0.5, 0.9598}) {
    for (uint64_t point = 0; point < 64; ++point) {
      int below = 0;
      const int n = 256;
      for (int i = 0; i < n; ++i) {
        sample_stream s(11, point, uint64_t(i));
        below += s.get1d() < p;
      }
      EXPECT_LE(std::abs(below - p * n), 1.0) << "p " << p << " point " << point;
    }
  }
}

TEST(sampler, streams_depend_only_on_seed_point_and_index) {
  sample_stream a(1, 2, 3), b(1, 2, 3), c(1, 2, 4), d(2, 2, 3);
  for (int k = 0; k < 40; ++k) {  // past the stratified dimensions too
    const double x = a.get1d();
    EXPECT_EQ(x, b.get1d());
    EXPECT_NE(x, c.get1d());
    EXPECT_NE(x, d.get1d());
  }
}

TEST(sampler, dimensions_past_the_stratified_ones_are_uniform) {
  test::grid_histogram h(32, 1);
  for (uint32_t i = 0; i < 20000; ++i) {
    sample_stream s(8, i, 0);
    for (int d = 0; d < sample_stream::stratified_dims; ++d) s.get1d();
    h.add(s.get1d(), 0.5);
  }
  EXPECT_GT(h.uniform_test().p, test::false_alarm);
}

}  // namespace
}  // namespace lg
