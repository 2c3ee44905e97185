#include "core/detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/receiver_layout.h"
#include "core/shapes.h"

namespace lg {

int irradiance_detector::facets() const {
  // Facet edges on cell boundaries keep every facet inside one azimuthal cell.
  return ny * std::max(1, (128 + ny - 1) / ny);
}

double irradiance_detector::cell_area_mm2(int cell) const {
  if (receiver) return face_area_mm2[size_t(cell)];
  if (shape == detector_shape::plane) return (width / nx) * (height / ny);
  const int f = facets();
  const double facet_width = 2.0 * radius * std::sin(pi / f);
  return (width / nx) * facet_width * (f / ny);
}

double irradiance_detector::area_mm2() const {
  if (!receiver) return cell_area_mm2(0) * cell_count();
  double a = 0.0;
  for (double x : face_area_mm2) a += x;
  return a;
}

double irradiance_detector::angular_solid_angle_sr(int i) const {
  const double t0 = deg_to_rad(i * theta_step_deg()), t1 = deg_to_rad((i + 1) * theta_step_deg());
  return deg_to_rad(phi_step_deg()) * (std::cos(t0) - std::cos(t1));
}

double irradiance_detector::angular_projected_sr(int i) const {
  const double t0 = deg_to_rad(i * theta_step_deg()), t1 = deg_to_rad((i + 1) * theta_step_deg());
  return deg_to_rad(phi_step_deg()) * 0.5 * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0));
}

double irradiance_detector::facet_mid_azimuth(double y) const {
  const int f = facets();
  const int j = std::clamp(int((y / radius + pi) / (2.0 * pi) * f), 0, f - 1);
  return -pi + (j + 0.5) * 2.0 * pi / f;
}

vec3 irradiance_detector::surface_point(double x, double y) const {
  if (shape == detector_shape::plane) return center + x * right_axis() + y * up_axis();
  const double phi = y / radius;
  // Radius of the flat facet (vertices on the circle) in the direction phi.
  const double rho = radius * std::cos(pi / facets()) / std::cos(phi - facet_mid_azimuth(y));
  return center + x * normal.normalized() +
         rho * (std::cos(phi) * up_axis() + std::sin(phi) * side_axis());
}

vec3 irradiance_detector::front_normal(double, double y) const {
  if (shape == detector_shape::plane) return normal.normalized();
  const double mid = facet_mid_azimuth(y);
  return -(std::cos(mid) * up_axis() + std::sin(mid) * side_axis());
}

triangle_mesh irradiance_detector::mesh() const {
  if (receiver) {  // the parts of its faces it counts at
    triangle_mesh m;
    if (pieces)
      for (const receiver_pieces::piece& p : pieces->pieces) {
        const size_t a = m.add_vertex(p.a), b = m.add_vertex(p.b), c = m.add_vertex(p.c);
        m.add_triangle(a, b, c);
      }
    return m;
  }
  if (shape == detector_shape::plane) return make_rectangle(center, normal, up, width, height);
  triangle_mesh m;
  const int f = facets();
  const vec3 a = normal.normalized(), u = up_axis(), s = side_axis();
  for (int j = 0; j < f; ++j) {
    const double phi = -pi + 2.0 * pi * j / f;
    const vec3 r = radius * (std::cos(phi) * u + std::sin(phi) * s);
    m.add_vertex(center - 0.5 * width * a + r);
    m.add_vertex(center + 0.5 * width * a + r);
  }
  for (int j = 0; j < f; ++j) {
    const size_t b0 = 2 * size_t(j), t0 = b0 + 1, b1 = 2 * size_t((j + 1) % f), t1 = b1 + 1;
    // Wound so the geometric normal points at the axis (the front is inside).
    m.add_triangle(b0, t1, b1);
    m.add_triangle(b0, t0, t1);
  }
  return m;
}

const char* receiver_measure_name(const irradiance_detector& d) {
  return d.measure == attach_kind::incident ? "incident" : d.measure == attach_kind::exiting ? "exiting" : "absorbed";
}

std::string receiver_side_name(const irradiance_detector& d) {
  if (d.side == 0) return "both";
  return d.solid_faces ? (d.side > 0 ? "outside" : "inside") : (d.side > 0 ? "front" : "back");
}

std::string irradiance_detector::to_string() const {
  char b[256];
  if (receiver) {
    std::snprintf(b, sizeof b, "surface_receiver[%s, %s, side %s, %zu roles, %d x %d cells]", id.c_str(),
                  receiver_measure_name(*this), receiver_side_name(*this).c_str(), faces.size(), nx, ny);
    return b;
  }
  if (shape == detector_shape::cylinder)
    std::snprintf(b, sizeof b, "cylinder_surface[%s, r %g x %g mm, %d x %d cells, %s]",
                  id.c_str(), radius, width, nx, ny, absorbing ? "absorbing" : "virtual");
  else
    std::snprintf(b, sizeof b, "irradiance_plane[%s, %g x %g mm, %d x %d cells, %s]", id.c_str(),
                  width, height, nx, ny, absorbing ? "absorbing" : "virtual");
  return b;
}

detector_locator::detector_locator(const irradiance_detector& d)
    : center(d.center),
      axis(d.normal.normalized()),
      right(d.right_axis()),
      up(d.up_axis()),
      side(d.side_axis()),
      half_w(0.5 * d.width),
      half_h(0.5 * d.height),
      inv_cell_w(d.nx / d.width),
      inv_cell_h(d.ny / d.height),
      cells_per_radian(d.ny / (2.0 * pi)),
      radius(d.radius),
      nx(d.nx),
      ny(d.ny),
      cylinder(d.shape == detector_shape::cylinder),
      absorbing(d.absorbing),
      n_theta(d.n_theta),
      n_phi(d.n_phi),
      theta_bins_per_rad(d.n_theta / (0.5 * pi)),
      phi_bins_per_rad(d.n_phi / (2.0 * pi)) {}

int detector_locator::angular_cell(const vec3& p, const vec3& d) const {
  // w = -d in the local frame (n, x, y).
  vec3 n = axis, x = right, y = up;
  if (cylinder) {
    const vec3 q = p - center;
    const vec3 radial = (q - q.dot(axis) * axis).normalized();
    n = -radial;
    x = axis;
    y = axis.cross(radial);
  }
  const double wn = -d.dot(n), wx = -d.dot(x), wy = -d.dot(y);
  const double theta = std::acos(std::clamp(wn, -1.0, 1.0));
  double phi = std::atan2(wy, wx);
  if (phi < 0.0) phi += 2.0 * pi;
  const int it = std::clamp(int(theta * theta_bins_per_rad), 0, n_theta - 1);
  const int ip = std::clamp(int(phi * phi_bins_per_rad), 0, n_phi - 1);
  return it * n_phi + ip;
}

Eigen::Vector2d detector_locator::local(const vec3& p) const {
  const vec3 q = p - center;
  if (cylinder) return {q.dot(axis), radius * std::atan2(q.dot(side), q.dot(up))};
  return {q.dot(right), q.dot(up)};
}

bool detector_locator::covers(const vec3& p) const {
  const vec3 q = p - center;
  if (cylinder) return std::abs(q.dot(axis)) <= half_w;
  return std::abs(q.dot(right)) <= half_w && std::abs(q.dot(up)) <= half_h;
}

vec3 detector_locator::front_normal(const vec3& p) const {
  if (!cylinder) return axis;
  const vec3 q = p - center;
  return -(q - q.dot(axis) * axis).normalized();
}

int detector_locator::cell(const vec3& p) const {
  const vec3 q = p - center;
  int ix, iy;
  if (cylinder) {
    ix = int((q.dot(axis) + half_w) * inv_cell_w);
    iy = int((std::atan2(q.dot(side), q.dot(up)) + pi) * cells_per_radian);
  } else {
    ix = int((q.dot(right) + half_w) * inv_cell_w);
    iy = int((q.dot(up) + half_h) * inv_cell_h);
  }
  return std::clamp(iy, 0, ny - 1) * nx + std::clamp(ix, 0, nx - 1);
}

}  // namespace lg
