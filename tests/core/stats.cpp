#include "tests/core/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "core/rng.h"

namespace lg::test {

double gamma_q(double a, double x) {
  if (a <= 0.0 || x < 0.0) throw std::invalid_argument("gamma_q: bad arguments");
  if (x == 0.0) return 1.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // Series for P(a, x) (Numerical Recipes gser).
    double ap = a, sum = 1.0 / a, del = sum;
    for (int n = 0; n < 100000; ++n) {
      ap += 1.0;
      del *= x / ap;
      sum += del;
      if (std::abs(del) < std::abs(sum) * 1e-15) break;
    }
    return 1.0 - sum * std::exp(log_prefactor);
  }
  // Continued fraction for Q(a, x), modified Lentz (Numerical Recipes gcf).
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return std::exp(log_prefactor) * h;
}

double chi_square_p_value(double chi2, int dof) {
  return gamma_q(0.5 * dof, 0.5 * chi2);
}

double normal_two_sided_quantile(double alpha) {
  // Bisection on erfc(z / sqrt 2) = alpha; erfc is monotonic and this is not performance critical.
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (std::erfc(mid / std::sqrt(2.0)) > alpha)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

double z_bound(int comparisons) {
  return normal_two_sided_quantile(false_alarm / comparisons);
}

double binomial_sigma(double p, uint64_t n) {
  return std::sqrt(p * (1.0 - p) / double(n));
}

chi_square_result chi_square(const std::vector<uint64_t>& observed,
                             const std::vector<double>& expected) {
  if (observed.size() != expected.size()) throw std::invalid_argument("chi_square: size mismatch");
  chi_square_result r;
  double pooled_o = 0.0, pooled_e = 0.0, worst = 0.0;
  size_t worst_bin = 0;
  int bins = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    const double o = double(observed[i]), e = expected[i];
    if (e < 5.0) {
      pooled_o += o;
      pooled_e += e;
      continue;
    }
    const double term = (o - e) * (o - e) / e;
    if (term > worst) worst = term, worst_bin = i;
    r.chi2 += term;
    ++bins;
  }
  if (pooled_e > 0.0) {
    r.chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
    ++bins;
  }
  r.dof = bins - 1;
  r.p = r.dof > 0 ? chi_square_p_value(r.chi2, r.dof) : 1.0;
  std::ostringstream s;
  s << "chi2 = " << r.chi2 << " for " << r.dof << " dof, p = " << r.p << "; worst bin " << worst_bin
    << " (observed " << observed[worst_bin] << ", expected " << expected[worst_bin] << ")";
  r.summary = s.str();
  return r;
}

void grid_histogram::add(double u, double v) {
  if (!(u >= 0.0 && u <= 1.0 && v >= 0.0 && v <= 1.0)) {
    ++outside;
    return;
  }
  const int iu = std::min(nu - 1, int(u * nu)), iv = std::min(nv - 1, int(v * nv));
  ++counts[size_t(iv) * nu + iu];
}

chi_square_result grid_histogram::uniform_test() const {
  uint64_t n = outside;
  for (uint64_t c : counts) n += c;
  std::vector<uint64_t> o = counts;
  std::vector<double> e(counts.size(), double(n) / double(counts.size()));
  // Samples outside the domain form one extra bin with expectation zero: any of them fails.
  if (outside) {
    o.push_back(outside);
    e.push_back(0.0);
  }
  chi_square_result r = chi_square(o, e);
  if (outside) {
    r.p = 0.0;
    r.summary += "; " + std::to_string(outside) + " samples outside the domain";
  }
  return r;
}

double azimuth_fraction(const vec3& v, const vec3& n) {
  // Any fixed orthonormal pair perpendicular to n will do: uniformity does not depend on it.
  const vec3 a = std::abs(n.x()) < 0.9 ? vec3::UnitX() : vec3::UnitY();
  const vec3 s = (a - n * n.dot(a)).normalized(), t = n.cross(s);
  const double phi = std::atan2(v.dot(t), v.dot(s));
  const double f = (phi + pi) / (2.0 * pi);
  return f >= 1.0 ? 0.0 : f;
}

uint64_t test_seed() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "";
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  if (const char* extra = std::getenv("LIGHTGUIDE_TEST_SEED"))
    h = hash_combine(h, std::strtoull(extra, nullptr, 10));
  return mix64(h);
}


double rect_solid_angle(double x0, double x1, double y0, double y1, double h) {
  const auto corner = [h](double x, double y) {
    return std::atan(x * y / (h * std::sqrt(h * h + x * x + y * y)));
  };
  return corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0);
}

irradiance_detector square_floor(double side, int n) {
  irradiance_detector d;
  d.id = "floor";
  d.width = d.height = side;
  d.nx = d.ny = n;
  return d;
}

double point_source_cell_lux(const irradiance_detector& d, int k, double I, double h) {
  const double cw = d.width / d.nx, ch = d.height / d.ny;
  const double x0 = -0.5 * d.width + (k % d.nx) * cw, y0 = -0.5 * d.height + (k / d.nx) * ch;
  return I * rect_solid_angle(x0, x0 + cw, y0, y0 + ch, h) / (cw * ch * 1e-6);
}

}  // namespace lg::test
