// Entrance ports: photons leaving the scene back out through a guide's entrance are booked as
// "returned", the rest of the escapes as "escaped"; the ledger still closes.
#include <gtest/gtest.h>

#include "core/photon_tracer.h"
#include "core/scene.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

TEST(entrance_port, crossing_test_follows_the_aperture) {
  entrance_port disc{"d", vec3(0, 0, 2), vec3::UnitZ(), vec3::UnitY(), 3.0, 3.0, true};
  EXPECT_TRUE(disc.crossed_outward(vec3(0, 0, 5), vec3(0, 0, -1)));
  EXPECT_TRUE(disc.crossed_outward(vec3(2.9, 0, 3), vec3(0, 0, -1)));
  EXPECT_FALSE(disc.crossed_outward(vec3(3.1, 0, 3), vec3(0, 0, -1)));  // outside the rim
  EXPECT_FALSE(disc.crossed_outward(vec3(0, 0, 5), vec3(0, 0, 1)));     // heading inwards
  EXPECT_FALSE(disc.crossed_outward(vec3(0, 0, 1), vec3(0, 0, -1)));    // already past it
  EXPECT_TRUE(disc.crossed_outward(vec3(0, 0, 2.0 - 1e-4), vec3(0, 0, -1)));  // just offset
  entrance_port rect{"r", vec3::Zero(), vec3::UnitZ(), vec3::UnitY(), 4.0, 1.0, false};
  EXPECT_TRUE(rect.crossed_outward(vec3(3.9, 0.9, 1), vec3(0, 0, -1)));
  EXPECT_FALSE(rect.crossed_outward(vec3(0.0, 1.1, 1), vec3(0, 0, -1)));  // beyond half height
  EXPECT_FALSE(rect.crossed_outward(vec3(4.1, 0.0, 1), vec3(0, 0, -1)));  // beyond half width
}

TEST(entrance_port, returned_fraction_is_the_solid_angle_of_the_port) {
  // An isotropic point 5 mm in front of a round port of radius 5 mm: the port subtends
  // 2 pi (1 - cos 45 deg) of the sphere; every other photon escapes elsewhere.
  constexpr uint64_t photons = 400'000;
  scene s;
  s.add_entrance({"port", vec3(0, 0, -5), vec3::UnitZ(), vec3::UnitY(), 5.0, 5.0, true});
  s.add_source(make_point_source(10.0, vec3::Zero()));
  s.commit();
  trace_settings st;
  st.photons = photons;
  st.seed = test::test_seed();
  st.threads = 2;
  const trace_result r = trace_photons(s, st);
  ASSERT_TRUE(r.ledger.closes());
  EXPECT_EQ(r.ledger.returned + r.ledger.escaped, photons);
  const double p = 0.5 * (1.0 - 1.0 / std::sqrt(2.0));
  const double frac = double(r.ledger.returned) / photons;
  EXPECT_LE(std::abs(frac - p), test::z_bound() * test::binomial_sigma(p, photons))
      << "returned " << frac << ", expected " << p;
}

}  // namespace
}  // namespace lg
