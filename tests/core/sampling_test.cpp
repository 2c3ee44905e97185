// Warping functions against their analytic densities. Each test bins samples on a grid in
// coordinates where the target density is uniform, so expected counts are exact:
//   cosine hemisphere: (cos^2 theta, phi)   [P(cos theta < c) = c^2]
//   uniform sphere:    ((z + 1) / 2, phi)
//   uniform cone:      ((1 - z) / (1 - cos theta_max), phi)
//   uniform disc:      (r^2, phi)
#include <gtest/gtest.h>

#include "core/rng.h"
#include "core/sampling.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

using test::false_alarm;

constexpr int samples = 1'000'000;
constexpr int grid = 32;  // 1024 bins, about 1000 samples each

TEST(sampling, cosine_hemisphere_matches_cos_over_pi) {
  pcg32 rng(test::test_seed(), 0);
  test::grid_histogram h(grid, grid);
  for (int i = 0; i < samples; ++i) {
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const vec3 w = sample_cosine_hemisphere(u1, u2);
    ASSERT_NEAR(w.norm(), 1.0, 1e-12);
    ASSERT_GE(w.z(), 0.0);
    h.add(w.z() * w.z(), test::azimuth_fraction(w, vec3::UnitZ()));
  }
  const auto r = h.uniform_test();
  EXPECT_GT(r.p, false_alarm) << r.summary;
}

TEST(sampling, uniform_sphere_is_uniform) {
  pcg32 rng(test::test_seed(), 0);
  test::grid_histogram h(grid, grid);
  for (int i = 0; i < samples; ++i) {
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const vec3 w = sample_uniform_sphere(u1, u2);
    ASSERT_NEAR(w.norm(), 1.0, 1e-12);
    h.add(0.5 * (w.z() + 1.0), test::azimuth_fraction(w, vec3::UnitZ()));
  }
  const auto r = h.uniform_test();
  EXPECT_GT(r.p, false_alarm) << r.summary;
}

class uniform_cone : public ::testing::TestWithParam<double> {};

TEST_P(uniform_cone, is_uniform_in_solid_angle) {
  const double cos_max = std::cos(deg_to_rad(GetParam()));
  pcg32 rng(test::test_seed(), 0);
  test::grid_histogram h(grid, grid);
  for (int i = 0; i < samples; ++i) {
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const vec3 w = sample_uniform_cone(u1, u2, cos_max);
    ASSERT_NEAR(w.norm(), 1.0, 1e-12);
    // The fraction of the cone's solid angle closer to the axis than w is uniform.
    h.add((1.0 - w.z()) / (1.0 - cos_max), test::azimuth_fraction(w, vec3::UnitZ()));
  }
  const auto r = h.uniform_test();
  EXPECT_GT(r.p, false_alarm) << r.summary;
}

// Narrow (collimated-source divergence), medium, wider than a hemisphere.
INSTANTIATE_TEST_SUITE_P(half_angles_deg, uniform_cone, ::testing::Values(0.5, 10.0, 60.0, 135.0));

TEST(sampling, uniform_disc_is_uniform_in_area) {
  pcg32 rng(test::test_seed(), 0);
  test::grid_histogram h(grid, grid);
  for (int i = 0; i < samples; ++i) {
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const Eigen::Vector2d p = sample_uniform_disc(u1, u2);
    h.add(p.squaredNorm(), test::azimuth_fraction(vec3(p.x(), p.y(), 0.0), vec3::UnitZ()));
  }
  const auto r = h.uniform_test();  // points outside the unit disc land outside [0,1] and fail
  EXPECT_GT(r.p, false_alarm) << r.summary;
}

TEST(sampling, corners_of_the_unit_square_are_finite) {
  // The concentric map divides by a or b; the corners and centre must not produce NaN.
  const double just_below_one = std::nextafter(1.0, 0.0);
  const double us[] = {0.0, 0.5, just_below_one, 1.0};
  for (double u1 : us)
    for (double u2 : us) {
      EXPECT_TRUE(sample_uniform_disc(u1, u2).allFinite()) << u1 << ", " << u2;
      EXPECT_TRUE(sample_cosine_hemisphere(u1, u2).allFinite()) << u1 << ", " << u2;
      EXPECT_NEAR(sample_cosine_hemisphere(u1, u2).norm(), 1.0, 1e-12) << u1 << ", " << u2;
      EXPECT_TRUE(sample_uniform_sphere(u1, u2).allFinite()) << u1 << ", " << u2;
      EXPECT_TRUE(sample_uniform_cone(u1, u2, 1.0).allFinite()) << u1 << ", " << u2;
    }
  EXPECT_EQ(sample_uniform_disc(0.5, 0.5), Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(sample_uniform_cone(0.3, 0.7, 1.0), vec3(0.0, 0.0, 1.0));
}

TEST(sampling, pcg32_uniform_is_uniform_and_streams_differ) {
  pcg32 a(test::test_seed(), 0), b(test::test_seed(), 1);
  test::grid_histogram h(grid, grid);
  int equal = 0;
  for (int i = 0; i < samples; ++i) {
    const double x = a.uniform(), y = a.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    h.add(x, y);  // pairs: also tests serial correlation
    if (b.uniform() == x) ++equal;
  }
  const auto r = h.uniform_test();
  EXPECT_GT(r.p, false_alarm) << r.summary;
  EXPECT_EQ(equal, 0);
}

}  // namespace
}  // namespace lg
