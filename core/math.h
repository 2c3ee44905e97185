// Small vector helpers on top of Eigen. Geometry is in millimetres; directions are unit vectors.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace lg {

using vec3 = Eigen::Vector3d;
using vec3f = Eigen::Vector3f;

inline constexpr double pi = std::numbers::pi;
inline constexpr double inv_pi = 1.0 / std::numbers::pi;

inline double deg_to_rad(double d) { return d * pi / 180.0; }
inline double rad_to_deg(double r) { return r * 180.0 / pi; }

// sqrt that tolerates tiny negative arguments from round-off (grazing angles).
inline double safe_sqrt(double x) { return std::sqrt(std::max(0.0, x)); }

// Orthonormal frame around a unit normal (Duff et al. 2017, branch-free, no NaN at poles).
struct frame {
  vec3 s, t, n;
  explicit frame(const vec3& normal) : n(normal) {
    const double sign = std::copysign(1.0, n.z());
    const double a = -1.0 / (sign + n.z());
    const double b = n.x() * n.y() * a;
    s = vec3(1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
    t = vec3(b, sign + n.y() * n.y() * a, -n.y());
  }
  frame(const vec3& normal, const vec3& up_hint) : n(normal) {
    t = (up_hint - n * n.dot(up_hint)).normalized();
    s = t.cross(n);
  }
  vec3 to_world(const vec3& v) const { return s * v.x() + t * v.y() + n * v.z(); }
  vec3 to_local(const vec3& v) const { return vec3(v.dot(s), v.dot(t), v.dot(n)); }
};

inline vec3 reflect(const vec3& d, const vec3& n) { return d - 2.0 * d.dot(n) * n; }

}  // namespace lg
