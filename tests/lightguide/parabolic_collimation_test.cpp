// Parabolic reflector: light from its focus leaves parallel to the axis, to within twice the
// largest angle between the true surface normals across any facet (the flat facet's normal lies
// between them); the flux into a far detector is the reflector's share of the sphere times R
// plus the direct light in the detector's solid angle.
#include <gtest/gtest.h>

#include <cmath>

#include "core/photon_tracer.h"
#include "lightguide/generators.h"
#include "tests/lightguide/mc_stats.h"

namespace lg {
namespace {

parabolic_settings reflector() {
  parabolic_settings s;
  s.focal_length = 5;
  s.aperture_radius = 40;
  s.segments = 256;
  s.rings = 128;
  return s;
}

vec3 true_normal(const vec3& p, double f) {
  return vec3(-p.x() / (2 * f), -p.y() / (2 * f), 1.0).normalized();
}

TEST(parabolic_collimation, rays_from_the_focus_leave_parallel_to_the_axis) {
  const parabolic_settings s = reflector();
  const triangle_mesh m = make_parabolic_reflector(s);
  // The bound: twice the largest normal spread over a facet's corners.
  double spread = 0.0;
  for (const auto& t : m.triangles)
    for (int a = 0; a < 3; ++a) {
      const vec3 na = true_normal(m.positions[t[a]], s.focal_length),
                 nb = true_normal(m.positions[t[(a + 1) % 3]], s.focal_length);
      spread = std::max(spread, std::acos(std::min(1.0, na.dot(nb))));
    }
  scene sc;
  const int silver = sc.add_material("silver", make_mirror(1.0, 0.0));
  sc.add_object({"reflector", m, {silver}, -1});
  sc.commit();
  pcg32 rng(test::test_seed(), 0);
  double worst = 0.0, sum2 = 0.0;
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    // Directions towards the reflector: psi in [0, psi_rim) from -z, uniform on the sphere.
    const double cos_psi =
        1.0 -
        rng.uniform() * (1.0 - std::cos(2.0 * std::atan(s.aperture_radius / (2 * s.focal_length))));
    const double phi = 2 * pi * rng.uniform(), sin_psi = std::sqrt(1 - cos_psi * cos_psi);
    const vec3 d(sin_psi * std::cos(phi), sin_psi * std::sin(phi), -cos_psi);
    ray_hit h;
    if (!sc.intersect(vec3::Zero(), d, h)) continue;  // through the rim polygon's slivers
    const vec3 out = reflect(d, h.ng).normalized();
    const double angle = std::acos(std::min(1.0, out.z()));
    worst = std::max(worst, angle);
    sum2 += angle * angle;
    ++hits;
  }
  std::printf("  %d rays: worst %.3f deg, rms %.3f deg off the axis; bound 2 x %.3f deg\n", hits,
              rad_to_deg(worst), rad_to_deg(std::sqrt(sum2 / hits)), rad_to_deg(spread));
  EXPECT_GT(hits, 19990);
  EXPECT_LE(worst, 2.0 * spread);
}

TEST(parabolic_collimation, flux_into_a_far_detector) {
  const parabolic_settings s = reflector();
  const double R = 0.9, Z = 300, a = 60;  // detector plane, half-size
  scene sc;
  const int silver = sc.add_material("silver", make_mirror(R, 0.0));
  sc.add_object({"reflector", make_parabolic_reflector(s), {silver}, -1});
  irradiance_detector d;
  d.id = "far";
  d.center = vec3(0, 0, Z);
  d.normal = -vec3::UnitZ();
  d.width = d.height = 2 * a;
  sc.add_detector(d);
  sc.add_source(make_point_source(1.0, vec3::Zero()));
  sc.commit();
  trace_settings t;
  t.photons = 200000;
  t.seed = test::test_seed();
  const trace_result r = trace_photons(sc, t);
  // Reflector share of the sphere seen from the focus, and the square's solid angle.
  const double psi_rim = 2.0 * std::atan(s.aperture_radius / (2 * s.focal_length));
  const double reflected = 0.5 * (1.0 - std::cos(psi_rim));
  const double direct = 4.0 * std::asin(a * a / (a * a + Z * Z)) / (4.0 * pi);
  // The direct cone to the square (15.8 deg) passes inside the rim (28.1 deg from the axis) and
  // the reflected beam, at most 2 x the facet spread wide, lands inside the square.
  ASSERT_LT(std::atan(a * std::sqrt(2.0) / Z), std::atan2(s.aperture_radius, s.rim_height()));
  const double expected = R * reflected + direct;
  const double measured = double(r.detectors[0].total()) / double(r.ledger.emitted);
  const double sigma = test::binomial_sigma(expected, double(r.ledger.emitted));
  std::printf("  far detector: %.5f, expected %.5f (reflected %.4f x R, direct %.4f), %.1f sigma\n",
              measured, expected, reflected, direct, (measured - expected) / sigma);
  EXPECT_NEAR(measured, expected, test::z_bound() * sigma);
  EXPECT_TRUE(r.ledger.closes());
}

}  // namespace
}  // namespace lg
