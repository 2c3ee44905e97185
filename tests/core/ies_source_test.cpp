// Photometric sources (core/sources/photometric.cpp, core/photometric_distribution.h) and
// emitter profiles (core/sources/lambertian_area.cpp): the reader's symmetries expand to the
// full table, an IES and an EULUMDAT file of one batwing come back out of the far-field
// detector bin by bin, relative and absolute photometry scale as the standards say, cos^n and
// tabulated profiles give their far fields, n = 1 keeps the Lambertian photons bit for bit, and
// malformed files are refused naming file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "core/photometric_distribution.h"
#include "core/photometric_file.h"
#include "core/photon_tracer.h"
#include "core/sampling.h"
#include "core/scene.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

using intensity_fn = std::function<double(double c_deg, double g_deg)>;

std::vector<double> steps(double from, double to, double step) {
  std::vector<double> v;
  for (double x = from; x <= to + 1e-9; x += step) v.push_back(x);
  return v;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

// An LM-63-2002 file of f on the planes c and angles g (values divided by `multiplier`).
std::string ies_text(const std::vector<double>& c, const std::vector<double>& g, const intensity_fn& f,
                     double lumens = -1.0, double multiplier = 1.0, const std::string& dims = "2 0 0 0",
                     const std::string& tilt = "TILT=NONE\n") {
  std::string s = "IESNA:LM-63-2002\n[TEST] t\n[LUMINAIRE] batwing\n" + tilt;
  s += "1 " + num(lumens) + " " + num(multiplier) + " " + std::to_string(g.size()) + " " +
       std::to_string(c.size()) + " 1 " + dims + "\n1 1 0\n";
  for (double x : g) s += num(x) + " ";
  s += "\n";
  for (double x : c) s += num(x) + " ";
  s += "\n";
  for (double cc : c) {
    for (double gg : g) s += num(f(cc, gg) / multiplier) + " ";
    s += "\n";
  }
  return s;
}

// A EULUMDAT file of f with symmetry isym over mc planes of 360 / mc degrees; values in cd/klm
// of `flux` lm (lamps < 0: absolute photometry). dims: lines 13-21.
std::string ldt_text(int isym, int mc, const std::vector<double>& g, const intensity_fn& f, double flux = 1000.0,
                     int lamps = 1, const std::vector<double>& dims = std::vector<double>(9, 0.0)) {
  std::string s;
  const auto line = [&](const std::string& l) { s += l + "\r\n"; };
  line("test company");
  line("3");
  line(std::to_string(isym));
  line(std::to_string(mc));
  line(num(360.0 / mc));
  line(std::to_string(g.size()));
  line("5");
  line("report");
  line("batwing");
  line("1");
  line("batwing.ldt");
  line("today");
  for (double d : dims) line(num(d));
  line("100");
  line("100");
  line("1");
  line("0");
  line("1");
  line(std::to_string(lamps));
  line("LED");
  line(num(flux));
  line("3000");
  line("80");
  line("10");
  for (int k = 0; k < 10; ++k) line("0");
  const double dc = 360.0 / mc;
  for (int k = 0; k < mc; ++k) line(num(k * dc));
  for (double x : g) line(num(x));
  std::vector<int> planes;
  if (isym == 0) for (int k = 0; k < mc; ++k) planes.push_back(k);
  if (isym == 1) planes = {0};
  if (isym == 2) for (int k = 0; k <= mc / 2; ++k) planes.push_back(k);
  if (isym == 3) for (int k = 0; k <= mc / 2; ++k) planes.push_back((3 * mc / 4 + k) % mc);
  if (isym == 4) for (int k = 0; k <= mc / 4; ++k) planes.push_back(k);
  for (int p : planes)
    for (double gg : g) line(num(f(p * dc, gg) * 1000.0 / flux));
  return s;
}

// A batwing: a ring of peak intensity near 40 deg, no light above the horizon.
double batwing(double g) { return g >= 90.0 ? 0.0 : 300.0 + 900.0 * std::exp(-std::pow((g - 40.0) / 15.0, 2)); }
// Quadrant-symmetric (C0 brighter than C90).
double quad_fn(double c, double g) { return batwing(g) * (0.6 + 0.4 * std::pow(std::cos(deg_to_rad(c)), 2)); }
// Symmetric about C90-C270 only: I(C) = I(180 - C), C90 three times C270.
double c90_fn(double c, double g) {
  const double r = deg_to_rad(c);
  return batwing(g) * (1.0 + 0.5 * std::sin(r)) * (0.8 + 0.2 * std::cos(2.0 * r));
}
// Symmetric about C0-C180 only.
double c0_fn(double c, double g) {
  const double r = deg_to_rad(c);
  return (200.0 + g) * (1.0 + 0.5 * std::cos(r)) * (0.8 + 0.2 * std::cos(3.0 * r));
}
// No symmetry.
double free_fn(double c, double g) {
  const double r = deg_to_rad(c);
  return (100.0 + g) * (1.0 + 0.4 * std::sin(r) + 0.3 * std::cos(2.0 * r + 0.5));
}
double round_fn(double, double g) { return batwing(g); }

const std::vector<double> gammas = steps(0, 180, 5);

// The two distributions agree at random directions (C over the whole circle).
void expect_same(const photometric_distribution& a, const photometric_distribution& b, const char* what) {
  pcg32 rng(11, 12);
  for (int k = 0; k < 2000; ++k) {
    const double c = 360.0 * rng.uniform(), g = 180.0 * rng.uniform();
    ASSERT_NEAR(a.intensity_cd(c, g), b.intensity_cd(c, g), 1e-7 * (1.0 + b.intensity_cd(c, g)))
        << what << " at C " << c << ", gamma " << g;
  }
  EXPECT_NEAR(a.flux_lm(), b.flux_lm(), 1e-9 * b.flux_lm()) << what;
}

// Every symmetry, IES and EULUMDAT: the stored form reads into the distribution of the full form
// (all planes 0 ... 360 written out), and on the tabulated angles equals f itself, mirrors included.
TEST(ies_source, every_symmetry_expands_to_the_full_table) {
  struct form {
    const char* name;
    std::vector<double> ies_c;  // the IES horizontal angles of the stored form
    int isym;
    intensity_fn f;
    c_symmetry sym;
  };
  const std::vector<form> forms = {
      {"rotational", {0.0}, 1, round_fn, c_symmetry::rotational},
      {"quadrant", steps(0, 90, 15), 4, quad_fn, c_symmetry::quadrant},
      {"bilateral C0-C180", steps(0, 180, 15), 2, c0_fn, c_symmetry::bilateral_c0},
      {"bilateral C90-C270", steps(90, 270, 15), 3, c90_fn, c_symmetry::bilateral_c90},
      {"none", steps(0, 360, 15), 0, free_fn, c_symmetry::none},
  };
  const photometric_table full_free = read_ies(ies_text(steps(0, 360, 15), gammas, free_fn), "full.ies");
  for (const form& fm : forms) {
    SCOPED_TRACE(fm.name);
    const photometric_table ies = read_ies(ies_text(fm.ies_c, gammas, fm.f), "stored.ies");
    const photometric_table ldt = read_ldt(ldt_text(fm.isym, 24, gammas, fm.f), "stored.ldt");
    EXPECT_EQ(ies.symmetry, fm.sym);
    EXPECT_EQ(ldt.symmetry, fm.sym);
    const photometric_table full = read_ies(ies_text(steps(0, 360, 15), gammas, fm.f), "full.ies");
    EXPECT_EQ(full.symmetry, c_symmetry::none);
    const photometric_distribution d_full(full), d_ies(ies), d_ldt(ldt);
    expect_same(d_ies, d_full, "IES");
    expect_same(d_ldt, d_full, "LDT");
    for (double c : steps(0, 345, 15))
      for (double g : {0.0, 25.0, 40.0, 85.0, 135.0})
        ASSERT_NEAR(d_ies.intensity_cd(c, g), fm.f(c, g), 1e-7 * fm.f(c, g)) << c << " " << g;
    // A symmetric form differs from the asymmetric reference: the comparison can fail.
    if (fm.sym != c_symmetry::none)
      EXPECT_GT(std::abs(d_ies.intensity_cd(250.0, 30.0) - photometric_distribution(full_free).intensity_cd(250.0, 30.0)), 1.0);
  }
  // The full form with C0 not repeated as 360 wraps to C0 (linear between C345 and C360 = C0).
  const photometric_distribution open(read_ies(ies_text(steps(0, 345, 15), gammas, free_fn), "open.ies"));
  EXPECT_NEAR(open.intensity_cd(352.5, 30.0), 0.5 * (free_fn(345.0, 30.0) + free_fn(0.0, 30.0)), 1e-6);
}

// Between tabulated angles the intensity is linear in each angle (bilinear in the cell), and 0
// beyond the last gamma.
TEST(ies_source, interpolation_is_linear_in_angle_and_zero_beyond_the_table) {
  const std::vector<double> c = {0, 90}, g = {0, 30, 60};
  const auto f = [](double cc, double gg) { return 10.0 + cc + 2.0 * gg; };
  const photometric_distribution d(read_ies(ies_text(c, g, f), "q.ies"));  // quadrant
  EXPECT_NEAR(d.intensity_cd(45.0, 15.0), 10.0 + 45.0 + 30.0, 1e-9);
  EXPECT_NEAR(d.intensity_cd(135.0, 45.0), 10.0 + 45.0 + 90.0, 1e-9);  // mirrored: 180 - 135
  EXPECT_NEAR(d.intensity_cd(10.0, 59.9), 10.0 + 10.0 + 119.8, 1e-9);
  EXPECT_EQ(d.intensity_cd(10.0, 60.1), 0.0);
  EXPECT_EQ(d.intensity_cd(10.0, 170.0), 0.0);
  // Flux: the integral over gamma in [0, 60] only (nothing beyond), against a fine midpoint sum.
  double sum = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double cc = 360.0 * (i + 0.5) / n, gg = 60.0 * (j + 0.5) / n;
      const double fold = std::fmod(cc, 180.0) > 90.0 ? 180.0 - std::fmod(cc, 180.0) : std::fmod(cc, 180.0);
      sum += f(fold, gg) * std::sin(deg_to_rad(gg)) * deg_to_rad(360.0 / n) * deg_to_rad(60.0 / n);
    }
  EXPECT_NEAR(d.flux_lm(), sum, 1e-6 * sum);
}

// Relative photometry: IES candela x multiplier (lamp lumens only describe the lamps);
// EULUMDAT cd/klm x lamp flux / 1000; negative lamp counts (absolute) read the same way.
TEST(ies_source, relative_and_absolute_photometry_scale_as_the_standards_say) {
  const std::vector<double> c = steps(0, 90, 15);
  const photometric_distribution abs_ies(read_ies(ies_text(c, gammas, quad_fn, -1.0, 1.0), "a.ies"));
  // The same numbers in the file, multiplier 2, relative to 1000 lm lamps: twice the candela.
  std::string rel = ies_text(c, gammas, quad_fn, -1.0, 1.0);
  rel.replace(rel.find("\n1 -1 1 ") + 1, 6, "1 1000 2");
  const photometric_table rt = read_ies(rel, "r.ies");
  EXPECT_FALSE(rt.absolute);
  EXPECT_TRUE(read_ies(ies_text(c, gammas, quad_fn), "a.ies").absolute);
  EXPECT_NEAR(photometric_distribution(rt).flux_lm(), 2.0 * abs_ies.flux_lm(), 1e-9 * abs_ies.flux_lm());
  // LDT: the same cd/klm numbers with twice the lamp flux give twice the candela.
  std::string l1 = ldt_text(4, 24, gammas, quad_fn, 1000.0), l2 = l1;
  l2.replace(l2.find("\r\nLED\r\n1000\r\n"), 13, "\r\nLED\r\n2000\r\n");
  const photometric_distribution d1(read_ldt(l1, "1.ldt")), d2(read_ldt(l2, "2.ldt"));
  EXPECT_NEAR(d2.flux_lm(), 2.0 * d1.flux_lm(), 1e-9 * d1.flux_lm());
  EXPECT_NEAR(d1.flux_lm(), abs_ies.flux_lm(), 1e-9 * d1.flux_lm());
  const photometric_table la = read_ldt(ldt_text(4, 24, gammas, quad_fn, 1500.0, -1), "abs.ldt");
  EXPECT_TRUE(la.absolute);
  EXPECT_NEAR(photometric_distribution(la).flux_lm(), d1.flux_lm(), 1e-9 * d1.flux_lm());
  // A scale (the spec's flux_lm) scales every intensity.
  const photometric_distribution s(read_ies(ies_text(c, gammas, quad_fn), "a.ies"), 0.25);
  EXPECT_NEAR(s.intensity_cd(20.0, 40.0), 0.25 * abs_ies.intensity_cd(20.0, 40.0), 1e-9);
  // TILT=INCLUDE: the factor at tilt 0 (interpolated: 0.9 between -10 -> 0.8 and 10 -> 1.0).
  const photometric_table tilt = read_ies(
      ies_text(c, gammas, quad_fn, -1.0, 1.0, "2 0 0 0", "TILT=INCLUDE\n1\n2\n-10 10\n0.8 1.0\n"), "t.ies");
  EXPECT_NEAR(photometric_distribution(tilt).flux_lm(), 0.9 * abs_ies.flux_lm(), 1e-9 * abs_ies.flux_lm());
}

far_field_detector make_far_field(int n_c, int n_gamma, const vec3& axis, const vec3& up) {
  far_field_detector f;
  f.id = "ff";
  f.axis = axis;
  f.up = up;
  f.n_c = n_c;
  f.n_gamma = n_gamma;
  return f;
}

// Traces the source alone into a far field and compares every bin's count with the exact
// share of the interpolated distribution (chi-square); returns the far field's counts total.
void expect_far_field(std::unique_ptr<source> src, const photometric_distribution& d, const vec3& axis,
                      const vec3& up, uint64_t N) {
  scene s;
  s.add_source(std::move(src));
  s.add_far_field(make_far_field(24, 36, axis, up));
  s.commit();
  trace_settings st;
  st.photons = N;
  st.seed = test::test_seed();
  const trace_result r = trace_photons(s, st);
  const far_field_detector& f = s.far_fields()[0];
  ASSERT_EQ(r.far_fields.size(), 1u);
  EXPECT_EQ(r.far_fields[0].total(), N);  // every photon leaves the empty scene
  std::vector<uint64_t> obs;
  std::vector<double> expected;
  for (int i = 0; i < f.n_c; ++i)
    for (int j = 0; j < f.n_gamma; ++j) {
      const double dc = f.c_step_deg(), dg = f.gamma_step_deg();
      const double share = d.flux_in((i - 0.5) * dc, (i + 0.5) * dc, j * dg, (j + 1) * dg) / d.flux_lm();
      const uint64_t n = r.far_fields[0].cell_total(i * f.n_gamma + j);
      if (share == 0.0) {
        EXPECT_EQ(n, 0u) << "light where the distribution has none: C bin " << i << ", gamma bin " << j;
        continue;
      }
      obs.push_back(n);
      expected.push_back(double(N) * share);
    }
  const test::chi_square_result c = test::chi_square(obs, expected);
  EXPECT_GT(c.p, test::false_alarm) << c.summary;
}

// The "done when": one batwing as an IES quadrant file and as an EULUMDAT Isym 4 file,
// and an asymmetric one (C90 three times C270, which a mirrored C sense would swap) as IES
// 90-270 and EULUMDAT Isym 3: each source's far field matches the distribution bin by bin, the
// source emits the integral of the file's table, and both files make the same source.
TEST(ies_source, ies_and_ldt_batwings_come_back_out_of_the_far_field) {
  const vec3 axis = vec3(0.3, -0.2, -1.0).normalized(), up = vec3(0.0, 1.0, 0.0);
  struct pair_case {
    const char* name;
    std::string ies, ldt;
    intensity_fn f;
  };
  const std::vector<pair_case> cases = {
      {"quadrant", ies_text(steps(0, 90, 15), gammas, quad_fn), ldt_text(4, 24, gammas, quad_fn, 2500.0), quad_fn},
      {"C90-C270", ies_text(steps(90, 270, 15), gammas, c90_fn), ldt_text(3, 24, gammas, c90_fn, 800.0), c90_fn},
  };
  for (const pair_case& pc : cases) {
    SCOPED_TRACE(pc.name);
    const auto di = std::make_shared<photometric_distribution>(read_photometric(pc.ies, "batwing.ies"));
    const auto dl = std::make_shared<photometric_distribution>(read_photometric(pc.ldt, "batwing.LDT"));
    expect_same(*dl, *di, "LDT against IES");
    // The file's flux: a fine midpoint sum of the bilinear table of f, written out here.
    double sum = 0.0;
    const int nc = 720, ng = 720;
    for (int i = 0; i < nc; ++i)
      for (int j = 0; j < ng; ++j) {
        const double c = 360.0 * (i + 0.5) / nc, g = 90.0 * (j + 0.5) / ng;
        const double c0 = 15.0 * std::floor(c / 15.0), g0 = 5.0 * std::floor(g / 5.0);
        const double a = (c - c0) / 15.0, b = (g - g0) / 5.0;
        const double v = (1 - a) * ((1 - b) * pc.f(c0, g0) + b * pc.f(c0, g0 + 5)) +
                         a * ((1 - b) * pc.f(c0 + 15, g0) + b * pc.f(c0 + 15, g0 + 5));
        sum += v * std::sin(deg_to_rad(g)) * deg_to_rad(0.5) * deg_to_rad(0.125);
      }
    EXPECT_NEAR(di->flux_lm(), sum, 2e-5 * sum);
    auto src_i = make_photometric_source(di, vec3(1, 2, 3), axis, up, {}, "batwing.ies");
    EXPECT_DOUBLE_EQ(src_i->flux_lm(), di->flux_lm());
    // The C sense: the asymmetric case has I(C90) = 3 I(C270) at equal gamma.
    if (pc.f(90, 40) > 2.0 * pc.f(270, 40)) EXPECT_GT(di->intensity_cd(90, 40), 2.5 * di->intensity_cd(270, 40));
    expect_far_field(std::move(src_i), *di, axis, up, 300'000);
    // From a disc opening: positions spread, directions (so the far field) unchanged.
    expect_far_field(make_photometric_source(dl, vec3(1, 2, 3), axis, up, {photometric_opening::disc, 10.0, 0.0}, "b.ldt"),
                     *dl, axis, up, 300'000);
  }
}

// Openings: positions uniform over a disc or rectangle perpendicular to the axis, the rect's
// width along C90 (up x axis) and its height along up.
TEST(ies_source, openings_spread_positions_over_the_disc_or_rect) {
  const auto d = std::make_shared<photometric_distribution>(read_ies(ies_text({0.0}, gammas, round_fn), "r.ies"));
  const vec3 p(5, 6, 7), axis = -vec3::UnitZ(), up = vec3::UnitX();
  const vec3 c90 = up.cross(axis);  // +y
  const auto rect = make_photometric_source(d, p, axis, up, {photometric_opening::rect, 8.0, 2.0}, "r");
  const auto disc = make_photometric_source(d, p, axis, up, {photometric_opening::disc, 6.0, 0.0}, "d");
  const auto point = make_photometric_source(d, p, axis, up, {}, "p");
  pcg32 rng(test::test_seed(), 3);
  test::grid_histogram hr(10, 10), hd(10, 10);
  for (int k = 0; k < 200'000; ++k) {
    const vec3 q = rect->sample(rng).position - p;
    ASSERT_NEAR(q.dot(axis), 0.0, 1e-12);
    hr.add(q.dot(c90) / 8.0 + 0.5, q.dot(up) / 2.0 + 0.5);
    const vec3 e = disc->sample(rng).position - p;
    ASSERT_LE(e.norm(), 3.0 + 1e-12);
    hd.add(e.squaredNorm() / 9.0, test::azimuth_fraction(e, axis));  // uniform for a uniform disc
    ASSERT_EQ(point->sample(rng).position, p);
  }
  EXPECT_EQ(hr.outside, 0u);
  EXPECT_GT(hr.uniform_test().p, test::false_alarm) << hr.uniform_test().summary;
  EXPECT_GT(hd.uniform_test().p, test::false_alarm) << hd.uniform_test().summary;
  EXPECT_EQ(rect->glyph().outline.size(), 4u);
  EXPECT_EQ(point->luminance_cd_m2(), 0.0);  // not seen by eye paths
  source::emitter_sample es;
  EXPECT_FALSE(point->sample_emitter_at(0.5, 0.5, es));
}

// The files' own opening: IES width/length (metres, feet), round when negative; EULUMDAT
// luminous area (mm), round when the width is 0.
TEST(ies_source, luminous_opening_from_the_files) {
  const std::vector<double> c = {0.0};
  const photometric_table m = read_ies(ies_text(c, gammas, round_fn, -1, 1, "2 0.03 0.05 0"), "m.ies");
  EXPECT_EQ(m.opening.shape, luminous_opening::rect);
  EXPECT_NEAR(m.opening.width_mm, 30.0, 1e-9);
  EXPECT_NEAR(m.opening.length_mm, 50.0, 1e-9);
  const photometric_table ft = read_ies(ies_text(c, gammas, round_fn, -1, 1, "1 -0.5 -0.5 0.1"), "f.ies");
  EXPECT_EQ(ft.opening.shape, luminous_opening::disc);
  EXPECT_NEAR(ft.opening.width_mm, 152.4, 1e-9);
  EXPECT_EQ(read_ies(ies_text(c, gammas, round_fn), "p.ies").opening.shape, luminous_opening::point);
  EXPECT_EQ(read_ies(ies_text(c, gammas, round_fn, -1, 1, "2 -0.2 -0.1 0"), "e.ies").opening.shape,
            luminous_opening::other);  // elliptical
  std::vector<double> dims = {100, 0, 20, 80, 0, 0, 0, 0, 0};
  EXPECT_EQ(read_ldt(ldt_text(1, 1, gammas, round_fn, 1000, 1, dims), "d.ldt").opening.shape, luminous_opening::disc);
  dims = {100, 50, 20, 90, 40, 0, 0, 0, 0};
  const photometric_table r = read_ldt(ldt_text(1, 1, gammas, round_fn, 1000, 1, dims), "r.ldt");
  EXPECT_EQ(r.opening.shape, luminous_opening::rect);
  EXPECT_EQ(r.opening.width_mm, 40.0);
  EXPECT_EQ(r.opening.length_mm, 90.0);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const photometric_error& e) {
    return e.what();
  }
  return "";
}

// Each malformed file names the file, the line and the field.
TEST(ies_source, malformed_files_name_file_line_and_field) {
  const std::vector<double> c = steps(0, 90, 45), g = {0, 45, 90};
  const std::string good = ies_text(c, g, quad_fn);  // line 5: the counts, 7: gammas, 8: C, 9-11: candela
  ASSERT_EQ(error_of([&] { read_ies(good, "t.ies"); }), "");
  const auto with_line = [&](int n, const std::string& l) {
    std::string s;
    size_t start = 0;
    for (int k = 1; start < good.size(); ++k) {
      const size_t e = good.find('\n', start);
      s += (k == n ? l : good.substr(start, e - start)) + "\n";
      start = e + 1;
    }
    return s;
  };
  EXPECT_EQ(error_of([&] { read_ies(with_line(7, "0 45 4x5"), "t.ies"); }),
            "t.ies:7: the vertical angles: not a number: '4x5'");
  EXPECT_NE(error_of([&] { read_ies(with_line(7, "0 50 45"), "t.ies"); }).find("t.ies:7: vertical angles (type C) must ascend"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ies(with_line(8, "0 60 45"), "t.ies"); }).find("t.ies:8: horizontal angles must ascend"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ies(with_line(8, "0 45 120"), "t.ies"); }).find("t.ies:8: horizontal angles 0"),
            std::string::npos);  // 0-120: no symmetry
  EXPECT_NE(error_of([&] { read_ies(with_line(11, "1 2 3 4"), "t.ies"); }).find("t.ies:11: numbers after the 9 candela values"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ies(with_line(11, "1 2"), "t.ies"); }).find("t.ies:11: ends before the candela values"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ies(with_line(5, "1 -1 1 3 3 2 2 0 0 0"), "t.ies"); })
                .find("t.ies:5: photometric type 2 (type B) is not supported"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ies(with_line(5, "1 -1 1 3 2.5 1 2 0 0 0"), "t.ies"); })
                .find("t.ies:5: the number of horizontal angles must be an integer"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ies(with_line(4, "TILT=lamp.tlt"), "t.ies"); }).find("t.ies:4: TILT=lamp.tlt"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ies("IESNA:LM-63-2002\n1 2 3\n", "t.ies"); }).find("t.ies: no TILT= line"),
            std::string::npos);

  // EULUMDAT: line 3 is Isym, 4 Mc; the layout fixes every line.
  const std::string ldt = ldt_text(4, 8, g, quad_fn);
  ASSERT_EQ(error_of([&] { read_ldt(ldt, "t.ldt"); }), "");
  const auto ldt_line = [&](int n, const std::string& l) {
    std::string s;
    size_t start = 0;
    for (int k = 1; start < ldt.size(); ++k) {
      const size_t e = ldt.find("\r\n", start);
      s += (k == n ? l : ldt.substr(start, e - start)) + "\r\n";
      start = e + 2;
    }
    return s;
  };
  EXPECT_NE(error_of([&] { read_ldt(ldt_line(4, "6"), "t.ldt"); }).find("t.ldt:4: Mc = 6 does not suit symmetry 4"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ldt(ldt_line(3, "7"), "t.ldt"); }).find("t.ldt:3: the symmetry indicator Isym must be"),
            std::string::npos);
  // Line 42 + k: C angle k (one lamp set), so C3 (90 for Isym 4) is line 45; gammas 51-53.
  EXPECT_NE(error_of([&] { read_ldt(ldt_line(45, "80"), "t.ldt"); }).find("t.ldt:45: C angle 3 must be 90"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ldt(ldt_line(45, "30"), "t.ldt"); }).find("t.ldt:45: C angles must ascend"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ldt(ldt_line(52, "200"), "t.ldt"); }).find("t.ldt:52: gamma angles must lie in [0, 180]"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ldt(ldt_line(54, "1.2.3"), "t.ldt"); }).find("t.ldt:54: the intensities: not a number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_ldt(ldt + "5\r\n", "t.ldt"); }).find("lines after the 9 intensities"), std::string::npos);
  EXPECT_NE(error_of([&] { read_ldt(ldt.substr(0, ldt.size() - 6), "t.ldt"); }).find("ends before the intensities"),
            std::string::npos);
}

// cos^n emitters: the far field is (n + 1) Phi / (2 pi) cos^n gamma, so bin (C, [g0, g1])
// holds dC / (2 pi) (cos^(n+1) g0 - cos^(n+1) g1) of the flux; n = 0 is uniform.
TEST(ies_source, cos_n_emitters_have_cos_n_far_fields) {
  const vec3 n = vec3(1.0, -1.0, 2.0).normalized();
  for (double e : {0.0, 3.0, 20.0}) {
    SCOPED_TRACE(e);
    for (int shape = 0; shape < 2; ++shape) {
      scene s;
      emitter_profile p;
      p.exponent = e;
      if (shape == 0) s.add_source(make_lambertian_disc(5.0, vec3(1, 2, 3), n, 2.0, p));
      else s.add_source(make_lambertian_rect(5.0, vec3(1, 2, 3), n, vec3(0, 0, 1), 3.0, 1.0, p));
      EXPECT_EQ(s.sources()[0]->luminance_cd_m2(), 0.0);  // angle-dependent: not seen by eye paths
      s.add_far_field(make_far_field(8, 36, n, vec3(0, 0, 1)));
      s.commit();
      const uint64_t N = 200'000;
      trace_settings st;
      st.photons = N;
      st.seed = test::test_seed() + uint64_t(10 * e) + shape;
      const trace_result r = trace_photons(s, st);
      std::vector<uint64_t> obs;
      std::vector<double> expected;
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 18; ++j) {  // the front hemisphere
          const double g0 = deg_to_rad(5.0 * j), g1 = deg_to_rad(5.0 * (j + 1));
          obs.push_back(r.far_fields[0].cell_total(i * 36 + j));
          expected.push_back(double(N) / 8.0 * (std::pow(std::cos(g0), e + 1) - std::pow(std::cos(g1), e + 1)));
        }
      uint64_t front = 0;
      for (uint64_t o : obs) front += o;
      EXPECT_EQ(front, N) << "light behind the emitter";
      const test::chi_square_result c = test::chi_square(obs, expected);
      EXPECT_GT(c.p, test::false_alarm) << c.summary;
    }
  }
}

// A tabulated profile: the far field of I(theta) ~ r(theta), linear in angle, 0 past 70 deg.
TEST(ies_source, intensity_profile_is_reproduced) {
  emitter_profile p;
  p.table = {{0, 1.0}, {20, 1.6}, {45, 0.3}, {70, 0.0}};
  const auto r = [&](double t) {
    for (size_t k = 0; k + 1 < p.table.size(); ++k)
      if (t <= p.table[k + 1][0])
        return p.table[k][1] + (p.table[k + 1][1] - p.table[k][1]) * (t - p.table[k][0]) / (p.table[k + 1][0] - p.table[k][0]);
    return 0.0;
  };
  // Each 5-degree ring's share, by a fine midpoint sum.
  std::vector<double> ring(18, 0.0);
  double total = 0.0;
  for (int k = 0; k < 90000; ++k) {
    const double t = 90.0 * (k + 0.5) / 90000;
    const double w = r(t) * std::sin(deg_to_rad(t));
    ring[size_t(t / 5.0)] += w;
    total += w;
  }
  const vec3 n = vec3(0.2, 0.5, -1.0).normalized();
  scene s;
  s.add_source(make_lambertian_disc(2.0, vec3::Zero(), n, 1.0, p));
  s.add_far_field(make_far_field(6, 36, n, vec3(1, 0, 0)));
  s.commit();
  const uint64_t N = 200'000;
  trace_settings st;
  st.photons = N;
  st.seed = test::test_seed();
  const trace_result res = trace_photons(s, st);
  std::vector<uint64_t> obs;
  std::vector<double> expected;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 14; ++j) {  // beyond 70 deg: nothing
      obs.push_back(res.far_fields[0].cell_total(i * 36 + j));
      expected.push_back(double(N) / 6.0 * ring[size_t(j)] / total);
    }
  uint64_t inside = 0;
  for (uint64_t o : obs) inside += o;
  EXPECT_EQ(inside, N);
  const test::chi_square_result c = test::chi_square(obs, expected);
  EXPECT_GT(c.p, test::false_alarm) << c.summary;

  emitter_profile bad;
  bad.table = {{5, 1.0}, {10, 1.0}};
  EXPECT_THROW(make_lambertian_disc(1.0, vec3::Zero(), n, 1.0, bad), std::invalid_argument);
  bad.table = {{0, 1.0}, {95, 1.0}};
  EXPECT_THROW(make_lambertian_disc(1.0, vec3::Zero(), n, 1.0, bad), std::invalid_argument);
  bad.table = {{0, 0.0}, {30, 0.0}};
  EXPECT_THROW(make_lambertian_disc(1.0, vec3::Zero(), n, 1.0, bad), std::invalid_argument);
}

// n = 1 (given or default) draws the photons the Lambertian sources always drew: position from
// two uniforms, then sample_cosine_hemisphere of the next two (the golden tests rely on it).
TEST(ies_source, exponent_one_keeps_lambertian_photons_bit_for_bit) {
  const vec3 c(3, -7, 11), n = vec3(1, -2, 0.5).normalized(), up(0, 0, 1);
  emitter_profile one;
  one.exponent = 1.0;
  const auto disc = make_lambertian_disc(4.0, c, n, 2.5, one);
  const auto rect = make_lambertian_rect(4.0, c, n, up, 3.0, 2.0, one);
  pcg32 a(5, 6), b(5, 6), x(7, 8), y(7, 8);
  const frame fd(n), fr(n, up);
  for (int k = 0; k < 2000; ++k) {
    const emission e = disc->sample(a);
    const double u1 = b.uniform(), u2 = b.uniform();
    const Eigen::Vector2d q = sample_uniform_disc(u1, u2) * 2.5;
    const double u3 = b.uniform(), u4 = b.uniform();
    ASSERT_EQ(e.position, vec3(c + fd.s * q.x() + fd.t * q.y()));
    ASSERT_EQ(e.direction, vec3(fd.to_world(sample_cosine_hemisphere(u3, u4)).normalized()));
    const emission f = rect->sample(x);
    const double px = (y.uniform() - 0.5) * 3.0, py = (y.uniform() - 0.5) * 2.0;
    const double v3 = y.uniform(), v4 = y.uniform();
    ASSERT_EQ(f.position, vec3(c + fr.s * px + fr.t * py));
    ASSERT_EQ(f.direction, vec3(fr.to_world(sample_cosine_hemisphere(v3, v4)).normalized()));
  }
  EXPECT_GT(disc->luminance_cd_m2(), 0.0);  // Lambertian: still seen by cameras
  EXPECT_DOUBLE_EQ(rect->luminance_cd_m2(), 4.0 / (pi * 6.0 * 1e-6));
}

}  // namespace
}  // namespace lg
