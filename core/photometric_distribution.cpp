#include "core/photometric_distribution.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/math.h"

namespace lg {
namespace {

// 8-point Gauss-Legendre on [-1, 1].
constexpr double gl_x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
constexpr double gl_w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// Index i with a[i] <= x <= a[i + 1] (a ascending, at least two entries, x inside).
size_t interval(const std::vector<double>& a, double x) {
  const size_t i = size_t(std::upper_bound(a.begin(), a.end(), x) - a.begin());
  return std::min(i == 0 ? 0 : i - 1, a.size() - 2);
}

std::string general_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

photometric_distribution::photometric_distribution(const photometric_table& in, double scale)
    : t_(expand_symmetry(in)) {
  if (!std::isfinite(scale) || !(scale > 0.0))
    throw std::invalid_argument("the intensity scale is " + general_text(scale) + " (it must be finite and > 0)");
  for (double& v : t_.candela) {
    v *= scale;
    // An infinite intensity would make every sample a rejection: sampling would never end.
    if (!std::isfinite(v))
      throw std::invalid_argument("the intensities times the scale " + general_text(scale) +
                                  " are beyond double precision");
  }
  const size_t nc = t_.c_deg.size(), ng = t_.gamma_deg.size();
  if (ng >= 2) {
    cdf_.reserve((nc - 1) * (ng - 1));
    for (size_t i = 0; i + 1 < nc; ++i)
      for (size_t j = 0; j + 1 < ng; ++j) {
        flux_ += cell_flux(i, j, t_.c_deg[i], t_.c_deg[i + 1], t_.gamma_deg[j], t_.gamma_deg[j + 1]);
        cdf_.push_back(flux_);
      }
  }
  if (!std::isfinite(flux_))
    throw std::invalid_argument("the intensities integrate to more flux than double precision holds");
  if (!(flux_ > 0.0))
    throw std::invalid_argument("the photometric table holds no flux (all intensities 0, or a single gamma angle)");
}

uint64_t photometric_distribution::memory_bytes(const photometric_table& t) {
  // expand_symmetry's planes: every mirror image of a stored plane, plus C0 and C360.
  const uint64_t nc = t.c_deg.size(), ng = t.gamma_deg.size();
  uint64_t planes = nc + 2;
  switch (t.symmetry) {
    case c_symmetry::none: break;
    case c_symmetry::rotational: planes = 2; break;
    case c_symmetry::quadrant: planes = 4 * nc + 2; break;
    case c_symmetry::bilateral_c0:
    case c_symmetry::bilateral_c90: planes = 2 * nc + 2; break;
  }
  // The expanded candela (and the copy expand_symmetry returns it through), the cdf, the
  // angle nodes.
  return 8 * (2 * planes * ng + planes * (ng > 0 ? ng - 1 : 0) + 4 * planes);
}

double photometric_distribution::intensity_cd(double c, double g) const {
  const std::vector<double>& ga = t_.gamma_deg;
  if (ga.size() < 2 || g < ga.front() || g > ga.back()) return 0.0;
  c = std::fmod(c, 360.0);
  if (c < 0.0) c += 360.0;
  const size_t i = interval(t_.c_deg, c), j = interval(ga, g);
  const double a = (c - t_.c_deg[i]) / (t_.c_deg[i + 1] - t_.c_deg[i]);
  const double b = (g - ga[j]) / (ga[j + 1] - ga[j]);
  return (1 - a) * ((1 - b) * t_.at(i, j) + b * t_.at(i, j + 1)) +
         a * ((1 - b) * t_.at(i + 1, j) + b * t_.at(i + 1, j + 1));
}

// The integral of the bilinear intensity of cell (i, j) times sin(gamma) over C in [ca, cb]
// and gamma in [ga, gb] (degrees, inside the cell).
double photometric_distribution::cell_flux(size_t i, size_t j, double ca, double cb, double ga,
                                           double gb) const {
  if (!(cb > ca) || !(gb > ga)) return 0.0;
  const double c0 = t_.c_deg[i], dc = t_.c_deg[i + 1] - c0;
  const double g0 = t_.gamma_deg[j], dg = t_.gamma_deg[j + 1] - g0;
  // Linear in a = (C - c0) / dc: the C integral is the mean weight of each side times the width.
  const double am = 0.5 * (ca + cb - 2.0 * c0) / dc;
  const double lo = (1 - am) * t_.at(i, j) + am * t_.at(i + 1, j);        // at gamma g0
  const double hi = (1 - am) * t_.at(i, j + 1) + am * t_.at(i + 1, j + 1);  // at gamma g1
  double s = 0.0;
  const double mid = 0.5 * (ga + gb), half = 0.5 * (gb - ga);
  for (int k = 0; k < 4; ++k)
    for (double x : {-gl_x[k], gl_x[k]}) {
      const double g = mid + half * x, b = (g - g0) / dg;
      s += gl_w[k] * ((1 - b) * lo + b * hi) * std::sin(deg_to_rad(g));
    }
  return deg_to_rad(cb - ca) * deg_to_rad(half) * s;
}

double photometric_distribution::flux_in(double c0, double c1, double g0, double g1) const {
  if (!(c1 > c0)) return 0.0;
  const double shift = std::floor(c0 / 360.0) * 360.0;
  c0 -= shift, c1 -= shift;  // c0 in [0, 360)
  if (c1 > 360.0 + 1e-12) return flux_in(c0, 360.0, g0, g1) + flux_in(0.0, c1 - 360.0, g0, g1);
  const std::vector<double>& c = t_.c_deg;
  const std::vector<double>& g = t_.gamma_deg;
  double sum = 0.0;
  for (size_t i = 0; i + 1 < c.size(); ++i)
    for (size_t j = 0; j + 1 < g.size(); ++j)
      sum += cell_flux(i, j, std::max(c0, c[i]), std::min(c1, c[i + 1]), std::max(g0, g[j]),
                       std::min(g1, g[j + 1]));
  return sum;
}

photometric_distribution::angles photometric_distribution::sample(pcg32& rng) const {
  const size_t ng = t_.gamma_deg.size() - 1;
  size_t k = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), rng.uniform() * flux_) - cdf_.begin());
  if (k >= cdf_.size()) {
    // u x flux rounded up to the total: the last cell that holds flux (one of zero flux would
    // reject every sample).
    k = cdf_.size() - 1;
    while (k > 0 && !(cdf_[k] > cdf_[k - 1])) --k;
  }
  const size_t i = k / ng, j = k % ng;
  const double c0 = deg_to_rad(t_.c_deg[i]), c1 = deg_to_rad(t_.c_deg[i + 1]);
  const double g0 = deg_to_rad(t_.gamma_deg[j]), g1 = deg_to_rad(t_.gamma_deg[j + 1]);
  const double i00 = t_.at(i, j), i10 = t_.at(i + 1, j), i01 = t_.at(i, j + 1), i11 = t_.at(i + 1, j + 1);
  const double top = std::max({i00, i10, i01, i11});
  const double cos0 = std::cos(g0), cos1 = std::cos(g1);
  // The cell has flux, so some corner is > 0 and finite (the constructor checks), and a try is
  // kept with probability at least about 1/8 (one bright corner at gamma's narrow end): 1000
  // tries all fail with probability below 1e-57. The bound is there so that no input can make
  // this loop endless; after it, the cell's brightest corner.
  for (int attempt = 0; attempt < max_sample_attempts; ++attempt) {
    const double c = c0 + rng.uniform() * (c1 - c0);
    const double g = std::acos(std::clamp(cos0 + rng.uniform() * (cos1 - cos0), -1.0, 1.0));
    const double a = (c - c0) / (c1 - c0), b = std::clamp((g - g0) / (g1 - g0), 0.0, 1.0);
    const double v = (1 - a) * ((1 - b) * i00 + b * i01) + a * ((1 - b) * i10 + b * i11);
    if (rng.uniform() * top < v) return {c, g};
  }
  return {top == i00 || top == i01 ? c0 : c1, top == i00 || top == i10 ? g0 : g1};
}

}  // namespace lg
