#include "core/receiver_layout.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>

namespace lg {
namespace {

using polygon = std::vector<vec3>;

// The part of polygon p with n . v >= c (Sutherland-Hodgman).
polygon clip(const polygon& p, const vec3& n, double c) {
  polygon out;
  for (size_t i = 0; i < p.size(); ++i) {
    const vec3& a = p[i];
    const vec3& b = p[(i + 1) % p.size()];
    const double da = n.dot(a) - c, db = n.dot(b) - c;
    if (da >= 0.0) out.push_back(a);
    if ((da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0)) out.push_back(a + (da / (da - db)) * (b - a));
  }
  return out;
}

double area(const polygon& p) {
  vec3 s = vec3::Zero();
  for (size_t i = 1; i + 1 < p.size(); ++i) s += (p[i] - p[0]).cross(p[i + 1] - p[0]);
  return 0.5 * s.norm();
}

// The world axis (Y, Z, X in that order of preference) whose projection onto the plane of unit
// normal n the faces extend farthest along.
vec3 default_plane_up(const std::vector<receiver_face>& faces, const vec3& n) {
  vec3 best = vec3::Zero();
  double best_extent = -1.0;
  for (const vec3& axis : {vec3(vec3::UnitY()), vec3(vec3::UnitZ()), vec3(vec3::UnitX())}) {
    const vec3 u = axis - axis.dot(n) * n;
    if (u.norm() < 0.1) continue;
    const vec3 t = u.normalized();
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const receiver_face& f : faces)
      for (const vec3& v : f.v) lo = std::min(lo, v.dot(t)), hi = std::max(hi, v.dot(t));
    if (hi - lo > 1.01 * best_extent) best = t, best_extent = hi - lo;
  }
  return best;
}

void add_piece(receiver_pieces& out, const polygon& p, const receiver_face& f) {
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    receiver_pieces::piece q{p[0], p[i], p[i + 1], 0.0, f.geom, f.prim};
    q.area = 0.5 * (q.b - q.a).cross(q.c - q.a).norm();
    if (q.area > 0.0) out.pieces.push_back(q);
  }
}

}  // namespace

void layout_receiver(irradiance_detector& d, const std::vector<receiver_face>& faces,
                     const std::optional<vec3>& up, double tol) {
  if (faces.empty()) throw std::invalid_argument("there are no faces to count at");
  vec3 sum_n = vec3::Zero();
  double total = 0.0;
  Eigen::Matrix3d moments = Eigen::Matrix3d::Zero();
  for (const receiver_face& f : faces) {
    const vec3 c = (f.v[1] - f.v[0]).cross(f.v[2] - f.v[0]);
    const double a = 0.5 * c.norm();
    if (!(a > 0.0)) continue;
    const vec3 n = c.normalized();
    sum_n += a * n;
    total += a;
    moments += a * n * n.transpose();
  }
  if (!(total > 0.0)) throw std::invalid_argument("the faces have no area");

  // Flat: every face's normal along the mean and every vertex in its plane.
  bool flat = sum_n.norm() > 0.999999 * total;
  const vec3 n = sum_n.normalized();
  const vec3 origin = faces[0].v[0];
  if (flat)
    for (const receiver_face& f : faces)
      for (const vec3& v : f.v) flat = flat && std::abs((v - origin).dot(n)) <= tol;

  if (flat) {
    d.shape = detector_shape::plane;
    d.normal = n;
    d.up = up ? *up : default_plane_up(faces, n);
    if (std::abs(d.up.normalized().dot(n)) > 1.0 - 1e-9)
      throw std::invalid_argument("up must not be parallel to the faces' normal");
    const frame fr(n, d.up.normalized());
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (const receiver_face& f : faces)
      for (const vec3& v : f.v) {
        x0 = std::min(x0, (v - origin).dot(fr.s)), x1 = std::max(x1, (v - origin).dot(fr.s));
        y0 = std::min(y0, (v - origin).dot(fr.t)), y1 = std::max(y1, (v - origin).dot(fr.t));
      }
    d.center = origin + 0.5 * (x0 + x1) * fr.s + 0.5 * (y0 + y1) * fr.t;
    d.width = std::max(x1 - x0, 1e-9);
    d.height = std::max(y1 - y0, 1e-9);
    d.radius = 0.0;
  } else {
    // The side of a cylinder: every normal across one axis (the direction of least normal
    // moment), every vertex on one circle around it.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(moments);
    vec3 axis = eig.eigenvectors().col(0).normalized();
    const bool across = eig.eigenvalues()(0) <= 1e-6 * moments.trace();
    int big = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(axis[k]) > std::abs(axis[big]) + 1e-12) big = k;
    if (axis[big] < 0.0) axis = -axis;
    const frame fa(axis);
    // Circle through the projected vertices, least squares (x^2 + y^2 + D x + E y + F = 0).
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const receiver_face& f : faces)
      for (const vec3& v : f.v) {
        const double x = (v - origin).dot(fa.s), y = (v - origin).dot(fa.t);
        const Eigen::Vector3d row(x, y, 1.0);
        A += row * row.transpose();
        b -= (x * x + y * y) * row;
      }
    const Eigen::Vector3d sol = A.ldlt().solve(b);
    const double cx = -0.5 * sol(0), cy = -0.5 * sol(1);
    const double r = std::sqrt(std::max(0.0, cx * cx + cy * cy - sol(2)));
    bool round = across && r > 0.0 && std::isfinite(r);
    double a0 = HUGE_VAL, a1 = -HUGE_VAL;
    const vec3 centre = origin + cx * fa.s + cy * fa.t;
    for (const receiver_face& f : faces)
      for (const vec3& v : f.v) {
        const vec3 q = v - centre;
        const double along = q.dot(axis);
        a0 = std::min(a0, along), a1 = std::max(a1, along);
        round = round && std::abs((q - along * axis).norm() - r) <= 1e-4 * r + tol;
      }
    if (!round)
      throw std::invalid_argument(
          "the faces are neither flat nor the side of one cylinder, so they have no plane or "
          "cylinder frame for cells: count at flat roles or a cylinder's side (e.g. a rod's "
          "'side'), or list such roles separately");
    d.shape = detector_shape::cylinder;
    d.normal = axis;
    vec3 u = up ? *up : vec3::UnitY();
    if (!up && std::abs(u.dot(axis)) > 0.9) u = vec3::UnitZ();
    if (std::abs(u.normalized().dot(axis)) > 1.0 - 1e-9)
      throw std::invalid_argument("up must not be parallel to the faces' axis");
    d.up = u;
    d.radius = r;
    d.width = std::max(a1 - a0, 1e-9);
    d.height = 2.0 * pi * r;
    d.center = centre + 0.5 * (a0 + a1) * axis;
  }

  // Cells: each face clipped by the bounding planes of the cells it may reach.
  const detector_locator loc(d);
  const int nx = d.nx, ny = d.ny;
  const double cw = d.width / nx, ch = d.height / ny, dphi = 2.0 * pi / ny;
  std::vector<std::vector<std::pair<polygon, const receiver_face*>>> cell_parts(size_t(nx) * size_t(ny));
  for (const receiver_face& f : faces) {
    const polygon tri = {f.v[0], f.v[1], f.v[2]};
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    const Eigen::Vector2d c = loc.local((f.v[0] + f.v[1] + f.v[2]) / 3.0);
    for (const vec3& v : f.v) {
      Eigen::Vector2d q = loc.local(v);
      if (loc.cylinder) {  // unwrapped around the centroid's azimuth
        while (q.y() - c.y() > pi * d.radius) q.y() -= 2.0 * pi * d.radius;
        while (c.y() - q.y() > pi * d.radius) q.y() += 2.0 * pi * d.radius;
      }
      x0 = std::min(x0, q.x()), x1 = std::max(x1, q.x()), y0 = std::min(y0, q.y()), y1 = std::max(y1, q.y());
    }
    const int ix0 = std::clamp(int(std::floor((x0 + 0.5 * d.width) / cw)), 0, nx - 1);
    const int ix1 = std::clamp(int(std::floor((x1 + 0.5 * d.width) / cw)), 0, nx - 1);
    int iy0 = int(std::floor((y0 + 0.5 * d.height) / ch));
    int iy1 = int(std::floor((y1 + 0.5 * d.height) / ch));
    if (!loc.cylinder) iy0 = std::clamp(iy0, 0, ny - 1), iy1 = std::clamp(iy1, 0, ny - 1);
    for (int iy = iy0; iy <= iy1; ++iy) {
      const int jy = loc.cylinder ? ((iy % ny) + ny) % ny : iy;
      for (int ix = ix0; ix <= ix1; ++ix) {
        polygon p = tri;
        const double xa = -0.5 * d.width + ix * cw, xb = xa + cw;
        const vec3 xaxis = loc.cylinder ? loc.axis : loc.right;
        // The outermost cells reach to the faces' edges (the frame spans them to rounding).
        if (ix > 0) p = clip(p, xaxis, xaxis.dot(d.center) + xa);
        if (ix < nx - 1 && p.size() >= 3) p = clip(p, -xaxis, -(xaxis.dot(d.center) + xb));
        if (loc.cylinder) {
          const double p0 = -pi + iy * dphi, p1 = p0 + dphi;  // iy unwrapped: same planes
          const vec3 h0 = -std::sin(p0) * loc.up + std::cos(p0) * loc.side;
          const vec3 h1 = std::sin(p1) * loc.up - std::cos(p1) * loc.side;
          if (p.size() >= 3) p = clip(p, h0, h0.dot(d.center));
          if (p.size() >= 3) p = clip(p, h1, h1.dot(d.center));
        } else {
          const double ya = -0.5 * d.height + jy * ch, yb = ya + ch;
          if (jy > 0 && p.size() >= 3) p = clip(p, loc.up, loc.up.dot(d.center) + ya);
          if (jy < ny - 1 && p.size() >= 3) p = clip(p, -loc.up, -(loc.up.dot(d.center) + yb));
        }
        if (p.size() >= 3 && area(p) > 0.0) cell_parts[size_t(jy) * nx + ix].push_back({p, &f});
      }
    }
  }
  auto pieces = std::make_shared<receiver_pieces>();
  d.face_area_mm2.assign(size_t(nx) * size_t(ny), 0.0);
  pieces->cell_first.push_back(0);
  for (size_t k = 0; k < cell_parts.size(); ++k) {
    for (const auto& [p, f] : cell_parts[k]) add_piece(*pieces, p, *f);
    double a = 0.0;
    for (size_t i = pieces->cell_first.back(); i < pieces->pieces.size(); ++i) a += pieces->pieces[i].area;
    d.face_area_mm2[k] = a;
    pieces->cell_first.push_back(uint32_t(pieces->pieces.size()));
  }
  d.pieces = pieces;
}

}  // namespace lg
