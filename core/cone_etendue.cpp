#include "core/cone_etendue.h"

#include <array>
#include <cmath>

namespace lg {
namespace {

// Around the ring of directions at angle theta from v: the integral over phi of
// max(0, A + B cos phi) (A = a cos theta, B = b sin theta >= 0).
double ring(double A, double B) {
  if (A >= B) return 2.0 * pi * A;
  if (A <= -B) return 0.0;
  const double phi0 = std::acos(std::clamp(-A / B, -1.0, 1.0));
  return 2.0 * (A * phi0 + B * std::sin(phi0));
}

// 16-point Gauss-Legendre nodes and weights on [-1, 1] (the positive half).
constexpr std::array<double, 8> gl_x = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                        0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                        0.9445750230732326, 0.9894009349916499};
constexpr std::array<double, 8> gl_w = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                        0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                        0.0622535239386479, 0.0271524594117541};

template <class F>
double integrate(F&& f, double lo, double hi, int pieces) {
  double s = 0.0;
  const double h = (hi - lo) / pieces;
  for (int k = 0; k < pieces; ++k) {
    const double mid = lo + (k + 0.5) * h, half = 0.5 * h;
    for (size_t i = 0; i < gl_x.size(); ++i)
      s += gl_w[i] * half * (f(mid - half * gl_x[i]) + f(mid + half * gl_x[i]));
  }
  return s;
}

}  // namespace

double cone_projected_solid_angle(const vec3& n, const vec3& v, double alpha, bool both) {
  const double a = n.dot(v), b = std::sqrt(std::max(0.0, 1.0 - a * a));
  // Rings closer to v than its elevation above the horizon lie wholly on one side of it.
  const double elevation = std::atan2(std::abs(a), b);
  const double inner = std::min(alpha, elevation);
  const double closed = pi * std::sin(inner) * std::sin(inner) * a;  // signed: < 0 behind n
  double s = both ? std::abs(closed) : std::max(0.0, closed);
  if (alpha <= elevation || b == 0.0) return s;
  // The rings the horizon cuts: theta = elevation + (alpha - elevation) t^2, which smooths
  // the (theta - elevation)^(3/2) start of the cut for the quadrature.
  const double span = alpha - elevation;
  const auto f = [&](double t) {
    const double theta = elevation + span * t * t;
    const double A = a * std::cos(theta), B = b * std::sin(theta);
    return (ring(A, B) + (both ? ring(-A, B) : 0.0)) * std::sin(theta) * 2.0 * span * t;
  };
  return s + integrate(f, 0.0, 1.0, 16);
}

}  // namespace lg
