#include "core/shapes.h"

namespace lg {

triangle_mesh make_box(const vec3& c, const vec3& s) {
  triangle_mesh m;
  const vec3 h = 0.5 * s;
  for (int i = 0; i < 8; ++i)
    m.add_vertex(c + vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()));
  // Each face as two triangles wound counter-clockwise seen from outside.
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.add_triangle(f[0], f[1], f[2]);
    m.add_triangle(f[0], f[2], f[3]);
  }
  return m;
}

triangle_mesh make_cylinder(const vec3& base, const vec3& axis, double r, double len, int n) {
  triangle_mesh m;
  m.roles = {"side", "base_cap", "top_cap"};
  const vec3 a = axis.normalized();
  const frame f(a);
  const vec3 top = base + a * len;
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * pi * i / n;
    const vec3 radial = f.s * std::cos(phi) + f.t * std::sin(phi);
    m.add_vertex(base + r * radial);
    m.add_vertex(top + r * radial);
  }
  const size_t cb = m.add_vertex(base), ct = m.add_vertex(top);
  for (int i = 0; i < n; ++i) {
    const size_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * ((i + 1) % n), t1 = b1 + 1;
    m.add_triangle(b0, b1, t1, 0);
    m.add_triangle(b0, t1, t0, 0);
    m.add_triangle(cb, b1, b0, 1);
    m.add_triangle(ct, t0, t1, 2);
  }
  return m;
}

triangle_mesh make_rectangle(const vec3& c, const vec3& normal, const vec3& up, double w, double h) {
  triangle_mesh m;
  const frame f(normal.normalized(), up);
  const vec3 x = f.s * (0.5 * w), y = f.t * (0.5 * h);
  m.add_vertex(c - x - y);
  m.add_vertex(c + x - y);
  m.add_vertex(c + x + y);
  m.add_vertex(c - x + y);
  m.add_triangle(0, 1, 2);
  m.add_triangle(0, 2, 3);
  return m;
}

triangle_mesh make_disc(const vec3& c, const vec3& normal, double r, int n) {
  triangle_mesh m;
  const frame f(normal.normalized());
  const size_t centre = m.add_vertex(c);
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * pi * i / n;
    m.add_vertex(c + r * (f.s * std::cos(phi) + f.t * std::sin(phi)));
  }
  for (int i = 0; i < n; ++i) m.add_triangle(centre, 1 + i, 1 + (i + 1) % n);
  return m;
}

triangle_mesh make_sphere(const vec3& c, double r, int n) {
  triangle_mesh m;
  const int rings = std::max(2, n / 2);
  const size_t south = m.add_vertex(c - vec3(0, 0, r));
  for (int i = 1; i < rings; ++i) {
    const double theta = pi * i / rings;  // from the south pole
    for (int j = 0; j < n; ++j) {
      const double phi = 2.0 * pi * j / n;
      m.add_vertex(c + r * vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                -std::cos(theta)));
    }
  }
  const size_t north = m.add_vertex(c + vec3(0, 0, r));
  const auto v = [n](int ring, int j) { return size_t(1 + (ring - 1) * n + (j % n)); };
  for (int j = 0; j < n; ++j) {
    m.add_triangle(south, v(1, j + 1), v(1, j));
    m.add_triangle(north, v(rings - 1, j), v(rings - 1, j + 1));
    for (int i = 1; i + 1 < rings; ++i) {
      m.add_triangle(v(i, j), v(i, j + 1), v(i + 1, j + 1));
      m.add_triangle(v(i, j), v(i + 1, j + 1), v(i + 1, j));
    }
  }
  return m;
}

}  // namespace lg
