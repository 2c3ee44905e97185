// End-to-end photon transport through scene + trace_photons against closed-form physics.
// Every expected value is analytic (or a 1-D quadrature of an analytic integrand); every
// tolerance is a binomial standard error times a Bonferroni z bound (tests/core/stats.h).
#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>

#include "core/fresnel.h"
#include "core/photon_tracer.h"
#include "core/scene.h"
#include "core/shapes.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

constexpr double pmma = 1.49;

trace_settings settings_for(uint64_t photons) {
  trace_settings st;
  st.photons = photons;
  st.seed = test::test_seed();
  st.threads = 2;
  return st;
}

std::string describe(const photon_ledger& l) {
  return "emitted " + std::to_string(l.emitted) + ", detected " + std::to_string(l.detected) +
         ", absorbed " + std::to_string(l.absorbed()) + " (detector backs " +
         std::to_string(l.absorbed_detector_back) + "), escaped " + std::to_string(l.escaped) +
         ", terminated " + std::to_string(l.terminated);
}

// Checks shared by every run: the ledger closes exactly and agrees with the tallies.
void expect_consistent(const trace_result& r, uint64_t photons) {
  EXPECT_TRUE(r.ledger.closes()) << describe(r.ledger);
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.ledger.emitted, photons);
  uint64_t batch_sum = 0;
  for (uint64_t b : r.batch_photons) batch_sum += b;
  EXPECT_EQ(batch_sum, photons);
}

// Expects |observed/n - p| within z sigma of a binomial fraction.
void expect_fraction(uint64_t observed, uint64_t n, double p, double z, const std::string& what) {
  const double frac = double(observed) / double(n), sigma = test::binomial_sigma(p, n);
  EXPECT_LE(std::abs(frac - p), z * sigma)
      << what << ": measured " << frac << ", expected " << p << ", sigma " << sigma << " ("
      << (frac - p) / sigma << " sigma, bound " << z << ")";
  ::testing::Test::RecordProperty(what, std::to_string(frac) + " expected " + std::to_string(p) +
                                            " +- " + std::to_string(sigma));
}

// --- (a) Point source above a plane ------------------------------------------------------------

// Solid angle of the rectangle [x1,x2] x [y1,y2] in a plane at distance h, coordinates relative
// to the foot of the perpendicular from the point. Integrating E = I h / (h^2 + rho^2)^(3/2)
// over the rectangle gives exactly I times this.
double rect_solid_angle(double h, double x1, double x2, double y1, double y2) {
  const auto f = [h](double x, double y) {
    return std::atan2(x * y, h * std::sqrt(x * x + y * y + h * h));
  };
  return f(x2, y2) - f(x1, y2) - f(x2, y1) + f(x1, y1);
}

// Fraction of an isotropic point source's photons reaching each cell of a plane detector.
std::vector<double> cell_fractions(const irradiance_detector& d, const vec3& src) {
  // Detector frame: normal +/-z, right +x, up +y (checked by the caller's setup).
  const double h = std::abs(src.z() - d.center.z());
  std::vector<double> p(d.cell_count());
  for (int iy = 0; iy < d.ny; ++iy)
    for (int ix = 0; ix < d.nx; ++ix) {
      const double cx = d.center.x() + d.cell_x(ix) - src.x();
      const double cy = d.center.y() + d.cell_y(iy) - src.y();
      const double hw = 0.5 * d.width / d.nx, hh = 0.5 * d.height / d.ny;
      p[size_t(iy) * d.nx + ix] =
          rect_solid_angle(h, cx - hw, cx + hw, cy - hh, cy + hh) / (4 * pi);
    }
  return p;
}

TEST(point_source, reference_solid_angle_matches_inverse_square_cosine_law) {
  // Midpoint rule over 400 x 400 sub-cells of E = I h / (h^2 + rho^2)^(3/2); its error is
  // O(dx^2 f''/24) ~ 1e-7 relative here, so 1e-5 checks the closed form, not the quadrature.
  const double h = 20.0, x1 = -3.0, x2 = 7.0, y1 = 12.0, y2 = 17.0;
  const int n = 400;
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = x1 + (i + 0.5) * (x2 - x1) / n, y = y1 + (j + 0.5) * (y2 - y1) / n;
      sum += h / std::pow(h * h + x * x + y * y, 1.5);
    }
  sum *= (x2 - x1) * (y2 - y1) / (double(n) * n);
  EXPECT_NEAR(rect_solid_angle(h, x1, x2, y1, y2) / sum, 1.0, 1e-5);
}

TEST(point_source, irradiance_on_absorbing_plane_follows_inverse_square_cosine_law) {
  constexpr uint64_t photons = 2'000'000;
  const double flux = 100.0;
  const vec3 src(3.0, -2.0, 20.0);  // off-centre, so a transposed or mirrored grid fails
  scene s;
  irradiance_detector floor;
  floor.id = "floor";
  floor.center = vec3::Zero();
  floor.normal = vec3::UnitZ();
  floor.up = vec3::UnitY();
  floor.width = 120.0;
  floor.height = 80.0;
  floor.nx = 24;
  floor.ny = 16;
  // A virtual plane halfway, which must count and pass photons through.
  irradiance_detector mid = floor;
  mid.id = "mid";
  mid.center = vec3(0.0, 0.0, 10.0);
  mid.width = mid.height = 40.0;
  mid.nx = mid.ny = 4;
  mid.absorbing = false;
  // An absorbing lid above the source facing away from it: light reaches its back only.
  irradiance_detector lid = floor;
  lid.id = "lid";
  lid.center = vec3(0.0, 0.0, 40.0);
  lid.width = lid.height = 40.0;
  lid.nx = lid.ny = 1;
  ASSERT_LT((floor.right_axis() - vec3::UnitX()).norm(), 1e-15);
  s.add_detector(floor);
  s.add_detector(mid);
  s.add_detector(lid);
  s.add_source(make_point_source(flux, src));
  s.commit();

  const trace_result r = trace_photons(s, settings_for(photons));
  expect_consistent(r, photons);
  EXPECT_DOUBLE_EQ(r.photon_flux_lm, flux / photons);

  EXPECT_EQ(r.ledger.detected, r.detectors[0].total());
  EXPECT_EQ(r.detectors[2].total(), 0u);  // the lid is hit from behind only
  EXPECT_EQ(r.ledger.absorbed(), r.ledger.absorbed_detector_back);

  // Two partitions of the photons, each with its own chi-square: (floor cells, lid back,
  // escaped) and (mid cells, not through mid). Every category also gets a z test; Bonferroni
  // over all of them and the two chi-squares.
  const auto p_floor = cell_fractions(s.detectors()[0], src);
  const auto p_mid = cell_fractions(s.detectors()[1], src);
  const double p_lid = rect_solid_angle(20.0, -23.0, 17.0, -18.0, 22.0) / (4 * pi);
  std::vector<std::vector<uint64_t>> observed(2);
  std::vector<std::vector<double>> expected_p(2);
  for (int c = 0; c < floor.cell_count(); ++c) {
    observed[0].push_back(r.detectors[0].cell_total(c));
    expected_p[0].push_back(p_floor[c]);
  }
  observed[0].push_back(r.ledger.absorbed_detector_back);
  expected_p[0].push_back(p_lid);
  observed[0].push_back(r.ledger.escaped);
  expected_p[0].push_back(1.0 - std::accumulate(p_floor.begin(), p_floor.end(), 0.0) - p_lid);
  for (int c = 0; c < mid.cell_count(); ++c) {
    observed[1].push_back(r.detectors[1].cell_total(c));
    expected_p[1].push_back(p_mid[c]);
  }
  observed[1].push_back(photons - r.detectors[1].total());
  expected_p[1].push_back(1.0 - std::accumulate(p_mid.begin(), p_mid.end(), 0.0));

  const double z = test::z_bound(int(observed[0].size() + observed[1].size()) + 2);
  double worst = 0.0;
  for (int part = 0; part < 2; ++part) {
    std::vector<double> expected;
    for (size_t k = 0; k < observed[part].size(); ++k) {
      const double p = expected_p[part][k];
      expected.push_back(p * photons);
      const double dev =
          (double(observed[part][k]) - p * photons) / std::sqrt(photons * p * (1 - p));
      worst = std::max(worst, std::abs(dev));
      EXPECT_LE(std::abs(dev), z) << "partition " << part << " category " << k << ": observed "
                                  << observed[part][k] << ", expected " << p * photons;
    }
    const auto chi = test::chi_square(observed[part], expected);
    EXPECT_GT(chi.p, test::false_alarm / (observed[0].size() + observed[1].size() + 2))
        << chi.summary;
    std::printf("[ point source ] partition %d: %s\n", part, chi.summary.c_str());
  }
  // Irradiance of the cell under the source (x in [0, 5), y in [-5, 0)) against E = I/h^2.
  const int under = 7 * floor.nx + 12;
  const double e_cell = r.detectors[0].cell_total(under) * r.photon_flux_lm / floor.cell_area_mm2(0);
  std::printf(
      "[ point source ] worst |z| = %.2f (bound %.2f); E under source %.5f lm/mm^2, "
      "cell mean %.5f, I/h^2 = %.5f\n",
      worst, z, e_cell, flux * p_floor[under] / floor.cell_area_mm2(0),
      flux / (4 * pi) / (20.0 * 20.0));
}

// --- (b) Lossless slab at normal incidence -----------------------------------------------------

TEST(dielectric_slab, transmits_one_minus_r_over_one_plus_r_at_normal_incidence) {
  constexpr uint64_t photons = 4'000'000;
  scene s;
  const int mat = s.add_material("pmma", make_dielectric(pmma, 0.0));
  s.add_object({"slab", make_box(vec3::Zero(), vec3(50.0, 50.0, 5.0)), {mat}, mat});
  irradiance_detector behind;
  behind.id = "behind";
  behind.center = vec3(0.0, 0.0, 20.0);
  behind.normal = -vec3::UnitZ();  // faces the slab
  behind.width = behind.height = 100.0;
  irradiance_detector front = behind;
  front.id = "front";
  front.center = vec3(0.0, 0.0, -20.0);
  front.normal = vec3::UnitZ();
  s.add_detector(behind);
  s.add_detector(front);
  s.add_source(make_collimated_disc(1.0, vec3(0.0, 0.0, -10.0), vec3::UnitZ(), 5.0, 0.0));
  s.commit();
  ASSERT_EQ(s.source_media(0).size, 0);

  const trace_result r = trace_photons(s, settings_for(photons));
  expect_consistent(r, photons);
  // Lossless and at normal incidence: every photon ends on one of the two detectors.
  EXPECT_EQ(r.ledger.detected, photons) << describe(r.ledger);
  const double rf = std::pow((pmma - 1.0) / (pmma + 1.0), 2);
  const double t = (1.0 - rf) / (1.0 + rf);
  expect_fraction(r.detectors[0].total(), photons, t, test::z_bound(1), "slab_transmittance");
  // Single-pass (1 - R)^2 would be 10 sigma off: the multiple reflections are really traced.
  std::printf("[ slab ] T = %.6f, expected (1-R)/(1+R) = %.6f, single pass (1-R)^2 = %.6f\n",
              double(r.detectors[0].total()) / photons, t, (1 - rf) * (1 - rf));
}

// --- (c) TIR rods: no leaks on long thin triangles ---------------------------------------------

// Fraction of the light leaving through the far end of a lossless rod for light at angle theta
// to the axis: at each end a fraction 1 - R(theta) leaves, so the far end gets
// sum_k (1 - R) R^(2k) = 1 / (1 + R). Averaged over a cone uniform in solid angle.
double far_end_fraction(double cos_min) {
  if (cos_min >= 1.0) return 1.0 / (1.0 + fresnel_dielectric(1.0, pmma, 1.0));
  const int n = 100'000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double mu = cos_min + (i + 0.5) * (1.0 - cos_min) / n;
    sum += 1.0 / (1.0 + fresnel_dielectric(mu, pmma, 1.0));
  }
  return sum / n;
}

struct rod_case {
  std::string name;
  bool cylinder;
  double tilt_deg;        // collimated beam at this angle to the axis, skewed by skew_deg...
  double divergence_deg;  // ...or a cone around the axis
  uint64_t photons;
  double skew_deg = 30.0;
  double beam_radius = 0.8;
};

class tir_rod : public ::testing::TestWithParam<rod_case> {};

TEST_P(tir_rod, all_light_reaches_the_end_detectors) {
  const rod_case& c = GetParam();
  const double length = 1000.0;
  scene s;
  const int mat = s.add_material("pmma", make_dielectric(pmma, 0.0));
  const triangle_mesh mesh =
      c.cylinder ? make_cylinder(vec3(0.0, 0.0, -0.5 * length), vec3::UnitZ(), 1.0, length, 64)
                 : make_box(vec3::Zero(), vec3(2.0, 2.0, length));
  s.add_object({"rod", mesh, std::vector<int>(mesh.roles.size(), mat), mat});
  irradiance_detector far_end;
  far_end.id = "far";
  far_end.center = vec3(0.0, 0.0, 0.5 * length + 1.0);
  far_end.normal = -vec3::UnitZ();
  far_end.width = far_end.height = 30.0;
  irradiance_detector near_end = far_end;
  near_end.id = "near";
  near_end.center = -far_end.center;
  near_end.normal = vec3::UnitZ();
  s.add_detector(far_end);
  s.add_detector(near_end);
  // Every direction is within 40 deg of the axis: below the 42.2 deg critical angle at the end
  // faces and far below 90 - 42.2 deg on the walls, so the walls must reflect everything.
  const double tilt = deg_to_rad(c.tilt_deg), skew = deg_to_rad(c.skew_deg);
  const vec3 dir(std::sin(tilt) * std::cos(skew), std::sin(tilt) * std::sin(skew), std::cos(tilt));
  s.add_source(make_collimated_disc(1.0, vec3(0.0, 0.0, -0.4 * length), dir, c.beam_radius,
                                    c.divergence_deg));
  s.commit();
  ASSERT_EQ(s.source_media(0).size, 1);

  const trace_result r = trace_photons(s, settings_for(c.photons));
  expect_consistent(r, c.photons);
  EXPECT_EQ(r.ledger.escaped, 0u) << describe(r.ledger);  // a leak through the walls
  EXPECT_EQ(r.ledger.terminated, 0u) << describe(r.ledger);
  EXPECT_EQ(r.ledger.absorbed(), 0u) << describe(r.ledger);
  EXPECT_EQ(r.ledger.detected, c.photons) << describe(r.ledger);
  const double cos_min = c.divergence_deg > 0.0 ? std::cos(deg_to_rad(c.divergence_deg)) : 1.0;
  const double p_far = c.divergence_deg > 0.0
                           ? far_end_fraction(cos_min)
                           : 1.0 / (1.0 + fresnel_dielectric(std::cos(tilt), pmma, 1.0));
  expect_fraction(r.detectors[0].total(), c.photons, p_far, test::z_bound(1), "far_end_fraction");
  std::printf("[ %s ] %.1f segments/photon, far end %.5f (expected %.5f), escaped %llu\n",
              c.name.c_str(), double(r.segments) / c.photons,
              double(r.detectors[0].total()) / c.photons, p_far,
              (unsigned long long)r.ledger.escaped);
}

INSTANTIATE_TEST_SUITE_P(
    rods, tir_rod,
    ::testing::Values(rod_case{"box_cone_40deg", false, 0.0, 40.0, 40'000},
                      rod_case{"box_grazing_1deg", false, 1.0, 0.0, 200'000},
                      // A thin beam along the diagonal from the axis: in the unfolded rod it runs
                      // through the corners, so every reflection is within 0.1 um of an edge
                      // (5 % of photons leaked before hit points were kept inside triangles).
                      rod_case{"box_corners_30deg", false, 30.0, 0.0, 20'000, 45.0, 1e-4},
                      rod_case{"cylinder64_cone_40deg", true, 0.0, 40.0, 40'000},
                      rod_case{"cylinder64_grazing_1deg", true, 1.0, 0.0, 200'000}),
    [](const auto& info) { return info.param.name; });

// --- (d) Mirror plates: exactly n bounces give R^n ---------------------------------------------

class mirror_bounces : public ::testing::TestWithParam<int> {};

TEST_P(mirror_bounces, transmission_is_r_to_the_n) {
  const int bounces = GetParam();
  constexpr uint64_t photons = 1'000'000;
  const double reflectance = 0.9, gap = 10.0, length = 200.0;
  scene s;
  const int mirror = s.add_material("mirror", make_mirror(reflectance, 0.0));
  // Two plates x = 0 and x = gap facing each other, z from -5 to length.
  triangle_mesh plates = make_rectangle(vec3(0.0, 0.0, 0.5 * (length - 5.0)), vec3::UnitX(),
                                        vec3::UnitZ(), 20.0, length + 5.0);
  plates.append(make_rectangle(vec3(gap, 0.0, 0.5 * (length - 5.0)), -vec3::UnitX(), vec3::UnitZ(),
                               20.0, length + 5.0));
  s.add_object({"plates", plates, {mirror}, -1});
  irradiance_detector exit;
  exit.id = "exit";
  exit.center = vec3(0.5 * gap, 0.0, length + 1.0);
  exit.normal = -vec3::UnitZ();
  exit.width = exit.height = 40.0;
  s.add_detector(exit);
  // Lateral travel over the plates is exactly bounces * gap from the mid-plane; the 0.5 mm beam
  // shifts the unfolded exit by at most 0.5 / cos(alpha) < gap / 2, so every photon makes exactly
  // `bounces` reflections.
  const double tan_a = bounces * gap / length;
  const vec3 dir = vec3(tan_a, 0.0, 1.0).normalized();
  s.add_source(make_collimated_disc(1.0, vec3(0.5 * gap, 0.0, 0.0), dir, 0.5, 0.0));
  s.commit();

  const trace_result r = trace_photons(s, settings_for(photons));
  expect_consistent(r, photons);
  EXPECT_EQ(r.ledger.escaped, 0u) << describe(r.ledger);
  EXPECT_EQ(r.ledger.absorbed_surface[mirror], r.ledger.absorbed()) << describe(r.ledger);
  // Each photon makes bounces + 1 segments, minus one per absorption cutting a path short.
  EXPECT_LE(r.segments, photons * uint64_t(bounces + 1));
  expect_fraction(r.ledger.detected, photons, std::pow(reflectance, bounces), test::z_bound(1),
                  "mirror_transmission");
  std::printf("[ mirror x%d ] T = %.6f, R^n = %.6f\n", bounces, double(r.ledger.detected) / photons,
              std::pow(reflectance, bounces));
}

INSTANTIATE_TEST_SUITE_P(bounce_counts, mirror_bounces, ::testing::Values(1, 4, 12));

// --- Bulk absorption ---------------------------------------------------------------------------

class bulk_absorption : public ::testing::TestWithParam<double> {};

TEST_P(bulk_absorption, rod_transmits_exp_minus_a_l) {
  const double tilt_deg = GetParam();
  const double a = 0.002, path_z = 500.0;  // 1/mm; exp(-1) along the axis
  const uint64_t photons = tilt_deg == 0.0 ? 1'000'000 : 100'000;
  scene s;
  const int mat = s.add_material("absorbing_pmma", make_dielectric(pmma, a));
  s.add_object({"rod", make_box(vec3(0.0, 0.0, 300.0), vec3(2.0, 2.0, 600.0)), {mat}, mat});
  // The detector spans the whole rod cross-section inside the rod, 500 mm from the source.
  irradiance_detector d;
  d.id = "inside";
  d.center = vec3(0.0, 0.0, 50.0 + path_z);
  d.normal = -vec3::UnitZ();
  d.width = d.height = 10.0;
  s.add_detector(d);
  // Skewed rays in TIR: every photon travels path_z / cos(theta) whatever its reflections.
  const double tilt = deg_to_rad(tilt_deg), skew = deg_to_rad(30.0);
  const vec3 dir(std::sin(tilt) * std::cos(skew), std::sin(tilt) * std::sin(skew), std::cos(tilt));
  s.add_source(make_collimated_disc(1.0, vec3(0.0, 0.0, 50.0), dir, 0.5, 0.0));
  s.commit();

  const trace_result r = trace_photons(s, settings_for(photons));
  expect_consistent(r, photons);
  EXPECT_EQ(r.ledger.escaped, 0u) << describe(r.ledger);
  EXPECT_EQ(r.ledger.detected + r.ledger.absorbed_bulk[0], photons) << describe(r.ledger);
  expect_fraction(r.ledger.detected, photons, std::exp(-a * path_z / std::cos(tilt)),
                  test::z_bound(1), "bulk_transmittance");
  std::printf("[ bulk %g deg ] T = %.6f, exp(-aL) = %.6f\n", tilt_deg,
              double(r.ledger.detected) / photons, std::exp(-a * path_z / std::cos(tilt)));
}

INSTANTIATE_TEST_SUITE_P(tilt_deg, bulk_absorption, ::testing::Values(0.0, 20.0));

// --- Bounce cap --------------------------------------------------------------------------------

TEST(bounce_cap, lossless_mirror_box_terminates_every_photon) {
  constexpr uint64_t photons = 20'000;
  scene s;
  const int mirror = s.add_material("perfect", make_mirror(1.0, 0.5));
  s.add_object({"box", make_box(vec3::Zero(), vec3(10.0, 20.0, 30.0)), {mirror}, -1});
  s.add_source(make_point_source(1.0, vec3(1.0, 2.0, 3.0)));
  s.commit();
  trace_settings st = settings_for(photons);
  st.max_bounces = 50;
  const trace_result r = trace_photons(s, st);
  expect_consistent(r, photons);
  EXPECT_EQ(r.ledger.terminated, photons) << describe(r.ledger);
  // 50 reflections: 51 segments (the 51st hit is where the cap applies).
  EXPECT_EQ(r.segments, photons * 51);
}

}  // namespace
}  // namespace lg
