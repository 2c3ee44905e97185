// The projected solid angle of a luminance cone (core/cone_etendue.h): closed forms where the
// cone lies on one side of the horizon, and a Monte Carlo estimate with its own error where the
// horizon cuts it.
#include <gtest/gtest.h>

#include <cmath>

#include "core/cone_etendue.h"
#include "core/rng.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

TEST(cone_etendue, closed_forms) {
  const vec3 n(0, 0, 1);
  for (double a : {0.01, 0.3, 1.0, pi / 2}) EXPECT_NEAR(cone_projected_solid_angle(n, n, a), pi * std::pow(std::sin(a), 2), 1e-13);
  // Tilted but above the horizon: pi sin^2(a) cos(tilt); below it: nothing, or the same with
  // both sides counted.
  const vec3 v = vec3(std::sin(0.5), 0, std::cos(0.5));
  EXPECT_NEAR(cone_projected_solid_angle(n, v, 0.4), pi * std::pow(std::sin(0.4), 2) * std::cos(0.5), 1e-13);
  EXPECT_EQ(cone_projected_solid_angle(n, -v, 0.4), 0.0);
  EXPECT_NEAR(cone_projected_solid_angle(n, -v, 0.4, true), pi * std::pow(std::sin(0.4), 2) * std::cos(0.5), 1e-13);
  // A hemisphere about a direction in the horizon sees half of the |cos| sphere integral (pi
  // of 2 pi) with both sides, and half of that with one.
  EXPECT_NEAR(cone_projected_solid_angle(n, vec3(1, 0, 0), pi / 2, true), pi, 1e-9);
  EXPECT_NEAR(cone_projected_solid_angle(n, vec3(1, 0, 0), pi / 2), pi / 2, 1e-9);
}

TEST(cone_etendue, cut_by_the_horizon_matches_monte_carlo) {
  pcg32 rng(7, 3);
  const vec3 n(0, 0, 1);
  const double cases[][3] = {{1.0, 0.0, 0.05}, {0.7, 0.2, -0.1}, {0.3, 0.0, 0.2}, {1.0, 0.0, 0.0}};
  int k = 0;
  for (const auto& c : cases)
    for (double alpha : {0.3, 1.0, 1.5})
      for (bool both : {false, true}) {
        const vec3 v = vec3(c[0], c[1], c[2]).normalized();
        const double exact = cone_projected_solid_angle(n, v, alpha, both);
        const frame f(v);
        const int N = 400000;
        double s = 0, s2 = 0;
        const double ca = std::cos(alpha), omega = 2 * pi * (1 - ca);
        for (int i = 0; i < N; ++i) {
          const double ct = 1 - rng.uniform() * (1 - ca), st = std::sqrt(1 - ct * ct), ph = 2 * pi * rng.uniform();
          const double x = n.dot(f.to_world(vec3(st * std::cos(ph), st * std::sin(ph), ct)));
          const double y = (both ? std::abs(x) : std::max(0.0, x)) * omega;
          s += y;
          s2 += y * y;
        }
        const double mean = s / N, se = std::sqrt(std::max(0.0, s2 / N - mean * mean) / N);
        EXPECT_LE(std::abs(mean - exact), test::z_bound(24) * se + 1e-12)
            << "case " << k << " alpha " << alpha << " both " << both << ": " << exact << " vs " << mean << " +- " << se;
        ++k;
      }
}

}  // namespace
}  // namespace lg
