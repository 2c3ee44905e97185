// Forward-tracer cell statistics (analysis/detector_stats.h) against exact answers: the per-cell
// stderr_lux of a point source over a floor, calibrated over thousands of cells (the median of
// |standardised error| against Student t), and the error bound as the Student-t interval.
#include "analysis/detector_stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/scene.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

// Solid angle of the rectangle [0, x] x [0, y] of a plane seen from the height h over its
// corner at the origin (signed in x and y).
double corner_solid_angle(double x, double y, double h) {
  return std::atan(x * y / (h * std::sqrt(x * x + y * y + h * h)));
}

// Student t density with n degrees of freedom.
double t_pdf(double t, int n) {
  return std::exp(std::lgamma(0.5 * (n + 1)) - std::lgamma(0.5 * n)) / std::sqrt(n * pi) *
         std::pow(1.0 + t * t / n, -0.5 * (n + 1));
}

TEST(detector_stats, cell_stderr_is_calibrated_over_thousands_of_cells) {
  // 64 x 64 cells of 4 mm under a point source 200 mm above the centre (cos^3 falloff to 0.4
  // at the corners). A cell's 16 batch counts are Poisson with means of 2-8, and then
  // u = (E - exact) / stderr_lux has nearly the median of |t_15| (simulated: 0.690-0.696 for
  // Poisson means 1-50 per batch, against 0.6912): the median is insensitive to the t tails and
  // to the skew of small counts, and over K = 4096 cells it pins the scale of stderr_lux to
  // about +-8 % (x0.8 gives a median of 0.864, x1.25 one of 0.553).
  irradiance_detector d;
  d.id = "floor";
  d.width = d.height = 256.0;
  d.nx = d.ny = 64;
  const double flux = 100.0, h = 200.0;
  scene s;
  s.add_detector(d);
  s.add_source(make_point_source(flux, vec3(0, 0, h)));
  s.commit();
  trace_settings st;
  st.photons = 4'000'000;
  st.seed = test::test_seed();
  st.threads = 2;
  const trace_result r = trace_photons(s, st);
  const detector_stats ds = reduce_detector(d, r.detectors[0], r, flux);
  ASSERT_EQ(r.batches, 16);
  const double cw = d.width / d.nx, ch = d.height / d.ny, cell_m2 = 1e-6 * cw * ch;
  std::vector<double> u, ue;
  double min_count = HUGE_VAL;
  const double t975 = 2.131449545559323;  // Student t_{0.975, 15}: the 95 % bound of 16 batches
  for (int iy = 0; iy < d.ny; ++iy)
    for (int ix = 0; ix < d.nx; ++ix) {
      const double x0 = d.cell_x(ix) - 0.5 * cw, x1 = x0 + cw, y0 = d.cell_y(iy) - 0.5 * ch, y1 = y0 + ch;
      const double omega = corner_solid_angle(x1, y1, h) - corner_solid_angle(x0, y1, h) -
                           corner_solid_angle(x1, y0, h) + corner_solid_angle(x0, y0, h);
      const double exact = flux * omega / (4.0 * pi) / cell_m2;
      const estimate& e = ds.cell_lux[size_t(iy) * d.nx + ix];
      ASSERT_GT(e.stderr_, 0.0);
      u.push_back(std::abs(e.value - exact) / e.stderr_);
      // The bound is the Student-t interval: error / t_{0.975,15} is the standard error.
      EXPECT_NEAR(e.error, t975 * e.stderr_, 1e-9 * e.error) << "cell " << ix << ", " << iy;
      min_count = std::min(min_count, double(r.detectors[0].cell_total(iy * d.nx + ix)));
    }
  const size_t K = u.size();
  std::nth_element(u.begin(), u.begin() + K / 2, u.end());
  const double med = u[K / 2];
  const double m15 = 0.6911969;  // median of |t_15|
  const double f = 2.0 * t_pdf(m15, 15);
  const double tol = test::z_bound(1) / (2.0 * f * std::sqrt(double(K)));
  std::printf("  median |u| %.4f over %zu cells (t15: %.4f +- %.4f), dimmest cell %g photons\n", med, K, m15, tol, min_count);
  EXPECT_NEAR(med, m15, tol);
}

}  // namespace
}  // namespace lg
