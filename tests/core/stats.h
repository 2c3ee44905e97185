// Statistics for Monte Carlo tests: every tolerance is derived from a false-alarm probability,
// never hand-picked. A test with m comparisons uses a Bonferroni bound, so each test function
// fails by chance with probability at most false_alarm.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/detector.h"
#include "core/math.h"

namespace lg::test {

// Family-wise false-alarm probability of one test (about a 4.4 sigma two-sided bound).
inline constexpr double false_alarm = 1e-5;

// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a).
double gamma_q(double a, double x);
// P(chi2_dof >= chi2).
double chi_square_p_value(double chi2, int dof);
// z with P(|Z| > z) = alpha for a standard normal Z.
double normal_two_sided_quantile(double alpha);
// Two-sided z bound for `comparisons` simultaneous tests (Bonferroni).
double z_bound(int comparisons = 1);
// Standard error of a fraction with success probability p over n trials.
double binomial_sigma(double p, uint64_t n);

struct chi_square_result {
  double chi2 = 0.0;
  int dof = 0;
  double p = 1.0;
  std::string summary;
};
// Pearson chi-square of observed counts against expected counts (same total). Bins with
// expected count below 5 are pooled so the chi-square approximation holds.
chi_square_result chi_square(const std::vector<uint64_t>& observed,
                             const std::vector<double>& expected);

// Counts of n samples on an nu x nv grid over [0,1)^2, from a map sample -> (u, v).
// Samples outside [0,1]^2 are counted in `outside`.
struct grid_histogram {
  int nu, nv;
  std::vector<uint64_t> counts;
  uint64_t outside = 0;
  grid_histogram(int nu_, int nv_) : nu(nu_), nv(nv_), counts(size_t(nu_) * nv_, 0) {}
  void add(double u, double v);
  // Chi-square against the uniform distribution on the grid.
  chi_square_result uniform_test() const;
};

// Azimuth around n of a direction or offset, mapped to [0, 1).
double azimuth_fraction(const vec3& v, const vec3& n);

// Solid angle of the rectangle [x0, x1] x [y0, y1] in the plane z = 0 seen from (0, 0, h): a
// point source of intensity I puts I times it on the rectangle (exact cell irradiance).
double rect_solid_angle(double x0, double x1, double y0, double y1, double h);

// A square irradiance detector "floor", side mm wide, of n x n cells, in the plane z = 0.
irradiance_detector square_floor(double side, int n);
// Exact mean irradiance (lux) of cell k of detector d under an isotropic point source of
// intensity I (cd) at height h above its centre: I x the cell's solid angle / its area.
double point_source_cell_lux(const irradiance_detector& d, int k, double I, double h);

// Seed for the current test: a hash of its full name, optionally mixed with the environment
// variable LIGHTGUIDE_TEST_SEED (to rerun the suite with other random numbers).
uint64_t test_seed();

}  // namespace lg::test
