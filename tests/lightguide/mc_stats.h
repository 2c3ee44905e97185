// Monte Carlo tolerances for the generator physics tests: every bound comes from a false-alarm
// probability (Bonferroni over a test's comparisons), never from a hand-picked margin, and every
// seed from the test's name (rerun with other numbers via LIGHTGUIDE_TEST_SEED).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/rng.h"

namespace lg::test {

// Probability that one test function fails by chance (about 4.4 sigma for one comparison).
inline constexpr double family_false_alarm = 1e-5;

// z with P(|Z| > z) = alpha, by bisection on erfc.
inline double two_sided_z(double alpha) {
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Two-sided bound for `comparisons` simultaneous z-tests.
inline double z_bound(int comparisons = 1) {
  return two_sided_z(family_false_alarm / comparisons);
}
// One-sided bound (for inequalities such as "leaks less than x").
inline double z_bound_one_sided(int comparisons = 1) {
  return two_sided_z(2.0 * family_false_alarm / comparisons);
}

inline double binomial_sigma(double p, double n) {
  return std::sqrt(std::max(p * (1.0 - p), 0.0) / n);
}

// A seed derived from the running test's full name.
inline uint64_t test_seed() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  if (const char* extra = std::getenv("LIGHTGUIDE_TEST_SEED"))
    h = hash_combine(h, std::strtoull(extra, nullptr, 10));
  return h;
}

}  // namespace lg::test
