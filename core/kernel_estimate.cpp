#include "core/kernel_estimate.h"

#include <algorithm>

#include "core/math.h"

namespace lg {

void kernel_tally::accumulate_bins(const double bin[kernel_levels][kernel_levels]) {
  for (int J = 0; J < kernel_levels; ++J)
    for (int K = 0; K < kernel_levels; ++K) {
      double s = 0.0;
      for (int j = 0; j <= J; ++j)
        for (int k = 0; k <= K; ++k) s += bin[j][k];
      c[J][K] = s;
    }
}

void kernel_tally::set_measures(const double area[kernel_levels], bool cone) {
  const double a1 = area[1] > 0.0 ? area[1] : 1.0;
  for (int J = 0; J < kernel_levels; ++J)
    for (int K = 0; K < kernel_levels; ++K)
      m[J][K] = area[J] / a1 * (cone ? kernel_level_factor(K) : 1.0);
}

void kernel_state::save(double* o) const {
  const double v[size] = {r2, s, initialized, as, bs, vs, aa, ba, va, counts, measure, passes,
                          order[0], order[1], order[2], order[3], order[4], order[5], order[6], order[7]};
  std::copy(v, v + size, o);
}

void kernel_state::load(const double* i) {
  r2 = i[0], s = i[1], initialized = i[2], as = i[3], bs = i[4], vs = i[5];
  aa = i[6], ba = i[7], va = i[8], counts = i[9], measure = i[10], passes = i[11];
  std::copy(i + 12, i + 20, order);
  classic_n = counts;  // the classic rule accumulates alpha * M in counts (see classic_kernel)
}

void kernel_state::add_differences(int dim, double outer, double inner) {
  order[4 * dim] += outer;
  order[4 * dim + 1] += outer * outer;
  order[4 * dim + 2] += inner;
  order[4 * dim + 3] += inner * inner;
}

double kernel_state::bias_factor(int dim) const {
  const double so = order[4 * dim], so2 = order[4 * dim + 1], si = order[4 * dim + 2], si2 = order[4 * dim + 3];
  // Both differences significant (2 sigma of their sums) and of one sign: their ratio is 2^q.
  if (!(std::abs(si) > 2.0 * std::sqrt(si2)) || !(std::abs(so) > 2.0 * std::sqrt(so2)) || so * si <= 0.0)
    return so * si < 0.0 && std::abs(si) > 2.0 * std::sqrt(si2) ? 1.0 / (std::sqrt(2.0) - 1.0) : 1.0;
  const double q = std::clamp(std::log2(so / si), 0.5, 1.5);
  return 1.0 / (std::pow(2.0, q) - 1.0);
}

namespace {

// A coefficient from its estimate and noise: the square estimated without its noise bias
// (rho^2 - var, at least 0, as Lepski-type bandwidth selection keeps growing a kernel while
// its bias is insignificant) plus a sixteenth of the noise, so an undetectable bias still
// counts a little and kernels grow steadily rather than jump.
double significant(double a, double b, double v) {
  if (!(b > 0.0)) return 0.0;
  const double rho = a / b, var = v / (b * b);
  return std::sqrt(std::max(0.0, rho * rho - var) + var / 16.0);
}

// argmin over x in [lo, hi] of (A x + C)^2 + K / x (A, C, K >= 0): the root of the increasing
// h(x) = 2 A^2 x^3 + 2 A C x^2 - K, by Newton steps from above (h is convex for x > 0, so they
// descend monotonically onto the root).
double minimise_1d(double A, double C, double K, double lo, double hi) {
  if (hi <= lo) return hi;
  const auto h = [&](double x) { return 2.0 * A * A * x * x * x + 2.0 * A * C * x * x - K; };
  if (h(hi) <= 0.0) return hi;
  if (h(lo) >= 0.0) return lo;
  double x = hi;
  for (int i = 0; i < 40; ++i) {
    const double d = 6.0 * A * A * x * x + 4.0 * A * C * x;
    const double next = x - h(x) / d;
    if (!(next < x) || next <= lo) break;
    if (x - next < 1e-9 * x) {
      x = next;
      break;
    }
    x = next;
  }
  return std::max(x, lo);
}

}  // namespace

kernel_bias_model bias_model(const kernel_state& k, bool cone) {
  kernel_bias_model m;
  m.rho_s = significant(k.as, k.bs, k.vs);
  if (cone) m.rho_a = significant(k.aa, k.ba, k.va);
  m.density = k.measure > 0.0 ? k.counts / k.measure : 0.0;
  return m;
}

void adapt_kernel(kernel_state& k, const kernel_tally& t, bool cone, int pass_count,
                  const kernel_limits& lim) {
  const int top = kernel_levels - 1;
  const int K1 = cone ? 1 : top;
  const double c11 = t.c[1][K1], c21 = t.c[2][K1];
  // Outer estimate minus middle one, in photons of the middle kernel: its expectation is the
  // middle kernel's bias (clipping at surface edges is in the measures, not in the bias).
  const double m21 = t.m[2][K1] > 0.0 ? t.m[2][K1] / t.m[1][K1] : 2.0;
  const double ring = c21 - c11;
  k.as += (c21 / m21 - c11) * k.r2;
  k.bs += c11 * k.r2 * k.r2;
  k.vs += (ring / (m21 * m21) + c11 * (1.0 - 1.0 / m21) * (1.0 - 1.0 / m21)) * k.r2 * k.r2;
  if (cone) {
    const double c12 = t.c[1][2], shell = c12 - c11;
    k.aa += (0.5 * c12 - c11) * k.s;
    k.ba += c11 * k.s * k.s;
    k.va += (0.25 * shell + 0.25 * c11) * k.s * k.s;
  }
  k.counts += c11;
  k.measure += (cone ? k.r2 * k.s : k.r2) * t.clip;
  k.passes += 1.0;

  const double P = double(pass_count) + 1.0;
  const double env = std::pow(P, -1.0 / 6.0);
  // A disc that already covers most of its patch (the next larger one adds under 80 % of the
  // unclipped factor 2) gains few photons by growing, but costs lookups: it stops growing.
  const double grow = m21 < 1.6 ? 1.0 : 2.0;
  const double x_hi = std::max(lim.r2_min, std::min(grow * k.r2, lim.r2_max * env));
  const double x_lo = std::min(x_hi, std::max(lim.r2_min, 0.5 * k.r2));
  const kernel_bias_model m = bias_model(k, cone);
  if (!cone) {
    k.r2 = m.density > 0.0 ? minimise_1d(m.rho_s, 0.0, 1.0 / (P * m.density), x_lo, x_hi) : x_hi;
    return;
  }
  const double y_hi = std::max(lim.s_min, std::min(2.0 * k.s, lim.s_max * env));
  const double y_lo = std::min(y_hi, std::max(lim.s_min, 0.5 * k.s));
  if (!(m.density > 0.0)) {
    k.r2 = x_hi;
    k.s = y_hi;
    return;
  }
  // Alternating exact minimisation of (A x + B y)^2 + K / (x y) over the box.
  const double K = 1.0 / (P * m.density);
  double x = std::clamp(k.r2, x_lo, x_hi), y = std::clamp(k.s, y_lo, y_hi);
  for (int it = 0; it < 4; ++it) {
    x = minimise_1d(m.rho_s, m.rho_a * y, K / y, x_lo, x_hi);
    y = minimise_1d(m.rho_a, m.rho_s * x, K / x, y_lo, y_hi);
  }
  k.r2 = x;
  k.s = y;
}

void classic_kernel(kernel_state& k, const kernel_tally& t, bool cone, double alpha) {
  const int top = kernel_levels - 1;
  const double M = cone ? t.c[1][1] : t.c[1][top];
  k.passes += 1.0;
  k.measure += (cone ? k.r2 * k.s : k.r2) * t.clip;
  if (M <= 0.0) return;
  const double f = (k.classic_n + alpha * M) / (k.classic_n + M);
  if (cone) {
    k.r2 *= std::sqrt(f);
    k.s *= std::sqrt(f);
  } else {
    k.r2 *= f;
  }
  k.classic_n += alpha * M;
  k.counts = k.classic_n;
}

double disc_rect_overlap(double x, double y, double r, double x0, double x1, double y0, double y1) {
  if (x - r >= x0 && x + r <= x1 && y - r >= y0 && y + r <= y1) return pi * r * r;
  // Integrate the clipped chord over u with x' = x + r sin u: the substitution removes the
  // square-root end singularities, so composite Simpson converges fast.
  const double ua = std::asin(std::clamp((x0 - x) / r, -1.0, 1.0));
  const double ub = std::asin(std::clamp((x1 - x) / r, -1.0, 1.0));
  if (ub <= ua) return 0.0;
  const int n = 512;
  const double h = (ub - ua) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double u = ua + i * h;
    const double c = std::cos(u);
    const double half = r * c;
    const double chord = std::max(0.0, std::min(y1, y + half) - std::max(y0, y - half));
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * chord * r * c;
  }
  return sum * h / 3.0;
}

}  // namespace lg
