// Hollow mirror pipes against published results (DESIGN.md section 4):
//  * straight circular pipe, collimated light at angle theta filling the entrance, against
//    Swift & Smith (1995): T = (4/pi) int_0^1 x^2/sqrt(1-x^2) R^[q] (1 - (1-R) frac q) dx,
//    q = p tan(theta) / x, evaluated here by adaptive Simpson after x = sin u (the weight becomes
//    sin^2 u, smooth) split at the jumps of [q];
//  * Lambertian input against T_d = int_0^pi/2 T(theta) sin 2 theta d theta;
//  * rectangular pipe against the exact per-axis product f(N_x) f(N_y).
//
// Filling the entrance with a collimated_disc (a disc perpendicular to its direction): the disc
// is larger than the entrance and sits before it, and an absorbing aperture in the entrance
// plane with a hole that is exactly the tube's polygon stops the rest. The photons that enter
// are emitted - absorbed_by_aperture (a count, not an estimate), and T = detected / entered is
// binomial given that count. The exit detector is absorbing, 1 um past the open end.
//
// Tessellation: the pipe is an inscribed polygon. Its bias is measured, not guessed:
// tessellation_bias_is_below_the_tolerance traces the same rays through the polygon pipe and
// through the exact circle (closed-form bounce count) and compares mean R^n. Measured with
// 100000 rays at p = 10, theta = 45 deg, R = 0.95 (standard error in brackets):
//   64 sides -2.6e-3 (1.3e-4), 128: -6.4e-4 (0.7e-4), 256: -1.7e-4 (0.4e-4), 512: -0.6e-4 (0.3e-4)
// i.e. O(1/N^2) and negative (flat facets lengthen skew paths). The tests use 256 sides: that
// bias is below a tenth of the transmission tolerance (6.8e-3 at 2e5 photons, 5 comparisons).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/photon_tracer.h"
#include "core/shapes.h"
#include "lightguide/design.h"
#include "lightguide/generators.h"
#include "tests/lightguide/mc_stats.h"

namespace lg {
namespace {

constexpr int tube_segments = 256;

// ---- Reference values -------------------------------------------------------------------------

double simpson(const std::function<double(double)>& f, double a, double b, double fa, double fm,
               double fb, double whole, double eps, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm),
               right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  if (depth <= 0 || std::abs(left + right - whole) <= 15.0 * eps)
    return left + right + (left + right - whole) / 15.0;
  return simpson(f, a, m, fa, flm, fm, left, 0.5 * eps, depth - 1) +
         simpson(f, m, b, fm, frm, fb, right, 0.5 * eps, depth - 1);
}

double integrate(const std::function<double(double)>& f, double a, double b, double eps) {
  const double fa = f(a), fb = f(b), fm = f(0.5 * (a + b));
  return simpson(f, a, b, fa, fm, fb, (b - a) / 6.0 * (fa + 4.0 * fm + fb), eps, 40);
}

// Per-bounce-count transmission of a ray needing q chord lengths (random start phase).
double bounce_factor(double q, double R) {
  const double k = std::floor(q);
  return std::pow(R, k) * (1.0 - (1.0 - R) * (q - k));
}

double swift_smith(double p, double R, double theta) {
  const double c = p * std::tan(theta);
  if (c == 0.0 || R == 1.0) return 1.0;  // the weight integrates to 1
  double total = 0.0;
  // On x in (c/(k+1), c/k] the floor of q = c/x is k. Beyond k the rest is below R^k (c/k)^3.
  for (long k = long(std::floor(c)); k < 100000000; ++k) {
    if (k > 0 && std::pow(R, double(k)) * std::pow(std::min(1.0, c / double(k)), 3) < 1e-15) break;
    const double x_lo = c / double(k + 1), x_hi = k == 0 ? 1.0 : std::min(1.0, c / double(k));
    if (x_hi <= x_lo) continue;
    const auto g = [&](double u) {
      const double s = std::sin(u);
      return s * s * bounce_factor(c / std::max(s, 1e-300), R);
    };
    total += integrate(g, std::asin(x_lo), std::asin(x_hi), 1e-12);
  }
  return 4.0 / pi * total;
}

double swift_smith_lambertian(double p, double R) {
  return integrate([&](double th) { return swift_smith(p, R, th) * std::sin(2.0 * th); }, 0.0,
                   0.5 * pi, 1e-8);
}

TEST(swift_smith_reference, limits_are_right) {
  EXPECT_NEAR(swift_smith(10, 0.999999999, 0.7), 1.0, 1e-6);  // ideal mirror
  EXPECT_NEAR(swift_smith(3, 0.9, 0.0), 1.0, 1e-12);          // along the axis
  EXPECT_NEAR(swift_smith_lambertian(5, 1.0), 1.0, 1e-7);
  // R = 0: only rays that cross without a bounce pass (x > c); in closed form
  // T = (2/pi) (acos c - c sqrt(1 - c^2)), c = p tan(theta) < 1.
  for (double c : {0.3, 0.8})
    EXPECT_NEAR(swift_smith(1.0, 0.0, std::atan(c)),
                2.0 / pi * (std::acos(c) - c * std::sqrt(1.0 - c * c)), 1e-9);
  // R^[q] for q << 1 everywhere but near x = 0: T falls linearly with the bounce rate (4/pi) c.
  EXPECT_NEAR(1.0 - swift_smith(1.0, 0.5, std::atan(1e-4)), 0.5 * 4.0 / pi * 1e-4, 1e-8);
}

// ---- Monte Carlo through the tracer ---------------------------------------------------------

struct pipe_run {
  uint64_t entered = 0, detected = 0, escaped = 0, terminated = 0;
  bool closes = false;
  double T() const { return double(detected) / double(entered); }
};

// Absorbing annulus just before the entrance (z = -0.1 um) whose hole is the tube's entrance
// polygon shrunk by 1 um. Embree intersects in float: on a 250 mm wall triangle its edge test
// is good to ~1e-5 mm, so a photon crossing the entrance plane closer than that to the rim can
// hit the wall from outside and escape (seen once in 2e5 photons with the aperture flush at
// z = 0). With the inset and the set-back every photon that passes the hole reaches z = 0 at
// least 0.8 um inside the polygon (lateral drift below 0.2 um at 60 degrees).
constexpr double aperture_inset = 1e-3, aperture_setback = 1e-4;  // mm

triangle_mesh aperture_around(const triangle_mesh& tube, int n, double outer) {
  triangle_mesh a;
  for (int i = 0; i < n; ++i)
    a.add_vertex(tube.positions[i] * (1.0 - aperture_inset / tube.positions[i].norm()) -
                 aperture_setback * vec3::UnitZ());
  for (int i = 0; i < n; ++i) {
    const vec3 dir = vec3(tube.positions[i].x(), tube.positions[i].y(), 0.0).normalized();
    a.add_vertex(outer * dir - aperture_setback * vec3::UnitZ());
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    a.add_triangle(i, n + i, n + j);
    a.add_triangle(i, n + j, j);
  }
  return a;
}

pipe_run run_circular(double p, double R, double theta, uint64_t photons, uint64_t seed,
                      bool lambertian) {
  const double r = 25.0, L = 2.0 * r * p;
  scene s;
  const int wall = s.add_material("wall", make_mirror(R, 0.0));
  const int black = s.add_material("aperture", make_absorber());
  hollow_tube_settings ts;
  ts.radius = r;
  ts.path = {{L}};
  ts.segments = tube_segments;
  triangle_mesh tube = make_hollow_tube(ts);
  const double rs = 1.1 * r;  // source disc radius
  if (lambertian) {
    // Starts just inside the entrance; a disc within the polygon's inscribed circle.
    s.add_source(make_lambertian_disc(1.0, vec3(0, 0, 1e-3), vec3::UnitZ(),
                                      r * std::cos(pi / tube_segments) * (1.0 - 1e-6)));
  } else {
    s.add_object({"aperture", aperture_around(tube, tube_segments, 3.0 * rs), {black}, -1});
    const vec3 d(std::sin(theta), 0.0, std::cos(theta));
    const double back = rs * std::tan(theta) + 1.0;  // the whole disc lies before z = 0
    s.add_source(make_collimated_disc(1.0, -back * d, d, rs, 0.0));
  }
  s.add_object({"tube", std::move(tube), {wall}, -1});
  irradiance_detector exit;
  exit.id = "exit";
  exit.center = vec3(0, 0, L + 1e-3);
  exit.normal = -vec3::UnitZ();
  exit.width = exit.height = 2.0 * r + 2.0;
  s.add_detector(exit);
  s.commit();

  trace_settings t;
  t.photons = photons;
  t.seed = seed;
  const trace_result res = trace_photons(s, t);
  pipe_run out;
  out.entered = res.ledger.emitted - res.ledger.absorbed_surface[black];
  out.detected = res.detectors[0].total();
  out.escaped = res.ledger.escaped;
  out.terminated = res.ledger.terminated;
  out.closes = res.ledger.closes();
  return out;
}

struct collimated_case {
  double p, R, theta_deg;
};

TEST(hollow_tube_transmission, circular_collimated_matches_swift_and_smith) {
  const std::vector<collimated_case> cases = {
      {2, 0.95, 30}, {5, 0.90, 20}, {10, 0.95, 45}, {20, 0.98, 10}, {3, 0.70, 60}};
  const double z = test::z_bound(int(cases.size()));
  const uint64_t photons = 200000;
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    const double theta = deg_to_rad(c.theta_deg);
    const double ref = swift_smith(c.p, c.R, theta);
    const pipe_run run =
        run_circular(c.p, c.R, theta, photons, hash_combine(test::test_seed(), i), false);
    const double sigma = test::binomial_sigma(ref, double(run.entered));
    std::printf(
        "  L/D %4.1f  R %.2f  theta %4.1f deg: T = %.5f, Swift & Smith %.5f, diff %+.5f "
        "(%.1f sigma, %llu entered)\n",
        c.p, c.R, c.theta_deg, run.T(), ref, run.T() - ref, (run.T() - ref) / sigma,
        (unsigned long long)run.entered);
    EXPECT_NEAR(run.T(), ref, z * sigma)
        << "L/D " << c.p << " R " << c.R << " theta " << c.theta_deg;
    EXPECT_TRUE(run.closes);
    EXPECT_EQ(run.escaped, 0u) << "photons leaked out of the pipe";
  }
}

TEST(hollow_tube_transmission, circular_lambertian_matches_swift_and_smith_td) {
  const std::vector<std::pair<double, double>> cases = {{3, 0.95}, {10, 0.90}};
  const double z = test::z_bound(int(cases.size()));
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto [p, R] = cases[i];
    const double ref = swift_smith_lambertian(p, R);
    const pipe_run run = run_circular(p, R, 0.0, 200000, hash_combine(test::test_seed(), i), true);
    const double sigma = test::binomial_sigma(ref, double(run.entered));
    std::printf("  Lambertian L/D %4.1f  R %.2f: T = %.5f, T_d %.5f, diff %+.5f (%.1f sigma)\n", p,
                R, run.T(), ref, run.T() - ref, (run.T() - ref) / sigma);
    EXPECT_NEAR(run.T(), ref, z * sigma) << "L/D " << p << " R " << R;
    EXPECT_TRUE(run.closes);
    EXPECT_EQ(run.escaped, 0u);
  }
}

// ---- Tessellation bias: polygon pipe vs exact circle, same rays -----------------------------

// Bounce count of a ray in the exact circular pipe: transverse start p0, transverse direction
// t (unit), transverse travel S = L tan theta.
int circle_bounces(const Eigen::Vector2d& p0, const Eigen::Vector2d& t, double r, double S) {
  const double pt = p0.dot(t), b2 = p0.squaredNorm() - pt * pt;
  const double first = -pt + std::sqrt(std::max(0.0, pt * pt - p0.squaredNorm() + r * r));
  if (S < first) return 0;
  return 1 + int(std::floor((S - first) / (2.0 * std::sqrt(std::max(0.0, r * r - b2)))));
}

struct bias_estimate {
  double mean, stderr_;
};

bias_estimate tessellation_bias(int segments, double p, double R, double theta, int rays,
                                uint64_t seed) {
  const double r = 25.0, L = 2.0 * r * p;
  scene s;
  const int wall = s.add_material("wall", make_mirror(1.0, 0.0));
  hollow_tube_settings ts;
  ts.radius = r;
  ts.path = {{L}};
  ts.segments = segments;
  s.add_object({"tube", make_hollow_tube(ts), {wall}, -1});
  s.commit();
  const double apothem = r * std::cos(pi / segments);
  pcg32 rng(seed, 0);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  while (n < rays) {
    // Uniform on the disc; points between polygon and circle never enter the polygon pipe,
    // their share (~2e-5 at 256 sides) is part of the measured difference.
    const double u = std::sqrt(rng.uniform()) * r, a = 2.0 * pi * rng.uniform(),
                 phi = 2.0 * pi * rng.uniform();
    const Eigen::Vector2d p0(u * std::cos(a), u * std::sin(a)), t(std::cos(phi), std::sin(phi));
    const double circle = std::pow(R, circle_bounces(p0, t, r, L * std::tan(theta)));
    // Inside the polygon? (distance to each side below the apothem)
    const double sector = 2.0 * pi / segments;
    const double rel = std::fmod(a + 2.0 * pi, sector) - 0.5 * sector;
    double polygon = 0.0;
    if (u * std::cos(rel) < apothem) {
      vec3 o(p0.x(), p0.y(), 0.0),
          d(std::sin(theta) * t.x(), std::sin(theta) * t.y(), std::cos(theta));
      int bounces = 0;
      ray_hit h;
      while (s.intersect(o, d, h) && bounces < 100000) {
        d = reflect(d, h.ng).normalized();
        o = scene::offset_origin(h.p, h.ng, d);
        ++bounces;
      }
      polygon = std::pow(R, bounces);
    }
    const double diff = polygon - circle;
    sum += diff;
    sum2 += diff * diff;
    ++n;
  }
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n)};
}

TEST(hollow_tube_transmission, tessellation_bias_is_below_the_tolerance) {
  // The hardest collimated case above (most bounces, skew paths): p = 10, theta = 45 deg.
  const double p = 10, R = 0.95, theta = deg_to_rad(45.0);
  const double ref = swift_smith(p, R, theta);
  const double tolerance = test::z_bound(5) * test::binomial_sigma(ref, 200000 * 0.6);
  const bias_estimate coarse = tessellation_bias(64, p, R, theta, 100000, test::test_seed());
  const bias_estimate used =
      tessellation_bias(tube_segments, p, R, theta, 100000, test::test_seed());
  std::printf("  polygon - circle at p %g, theta 45, R %.2f (MC tolerance %.2e):\n", p, R,
              tolerance);
  const bias_estimate half = tessellation_bias(128, p, R, theta, 100000, test::test_seed());
  for (int n : {64, 128, 256}) {
    const bias_estimate& b = n == 64 ? coarse : n == 128 ? half : used;
    std::printf("    %4d sides: %+.2e (stderr %.1e)\n", n, b.mean, b.stderr_);
  }
  // The bias with the tessellation the tests use, at its upper confidence bound, stays below a
  // tenth of the Monte Carlo tolerance and below the README's 4e-4; a coarse polygon shows a
  // bias (the check can fail).
  EXPECT_LT(std::abs(used.mean) + test::z_bound(4) * used.stderr_, 0.1 * tolerance);
  EXPECT_LT(std::abs(used.mean) + test::z_bound(4) * used.stderr_, 4e-4);
  EXPECT_GT(std::abs(coarse.mean), test::z_bound(4) * coarse.stderr_);
  // O(1/N^2): halving the sides quadruples the bias (ratio 4, allowed 2..8 over the noise).
  const double ratio = coarse.mean / half.mean;
  const double ratio_se = std::abs(ratio) * std::hypot(coarse.stderr_ / coarse.mean, half.stderr_ / half.mean);
  std::printf("    bias(64) / bias(128) = %.2f +- %.2f (1/N^2: 4)\n", ratio, ratio_se);
  EXPECT_GT(ratio + test::z_bound(4) * ratio_se, 2.0);
  EXPECT_LT(ratio - test::z_bound(4) * ratio_se, 8.0);
}

// ---- Rectangular pipe through the spec loader -----------------------------------------------

TEST(hollow_tube_transmission, rectangular_collimated_matches_per_axis_formula) {
  const double W = 20, H = 10, L = 100, R = 0.9;
  const double theta = deg_to_rad(30.0), phi = deg_to_rad(30.0);
  const vec3 k(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  const double Nx = L * std::abs(k.x()) / (W * k.z()), Ny = L * std::abs(k.y()) / (H * k.z());
  const double ref = bounce_factor(Nx, R) * bounce_factor(Ny, R);
  const double rs = 20.0, back = rs * std::tan(theta) + 1.0, X = 60.0;
  // The aperture: four absorbing strips around the hole (W x H less the inset), set back.
  const double e = aperture_inset, zb = -aperture_setback;
  json spec = {
      {"name", "rectangular pipe"},
      {"materials",
       {{"wall", {{"type", "mirror"}, {"reflectance", R}}}, {"black", {{"type", "absorber"}}}}},
      {"geometry",
       {{{"id", "pipe"},
         {"type", "hollow_mirror_tube"},
         {"material", "wall"},
         {"width", W},
         {"height", H},
         {"length", L}},
        {{"id", "left"},
         {"type", "rectangle"},
         {"material", "black"},
         {"center", {-(X + W / 2 - e) / 2, 0, zb}},
         {"normal", {0, 0, -1}},
         {"size", {X - W / 2 + e, 2 * X}}},
        {{"id", "right"},
         {"type", "rectangle"},
         {"material", "black"},
         {"center", {(X + W / 2 - e) / 2, 0, zb}},
         {"normal", {0, 0, -1}},
         {"size", {X - W / 2 + e, 2 * X}}},
        {{"id", "bottom"},
         {"type", "rectangle"},
         {"material", "black"},
         {"center", {0, -(X + H / 2 - e) / 2, zb}},
         {"normal", {0, 0, -1}},
         {"size", {W - 2 * e, X - H / 2 + e}}},
        {{"id", "top"},
         {"type", "rectangle"},
         {"material", "black"},
         {"center", {0, (X + H / 2 - e) / 2, zb}},
         {"normal", {0, 0, -1}},
         {"size", {W - 2 * e, X - H / 2 + e}}}}},
      {"sources",
       {{{"type", "collimated_disc"},
         {"flux_lm", 1},
         {"center", {-back * k.x(), -back * k.y(), -back * k.z()}},
         {"direction", {k.x(), k.y(), k.z()}},
         {"radius", rs}}}},
      {"detectors",
       {{{"id", "exit"},
         {"type", "irradiance_plane"},
         {"center", {0, 0, L + 1e-3}},
         {"normal", {0, 0, -1}},
         {"size", {W + 2, H + 2}},
         {"cells", {1, 1}}}}},
      {"solver", {{"photons", 300000}, {"seed", test::test_seed() >> 1}}}};
  const design d = load_design_from_text(spec.dump(), "rect.json", ".");
  trace_settings t;
  t.photons = d.solver.photons;
  t.seed = d.solver.seed;
  const trace_result res = trace_photons(*d.scn, t);
  const uint64_t entered =
      res.ledger.emitted - res.ledger.absorbed_surface[d.scn->find_material("black")];
  const double T = double(res.detectors[0].total()) / double(entered);
  const double sigma = test::binomial_sigma(ref, double(entered));
  std::printf(
      "  rectangular %gx%gx%g R %.2f theta 30 phi 30: T = %.5f, f(Nx) f(Ny) = %.5f, diff %+.5f "
      "(%.1f sigma)\n",
      W, H, L, R, T, ref, T - ref, (T - ref) / sigma);
  EXPECT_NEAR(T, ref, test::z_bound() * sigma);
  EXPECT_TRUE(res.ledger.closes());
  EXPECT_EQ(res.ledger.escaped, 0u);
}

// ---- Closed ideal-mirror tube with bends: efficiency 1, no leaks ------------------------------

// R = 1 wall and entrance cap, absorbing exit cap: every photon must end at the exit cap (or
// hit the bounce cap); one that leaks through the wall escapes.
// (Regression: a hit-point projection that mixed Embree's float normal with a plane offset from
// the double normal once let 2776 of 50000 photons out of the circular tube.)
TEST(hollow_tube_transmission, closed_ideal_mirror_tube_with_bends_delivers_everything) {
  for (const char* section : {R"("radius": 40, "segments": 128)", R"("width": 60, "height": 30)"}) {
    const std::string text = std::string(R"({"name": "closed tube",
      "materials": {"ideal": {"type": "mirror", "reflectance": 1}},
      "geometry": [{"id": "pipe", "type": "hollow_mirror_tube", "material": "ideal", )") +
                             section + R"(,
        "path": [{"straight": 200}, {"bend": {"radius": 150, "angle_deg": 90, "direction_deg": 30}},
                 {"straight": 100}, {"bend": {"radius": 100, "angle_deg": 120, "direction_deg": 90}},
                 {"straight": 50}],
        "end_caps": {"entrance": "mirror", "exit": "absorber"}}],
      "sources": [{"type": "lambertian_disc", "flux_lm": 1, "center": [0, 0, 1], "normal": [0, 0, 1], "radius": 10}],
      "solver": {"method": "forward", "photons": 50000, "seed": )" +
                             std::to_string(test::test_seed() >> 1) + "}}";
    const design d = load_design_from_text(text, "closed.json", ".");
    trace_settings t;
    t.photons = d.solver.photons;
    t.seed = d.solver.seed;
    const trace_result r = trace_photons(*d.scn, t);
    const uint64_t at_exit = r.ledger.absorbed_surface[d.scn->find_material("pipe/absorber")];
    std::printf(
        "  closed bent tube (%s): %llu of %llu at the exit cap, %llu terminated, %llu escaped\n",
        section, (unsigned long long)at_exit, (unsigned long long)r.ledger.emitted,
        (unsigned long long)r.ledger.terminated, (unsigned long long)r.ledger.escaped);
    EXPECT_EQ(r.ledger.escaped, 0u);
    EXPECT_EQ(at_exit + r.ledger.terminated, r.ledger.emitted);
    EXPECT_TRUE(r.ledger.closes());
  }
}

// ---- Light returned out of the entrance ----------------------------------------------------------

// An axial beam into a straight tube with a mirror exit cap of reflectance R: the cap sends R
// of it straight back out of the open entrance ("returned", not "escaped"); 1 - R is absorbed.
TEST(hollow_tube_transmission, mirror_exit_cap_returns_r_out_of_the_entrance) {
  const double R = 0.9;
  const uint64_t photons = 100000;
  const std::string text = R"({"name": "returning tube",
      "materials": {"cap": {"type": "mirror", "reflectance": 0.9}},
      "geometry": [{"id": "pipe", "type": "hollow_mirror_tube", "material": "cap", "radius": 20,
                    "length": 200, "end_caps": {"entrance": "open", "exit": "mirror"}}],
      "sources": [{"type": "collimated_disc", "flux_lm": 1, "center": [0, 0, 1],
                   "direction": [0, 0, 1], "radius": 10}],
      "solver": {"method": "forward", "photons": 100000, "seed": )" +
                           std::to_string(test::test_seed() >> 1) + "}}";
  const design d = load_design_from_text(text, "returning.json", ".");
  ASSERT_EQ(d.scn->entrances().size(), 1u);
  EXPECT_TRUE(d.resolved["geometry"][0]["derived"].contains("entrance"));
  trace_settings t;
  t.photons = d.solver.photons;
  t.seed = d.solver.seed;
  const trace_result res = trace_photons(*d.scn, t);
  ASSERT_TRUE(res.ledger.closes());
  EXPECT_EQ(res.ledger.escaped, 0u);
  EXPECT_EQ(res.ledger.returned + res.ledger.absorbed(), photons);
  const double f = double(res.ledger.returned) / double(photons);
  EXPECT_NEAR(f, R, test::z_bound() * test::binomial_sigma(R, photons));
}
}  // namespace
}  // namespace lg
