// Fresnel reflectance against closed forms, and the dielectric/mirror materials' sampling
// against the reflectances they should realise.
#include <gtest/gtest.h>

#include <tuple>

#include "core/fresnel.h"
#include "core/material.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

constexpr double pmma = 1.49;

TEST(fresnel, normal_incidence_is_squared_index_contrast) {
  for (double n : {1.0, 1.33, 1.49, 1.586, 2.42}) {
    const double expected = std::pow((n - 1.0) / (n + 1.0), 2);
    double cos_t = -1.0;
    EXPECT_NEAR(fresnel_dielectric(1.0, 1.0, n, &cos_t), expected, 1e-15) << n;
    EXPECT_NEAR(cos_t, 1.0, 1e-15);
    EXPECT_NEAR(fresnel_dielectric(1.0, n, 1.0, &cos_t), expected, 1e-15) << n;
    EXPECT_NEAR(cos_t, 1.0, 1e-15);
  }
  EXPECT_NEAR(fresnel_dielectric(1.0, 1.0, pmma), 0.0387252, 1e-7);  // (0.49 / 2.49)^2
}

TEST(fresnel, matches_classical_sine_tangent_forms) {
  // rs = -sin(i - t) / sin(i + t), rp = tan(i - t) / tan(i + t): independent of the code's
  // cosine forms. Skip i = 0 (0/0) and Brewster (tan(i + t) infinite).
  for (int k = 1; k < 90; ++k) {
    const double i = deg_to_rad(k), t = std::asin(std::sin(i) / pmma);
    const double rs = -std::sin(i - t) / std::sin(i + t);
    const double rp = std::abs(i + t - pi / 2) < 1e-9 ? 0.0 : std::tan(i - t) / std::tan(i + t);
    EXPECT_NEAR(fresnel_dielectric(std::cos(i), 1.0, pmma), 0.5 * (rs * rs + rp * rp), 1e-13) << k;
  }
  // At Brewster's angle the p component vanishes.
  const double ib = std::atan(pmma), tb = pi / 2 - ib;
  const double rs = std::sin(ib - tb);
  EXPECT_NEAR(fresnel_dielectric(std::cos(ib), 1.0, pmma), 0.5 * rs * rs, 1e-13);
}

TEST(fresnel, reciprocal_between_snell_related_angles_and_cos_t_obeys_snell) {
  for (double n : {1.33, pmma, 2.42})
    // Up to 89.9 deg: at exactly 90 deg the inside ray sits at the critical angle, where
    // 1 - R ~ sqrt(delta) turns round-off in cos_t into 1e-7 differences.
    for (int k = 0; k < 900; ++k) {
      const double i = deg_to_rad(0.1 * k);  // outside, 0..89.9 deg
      const double sin_t = std::sin(i) / n, cos_t_expected = std::sqrt(1.0 - sin_t * sin_t);
      double cos_t = 0.0, cos_back = 0.0;
      const double r_in = fresnel_dielectric(std::cos(i), 1.0, n, &cos_t);
      const double r_out = fresnel_dielectric(cos_t_expected, n, 1.0, &cos_back);
      EXPECT_NEAR(cos_t, cos_t_expected, 1e-13) << "n=" << n << " i=" << 0.1 * k;
      EXPECT_NEAR(cos_back, std::cos(i), 1e-7) << "n=" << n << " i=" << 0.1 * k;  // sqrt near 90
      EXPECT_NEAR(r_in, r_out, 1e-9) << "n=" << n << " i=" << 0.1 * k;
      EXPECT_GE(r_in, 0.0);
      EXPECT_LE(r_in, 1.0);
    }
}

TEST(fresnel, total_internal_reflection_above_critical_angle) {
  for (double n : {1.33, pmma, 2.42}) {
    const double critical = std::asin(1.0 / n);
    for (int k = 1; k <= 1000; ++k) {
      const double i = critical + (pi / 2 - critical) * k / 1000.0;
      double cos_t = -1.0;
      EXPECT_EQ(fresnel_dielectric(std::cos(i), n, 1.0, &cos_t), 1.0) << n << " " << i;
      EXPECT_EQ(cos_t, 0.0);
    }
  }
}

TEST(fresnel, continuous_at_the_critical_angle) {
  // Just below the critical angle, cos_t ~ sqrt(2 n cos(theta_c) delta), which gives
  // 1 - R ~ C sqrt(delta) with C = 2 sqrt(2 n cos theta_c) (1 + n^2) / (n cos theta_c):
  // R tends to 1 continuously. The relative correction to the leading term is O(sqrt(delta)).
  const double critical = std::asin(1.0 / pmma), cos_c = std::cos(critical);
  const double c = 2.0 * std::sqrt(2.0 * pmma * cos_c) * (1.0 + pmma * pmma) / (pmma * cos_c);
  for (double delta : {1e-6, 1e-8, 1e-10}) {
    const double r = fresnel_dielectric(std::cos(critical - delta), pmma, 1.0);
    EXPECT_NEAR((1.0 - r) / (c * std::sqrt(delta)), 1.0, 1e-2) << delta;
  }
  // Reflectance rises monotonically towards grazing (outside) and towards the critical angle
  // (inside).
  for (auto [n1, n2, end] : {std::tuple{1.0, pmma, pi / 2}, std::tuple{pmma, 1.0, critical}}) {
    double last = 0.0;
    for (int k = 0; k <= 1000; ++k) {
      const double r = fresnel_dielectric(std::cos(end * k / 1000.0), n1, n2);
      EXPECT_GE(r, last) << n1 << "->" << n2 << " step " << k;
      last = r;
    }
  }
}

TEST(fresnel, finite_at_grazing_and_out_of_range_cosines) {
  for (double cos_i : {0.0, -0.0, -1e-17, 1e-300, 1e-12, 1.0 + 1e-15, 1.0 + 1e-9, 1.0 + 1e-6})
    for (auto [n1, n2] : {std::pair{1.0, pmma}, std::pair{pmma, 1.0}, std::pair{pmma, pmma}}) {
      double cos_t = -1.0;
      const double r = fresnel_dielectric(cos_i, n1, n2, &cos_t);
      EXPECT_TRUE(std::isfinite(r) && std::isfinite(cos_t)) << cos_i << " " << n1 << " " << n2;
      EXPECT_GE(r, 0.0);
      EXPECT_LE(r, 1.0);
      EXPECT_GE(cos_t, 0.0);
      EXPECT_LE(cos_t, 1.0);
    }
  // Grazing incidence reflects everything; cos_i > 1 is round-off of normal incidence.
  EXPECT_EQ(fresnel_dielectric(0.0, 1.0, pmma), 1.0);
  EXPECT_NEAR(fresnel_dielectric(1.0 + 1e-9, 1.0, pmma), fresnel_dielectric(1.0, 1.0, pmma), 1e-15);
  // Index matched: nothing is reflected except at exactly grazing incidence.
  EXPECT_NEAR(fresnel_dielectric(0.3, pmma, pmma), 0.0, 1e-30);
}

// The dielectric material: reflected fraction equals R within binomial error; reflected and
// refracted directions obey the law of reflection and Snell's law.
TEST(dielectric_material, samples_fresnel_reflection_and_snell_refraction) {
  const auto mat = make_dielectric(pmma, 0.0);
  constexpr int trials = 200'000;
  struct incidence {
    double n1, n2, deg;
  };
  const std::vector<incidence> cases = {{1.0, pmma, 0.0},  {1.0, pmma, 45.0}, {1.0, pmma, 80.0},
                                        {1.0, pmma, 89.0}, {pmma, 1.0, 0.0},  {pmma, 1.0, 30.0},
                                        {pmma, 1.0, 41.0}, {pmma, 1.0, 43.0}};
  const double z = test::z_bound(int(cases.size()));
  pcg32 rng(test::test_seed(), 0);
  const vec3 n = vec3(0.3, -0.2, 1.0).normalized();  // surface normal on the arriving side
  const frame f(n);
  for (const auto& c : cases) {
    const double i = deg_to_rad(c.deg);
    const vec3 dir = f.to_world(vec3(std::sin(i), 0.0, -std::cos(i)));  // arrives against n
    const interaction it{dir, n, c.n1, c.n2};
    const double r = fresnel_dielectric(std::cos(i), c.n1, c.n2);
    int reflected = 0;
    for (int k = 0; k < trials; ++k) {
      const scatter_result s = mat->sample(it, rng);
      ASSERT_TRUE(s.specular);
      ASSERT_NEAR(s.dir.norm(), 1.0, 1e-12);
      if (s.kind == scatter_kind::reflected) {
        ++reflected;
        ASSERT_LT((s.dir - reflect(dir, n)).norm(), 1e-12);
      } else {
        ASSERT_EQ(s.kind, scatter_kind::transmitted);
        const vec3 local = f.to_local(s.dir);
        ASSERT_LT(local.z(), 0.0);                                 // continues beyond the surface
        ASSERT_NEAR(local.y(), 0.0, 1e-12);                        // in the plane of incidence
        ASSERT_NEAR(c.n2 * local.x(), c.n1 * std::sin(i), 1e-12);  // Snell, with sign
      }
    }
    const double frac = double(reflected) / trials;
    const double sigma = test::binomial_sigma(r, trials);
    if (r >= 1.0)
      EXPECT_EQ(reflected, trials) << c.deg;
    else
      EXPECT_LE(std::abs(frac - r), z * sigma)
          << c.n1 << "->" << c.n2 << " at " << c.deg << " deg: R = " << r << ", sampled " << frac;
  }
}

TEST(surface_materials, mirror_and_lambertian_reflect_their_reflectance) {
  constexpr int trials = 400'000;
  const vec3 n = vec3::UnitZ(), dir = vec3(0.6, 0.0, -0.8);
  const interaction it{dir, n, 1.0, 1.0};
  const double z = test::z_bound(6);  // two fractions for each of three materials
  pcg32 rng(test::test_seed(), 0);

  const auto check = [&](const material& m, double reflectance, double diffuse_fraction) {
    int reflected = 0, diffuse = 0;
    // The diffuse lobe is cos / pi: uniform in (cos^2 theta, azimuth).
    test::grid_histogram lobe(16, 16);
    for (int k = 0; k < trials; ++k) {
      const scatter_result s = m.sample(it, rng);
      ASSERT_NE(s.kind, scatter_kind::transmitted);
      if (s.kind != scatter_kind::reflected) continue;
      ++reflected;
      ASSERT_GT(s.dir.dot(n), 0.0);
      if (!s.specular) {
        ++diffuse;
        lobe.add(s.dir.dot(n) * s.dir.dot(n), test::azimuth_fraction(s.dir, n));
      } else {
        ASSERT_LT((s.dir - vec3(0.6, 0.0, 0.8)).norm(), 1e-12);
      }
    }
    EXPECT_LE(std::abs(double(reflected) / trials - reflectance),
              z * test::binomial_sigma(reflectance, trials))
        << m.to_string();
    const double p_diffuse = reflectance * diffuse_fraction;
    EXPECT_LE(std::abs(double(diffuse) / trials - p_diffuse),
              z * std::max(test::binomial_sigma(p_diffuse, trials), 1.0 / trials))
        << m.to_string();
    if (diffuse > 0) {
      const auto r = lobe.uniform_test();
      EXPECT_GT(r.p, test::false_alarm / 2.0) << m.to_string() << " diffuse lobe: " << r.summary;
    }
  };
  check(*make_mirror(0.9, 0.0), 0.9, 0.0);
  check(*make_mirror(0.8, 0.25), 0.8, 0.25);
  check(*make_lambertian(0.7), 0.7, 1.0);
  // Absorbers absorb everything.
  EXPECT_EQ(make_absorber()->sample(it, rng).kind, scatter_kind::absorbed);
}

}  // namespace
}  // namespace lg
