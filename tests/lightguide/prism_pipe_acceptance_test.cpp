// Prism light guide (true microgeometry, 90 degree prisms, PMMA n = 1.49): light in the hollow
// core whose angle to the axis stays below theta_max, sin theta_max = (sqrt2 - 1) sqrt(n^2 - 1)
// (27.23 degrees), is returned by total internal reflection at the prisms and leaves only through
// the ends (or by bulk absorption); light well beyond leaks through the wall; transmission falls
// steeply around theta_max.
//
// Set-up: a collimated beam at angle theta inside the core (a disc of 0.8 radius on the axis,
// wholly inside the pipe, so no aperture is needed), absorbing detectors just past both ends
// covering the film's end faces too. A photon that leaves the scene without reaching either
// end has leaked through the wall (the ledger's "escaped"). The "back" share is an end loss:
// light inside the film at the far end meets its end face beyond the critical angle (for
// theta < 45 deg cos theta_f = cos theta / n puts it past 42 deg), is sent back and leaves the
// core through the entrance. Light trapped in the film by TIR on every face (it wanders round
// the film, see below) can exceed the bounce cap: counted as "trapped", a loss like leaking.
//
// Measured with r = 25 mm, pitch 0.36 mm (442 prisms), L/D = 10, 30000 photons: leaked 0 at 15,
// 20 and 22 deg, 0.5-2e-4 at 25, 4.7e-4 at 27, 5.5e-3 at 30, 0.10 at 35, 0.39 at 45 deg. With a
// 10 mm radius (2 deg per prism) a few 1e-4 leak well inside the acceptance (1e-4 at 10 deg):
// light crossing from one prism cell to the next in the 0.3 mm substrate sees facets tilted by
// the curvature, drifts to grazing directions, is trapped in the film and finally refracts out
// of a facet. That is the film's curvature, not a tessellation artefact, and shrinks with it.
#include <gtest/gtest.h>

#include <cmath>

#include "core/photon_tracer.h"
#include "lightguide/generators.h"
#include "tests/lightguide/mc_stats.h"

namespace lg {
namespace {

constexpr double n_pmma = 1.49;
const double theta_max = std::asin((std::sqrt(2.0) - 1.0) * std::sqrt(n_pmma * n_pmma - 1.0));

struct prism_run {
  double emitted = 0, exit = 0, back = 0, leaked = 0, bulk = 0, trapped = 0;
  bool closes = false;
};

prism_run run_prism(double theta, double absorption_per_mm, uint64_t photons, uint64_t seed) {
  prism_pipe_settings ps;
  ps.radius = 25;
  ps.length = 500;  // L/D = 10
  ps.film_thickness = 0.3;
  ps.pitch = 0.36;
  std::vector<generated_part> parts = make_prism_pipe(ps);
  scene s;
  const int pmma = s.add_material("pmma", make_dielectric(n_pmma, absorption_per_mm));
  s.add_object({"pipe", std::move(parts[0].mesh), {pmma, pmma, pmma, pmma}, pmma});
  const double ra = ps.apex_radius();
  for (int end = 0; end < 2; ++end) {
    irradiance_detector d;
    d.id = end ? "exit" : "back";
    d.center = vec3(0, 0, end ? ps.length + 0.01 : -0.01);
    d.normal = vec3(0, 0, end ? -1.0 : 1.0);
    d.width = d.height = 2.0 * ra + 2.0;
    s.add_detector(d);
  }
  const double rs = 0.8 * ps.radius;
  const vec3 dir(std::sin(theta), 0.0, std::cos(theta));
  s.add_source(make_collimated_disc(1.0, vec3(0, 0, rs * std::sin(theta) + 0.5), dir, rs, 0.0));
  s.commit();
  trace_settings t;
  t.photons = photons;
  t.seed = seed;
  const trace_result r = trace_photons(s, t);
  prism_run out;
  out.emitted = double(r.ledger.emitted);
  out.back = double(r.detectors[0].total()) / out.emitted;
  out.exit = double(r.detectors[1].total()) / out.emitted;
  out.leaked = double(r.ledger.escaped) / out.emitted;
  out.bulk = double(r.ledger.absorbed_bulk[0]) / out.emitted;
  out.trapped = double(r.ledger.terminated) / out.emitted;
  out.closes = r.ledger.closes() && r.ledger.absorbed_surface[pmma] == 0 &&
               r.ledger.absorbed_detector_back == 0;
  return out;
}

constexpr uint64_t photons = 30000;

// One-sided bounds on a fraction measured from n photons: the true value is below (above) it
// with the family false-alarm probability spread over `m` comparisons. The sigma uses the
// threshold itself (the hypothesis tested), so a zero count still gives a finite bound.
bool below(double measured, double threshold, double n, int m) {
  return measured + test::z_bound_one_sided(m) * test::binomial_sigma(threshold, n) < threshold;
}
bool above(double measured, double threshold, double n, int m) {
  return measured - test::z_bound_one_sided(m) * test::binomial_sigma(threshold, n) > threshold;
}

TEST(prism_pipe_acceptance, guided_inside_the_acceptance_angle) {
  // Inside: below 1e-3 of the light leaks through the wall in ten diameters, up to 5.2 deg
  // short of theta_max (22 deg).
  const std::vector<double> angles = {5, 15, rad_to_deg(theta_max) - 5.2};
  for (size_t i = 0; i < angles.size(); ++i) {
    const prism_run r =
        run_prism(deg_to_rad(angles[i]), 0.0, photons, hash_combine(test::test_seed(), i));
    std::printf(
        "  theta %4.1f: exit %.4f, back through the entrance %.4f, leaked %.5f, trapped %.5f\n",
        angles[i], r.exit, r.back, r.leaked, r.trapped);
    EXPECT_TRUE(below(r.leaked + r.trapped, 1e-3, r.emitted, int(angles.size())))
        << angles[i] << " deg: " << r.leaked;
    EXPECT_TRUE(r.closes);
    EXPECT_NEAR(r.exit + r.back + r.leaked + r.trapped, 1.0, 1e-12);  // nothing else can happen
  }
}

TEST(prism_pipe_acceptance, transmission_falls_steeply_beyond_theta_max) {
  // theta_max - 2.2 deg, + 2.8, + 7.8, + 17.8 deg (25, 30, 35, 45 deg): the leaked share
  // crosses 0.2 % between the first two and climbs by orders of magnitude. The angles are
  // placed by theta_max, so it is the program's leak that pins the acceptance angle there.
  const double t = rad_to_deg(theta_max);
  const std::vector<double> angles = {t - 2.2, t + 2.8, t + 7.8, t + 17.8};
  const std::vector<double> floor_or_ceiling = {2e-3, 2e-3, 5e-2, 0.3};
  std::vector<prism_run> runs;
  for (size_t i = 0; i < angles.size(); ++i) {
    runs.push_back(
        run_prism(deg_to_rad(angles[i]), 0.0, photons, hash_combine(test::test_seed(), i)));
    std::printf("  theta %4.1f: exit %.4f, leaked %.5f\n", angles[i], runs[i].exit, runs[i].leaked);
  }
  const int m = int(angles.size());
  EXPECT_TRUE(below(runs[0].leaked, floor_or_ceiling[0], photons, m)) << runs[0].leaked;
  for (size_t i = 1; i < angles.size(); ++i)
    EXPECT_TRUE(above(runs[i].leaked, floor_or_ceiling[i], photons, m))
        << angles[i] << " deg: " << runs[i].leaked;
  for (size_t i = 1; i < angles.size(); ++i) {
    // Each step down in exit transmission is significant (difference of two binomials).
    const double diff = runs[i - 1].exit - runs[i].exit;
    const double sigma = std::hypot(test::binomial_sigma(runs[i - 1].exit, photons),
                                    test::binomial_sigma(runs[i].exit, photons));
    EXPECT_GT(diff, test::z_bound_one_sided(m) * sigma) << angles[i - 1] << " -> " << angles[i];
  }
}

TEST(prism_pipe_acceptance, bulk_absorption_is_the_only_loss_inside) {
  // A strongly absorbing film (1e-3 / mm) at 15 deg: light is lost to the film's bulk, not
  // through the wall; emitted = exit + back + bulk + leaked exactly.
  const prism_run r = run_prism(deg_to_rad(15.0), 1e-3, photons, test::test_seed());
  std::printf("  absorbing film, theta 15: exit %.4f, back %.4f, bulk %.4f, leaked %.5f\n", r.exit,
              r.back, r.bulk, r.leaked);
  EXPECT_TRUE(r.closes);
  EXPECT_NEAR(r.exit + r.back + r.bulk + r.leaked + r.trapped, 1.0, 1e-12);
  EXPECT_TRUE(above(r.bulk, 1e-3, r.emitted, 2)) << r.bulk;
  EXPECT_TRUE(below(r.leaked, 1e-3, r.emitted, 2)) << r.leaked;
}

}  // namespace
}  // namespace lg
