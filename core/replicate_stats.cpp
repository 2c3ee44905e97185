#include "core/replicate_stats.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lg {

double normal_quantile(double p) {
  // Acklam's rational approximation (relative error < 1.2e-9), one Newton step on top.
  if (p <= 0.0) return -HUGE_VAL;
  if (p >= 1.0) return HUGE_VAL;
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p > 1.0 - 0.02425) {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  return x - e * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
}

namespace {

// P(T_dof <= t) through the regularised incomplete beta function (continued fraction).
double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double lbeta = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  const double front = std::exp(lbeta + a * std::log(x) + b * std::log1p(-x));
  if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - incomplete_beta(b, a, 1.0 - x);
  // Lentz's method for the continued fraction.
  const double tiny = 1e-300;
  double f = 1.0, c = 1.0, d = 0.0;
  for (int i = 0; i <= 400; ++i) {
    const int m = i / 2;
    double num;
    if (i == 0) num = 1.0;
    else if (i % 2 == 0) num = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
    else num = -((a + m) * (a + b + m) * x) / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
    d = 1.0 + num * d;
    d = std::abs(d) < tiny ? tiny : d;
    d = 1.0 / d;
    c = 1.0 + num / c;
    c = std::abs(c) < tiny ? tiny : c;
    const double cd = c * d;
    f *= cd;
    if (std::abs(1.0 - cd) < 1e-14) break;
  }
  return front * (f - 1.0) / a;
}

double student_t_cdf(double t, int dof) {
  const double x = dof / (dof + t * t);
  const double tail = 0.5 * incomplete_beta(0.5 * dof, 0.5, x);
  return t > 0.0 ? 1.0 - tail : tail;
}

}  // namespace

double student_t_quantile(double p, int dof) {
  if (dof < 1) return std::numeric_limits<double>::quiet_NaN();
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -student_t_quantile(1.0 - p, dof);
  // Bisection on the exact CDF: robust for every dof and cheap (called once per summary).
  double lo = 0.0, hi = 1.0;
  while (student_t_cdf(hi, dof) < p && hi < 1e12) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

estimate_summary summarize_replicates(const std::vector<double>& v, const std::vector<double>& b,
                                      double confidence, const std::vector<double>& weights) {
  estimate_summary s;
  const size_t n = v.size();
  s.replicates = int(n);
  if (n == 0) return s;
  const auto W = [&](size_t r) { return weights.empty() ? 1.0 : weights[r]; };
  double sw = 0.0, mv = 0.0, mb = 0.0;
  for (size_t r = 0; r < n; ++r) sw += W(r), mv += W(r) * v[r], mb += W(r) * b[r];
  mv /= sw;
  mb /= sw;
  s.value = mv;
  s.bias = mb;
  if (n < 2) {
    s.stderr_ = s.error = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double ssv = 0.0, ssc = 0.0;
  for (size_t r = 0; r < n; ++r) {
    ssv += W(r) * (v[r] - mv) * (v[r] - mv);
    const double c = (v[r] - b[r]) - (mv - mb);
    ssc += W(r) * c * c;
  }
  const double dof = double(n) - 1.0;
  s.stderr_ = std::sqrt(ssv / (dof * sw));
  const double corrected = std::sqrt(ssc / (dof * sw));
  s.error = std::abs(mb) + student_t_quantile(0.5 + 0.5 * confidence, int(n) - 1) * corrected;
  return s;
}

estimate_summary unbiased_summary(double value, double stderr_, int dof, double confidence) {
  estimate_summary s;
  s.value = value;
  s.stderr_ = stderr_;
  s.replicates = dof + 1;
  s.error = dof >= 1 ? student_t_quantile(0.5 + 0.5 * confidence, dof) * stderr_
                     : std::numeric_limits<double>::quiet_NaN();
  return s;
}

replicate_stats::replicate_stats(size_t quantities, int replicates, std::vector<size_t> group_starts)
    : quantities_(quantities), replicates_(replicates), group_starts_(std::move(group_starts)),
      sums_(quantities * size_t(replicates) * 2, 0.0),
      passes_(group_starts_.size() * size_t(replicates), 0.0), weight_(group_starts_.size(), 1.0) {
  if (replicates < 1) throw std::invalid_argument("replicate_stats: at least one replicate");
  if (group_starts_.empty() || group_starts_[0] != 0)
    throw std::invalid_argument("replicate_stats: groups must start at quantity 0");
}

void replicate_stats::replicate_means(size_t q, std::vector<double>& v, std::vector<double>& b,
                                      std::vector<double>* w) const {
  v.clear();
  b.clear();
  if (w) w->clear();
  const double* passes = &passes_[group_of(q) * size_t(replicates_)];
  for (int r = 0; r < replicates_; ++r) {
    const double n = passes[r];
    if (n == 0.0) continue;
    if (w) w->push_back(n);
    v.push_back(sums_[(q * size_t(replicates_) + size_t(r)) * 2] / n);
    b.push_back(sums_[(q * size_t(replicates_) + size_t(r)) * 2 + 1] / n);
  }
}

estimate_summary replicate_stats::summary(size_t q, double confidence) const {
  std::vector<double> v, b, w;
  replicate_means(q, v, b, &w);
  return summarize_replicates(v, b, confidence, w);
}

double replicate_stats::mean(size_t q) const {
  double sum = 0.0, n = 0.0;
  const double* passes = &passes_[group_of(q) * size_t(replicates_)];
  for (int r = 0; r < replicates_; ++r) {
    sum += sums_[(q * size_t(replicates_) + size_t(r)) * 2];
    n += passes[r];
  }
  return n > 0.0 ? sum / n : 0.0;
}

double replicate_stats::effective_variance(size_t q) const {
  std::vector<double> v, b, w;
  replicate_means(q, v, b, &w);
  if (v.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double m = 0.0, sw = 0.0;
  for (size_t r = 0; r < v.size(); ++r) m += w[r] * v[r], sw += w[r];
  m /= sw;
  double ss = 0.0;
  for (size_t r = 0; r < v.size(); ++r) ss += w[r] * (v[r] - m) * (v[r] - m);
  return ss / double(v.size() - 1);  // per unit weight (one pass of weight 1)
}

std::vector<double> replicate_stats::state() const {
  std::vector<double> s = passes_;
  s.insert(s.end(), sums_.begin(), sums_.end());
  return s;
}

void replicate_stats::restore(const std::vector<double>& s) {
  if (s.size() != passes_.size() + sums_.size())
    throw std::invalid_argument("checkpoint statistics hold " + std::to_string(s.size()) +
                                " numbers, this run needs " +
                                std::to_string(passes_.size() + sums_.size()));
  // Pass counts become ints and every sum a mean: a damaged or crafted state must not reach them.
  for (size_t i = 0; i < s.size(); ++i)
    if (!std::isfinite(s[i]) || (i < passes_.size() && (s[i] < 0.0 || s[i] > 1e9)))
      throw std::invalid_argument("checkpoint statistics hold an impossible value");
  std::copy(s.begin(), s.begin() + long(passes_.size()), passes_.begin());
  std::copy(s.begin() + long(passes_.size()), s.end(), sums_.begin());
}

}  // namespace lg
