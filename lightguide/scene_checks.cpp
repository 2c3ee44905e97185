#include "lightguide/scene_checks.h"

#include <algorithm>
#include <array>
#include <cstdio>

#include "core/source.h"

namespace lg {

namespace {

std::string point_text(const vec3& p) {
  char b[96];
  std::snprintf(b, sizeof b, "[%g, %g, %g]", p.x(), p.y(), p.z());
  return b;
}

// Faces of each object crossed by one ray from p out of the committed scene (Embree); an odd
// count means p lies inside that object when it is closed.
std::vector<int> crossings_from(const scene& s, const vec3& p) {
  // A direction unlikely to run along the edges of axis-aligned meshes.
  const vec3 d = vec3(0.5773, 0.5871, 0.5679).normalized();
  std::vector<int> n(s.objects().size(), 0);
  vec3 o = p;
  ray_hit h;
  for (int guard = 0; guard < 1'000'000 && s.intersect(o, d, h); ++guard) {
    const int obj = s.surfaces()[h.surface].object;
    if (obj >= 0) ++n[size_t(obj)];
    o = scene::offset_origin(h.p, h.ng, d);
  }
  return n;
}

// An area source's emitting region as a convex polygon in its plane (disc and rectangle are
// convex). Found through the source interface alone: the hull of sample_emitter_at over a
// 65 x 65 grid of (u1, u2), whose border maps to the outline (for a disc an inscribed
// 256-gon, short of the rim by 8e-5 of the radius).
struct planar_region {
  vec3 origin, n, s, t;
  std::vector<Eigen::Vector2d> hull;  // counter-clockwise
  Eigen::AlignedBox3d box;
};

bool area_region(const source& src, planar_region& r) {
  source::emitter_sample e;
  // Stand-alone area sources only: they have an area density and are seen from their front.
  // Surface emitters are scene faces (never seen here) and points and beams have no area.
  if (!src.sample_emitter_at(0.5, 0.5, e) || !(e.pdf_area > 0.0) || e.n.squaredNorm() == 0.0)
    return false;
  double t_hit = 0.0;
  if (!src.intersect_emitter(e.y + e.n, -e.n, 2.0, t_hit)) return false;
  const frame f(e.n.normalized());
  r.origin = e.y, r.n = f.n, r.s = f.s, r.t = f.t;
  constexpr int grid = 65;
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      const double u1 = std::min(double(i) / (grid - 1), 1.0 - 1e-12);
      const double u2 = std::min(double(j) / (grid - 1), 1.0 - 1e-12);
      if (!src.sample_emitter_at(u1, u2, e)) return false;
      const vec3 d = e.y - r.origin;
      pts.emplace_back(d.dot(r.s), d.dot(r.t));
      r.box.extend(e.y);
    }
  // Andrew's monotone chain.
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0.0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(h[k - 2], h[k - 1], pts[i]) <= 0.0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  r.hull = std::move(h);
  return r.hull.size() >= 3;
}

// Does the triangle cross the region's plane (vertices more than eps on both sides) along a
// segment that enters the region deeper than eps? Touching (a face in the source's plane, a
// wall ending at it, a wall through its rim) is not crossing.
bool crosses(const planar_region& r, const std::array<vec3, 3>& v, double eps) {
  double d[3];
  for (int k = 0; k < 3; ++k) d[k] = r.n.dot(v[k] - r.origin);
  if (std::max({d[0], d[1], d[2]}) <= eps || std::min({d[0], d[1], d[2]}) >= -eps) return false;
  std::vector<vec3> cut;
  for (int k = 0; k < 3; ++k) {
    const int l = (k + 1) % 3;
    if (std::abs(d[k]) <= eps) cut.push_back(v[k]);
    if ((d[k] < -eps && d[l] > eps) || (d[k] > eps && d[l] < -eps))
      cut.push_back(v[k] + (v[l] - v[k]) * (d[k] / (d[k] - d[l])));
  }
  if (cut.size() < 2) return false;
  const auto plane = [&](const vec3& p) {
    const vec3 q = p - r.origin;
    return Eigen::Vector2d(q.dot(r.s), q.dot(r.t));
  };
  const Eigen::Vector2d a = plane(cut[0]), b = plane(cut[1]);
  // Cyrus-Beck: clip a + u (b - a), u in [0, 1], to the hull shrunk by eps.
  double lo = 0.0, hi = 1.0;
  for (size_t i = 0; i < r.hull.size(); ++i) {
    const Eigen::Vector2d e0 = r.hull[i], e = r.hull[(i + 1) % r.hull.size()] - e0;
    const Eigen::Vector2d inward = Eigen::Vector2d(-e.y(), e.x()).normalized();
    const double at_a = inward.dot(a - e0) - eps, slope = inward.dot(b - a);
    if (slope == 0.0) {
      if (at_a < 0.0) return false;
    } else if (slope > 0.0) {
      lo = std::max(lo, -at_a / slope);
    } else {
      hi = std::min(hi, -at_a / slope);
    }
    if (lo > hi) return false;
  }
  return true;
}

// Area sources that a scene surface passes through: photons start on both sides of it, but
// all of them in the medium found at the source's centre, so part of the light is wrong.
void check_area_sources(const scene& s, std::vector<std::string>& w) {
  for (size_t i = 0; i < s.sources().size(); ++i) {
    planar_region r;
    if (!area_region(*s.sources()[i], r)) continue;
    // Tolerance: float-precision mesh coordinates around the source (1e-6 relative, >= 1 nm).
    const double eps = 1e-6 * std::max(1.0, r.box.max().cwiseAbs().maxCoeff() +
                                                r.box.min().cwiseAbs().maxCoeff());
    Eigen::AlignedBox3d near = r.box;
    near.min().array() -= eps;
    near.max().array() += eps;
    for (const scene_object& o : s.objects()) {
      const triangle_mesh& m = o.mesh;
      for (size_t f = 0; f < m.triangles.size(); ++f) {
        const std::array<vec3, 3> v = {m.positions[m.triangles[f][0]],
                                       m.positions[m.triangles[f][1]],
                                       m.positions[m.triangles[f][2]]};
        Eigen::AlignedBox3d tb(v[0]);
        tb.extend(v[1]).extend(v[2]);
        if (!tb.intersects(near) || !crosses(r, v, eps)) continue;
        w.push_back("source " + std::to_string(i) + " (/sources/" + std::to_string(i) + ", " +
                    s.sources()[i]->to_string() + ") crosses the surface of '" + o.id +
                    "' (" + m.roles[m.face_role[f]] + ", face " + std::to_string(f) +
                    "): part of it lies on the other side, yet all of its light starts in the "
                    "medium at its centre; move it clear of the surface");
        break;  // one warning per object
      }
    }
  }
}

}  // namespace

std::vector<std::string> scene_warnings(const scene& s) {
  std::vector<std::string> w;
  check_area_sources(s, w);
  // Closed objects that absorb on every face.
  std::vector<bool> black(s.objects().size(), false);
  bool any = false;
  for (size_t i = 0; i < s.objects().size(); ++i) {
    const scene_object& o = s.objects()[i];
    bool all = !o.role_material.empty();
    for (int m : o.role_material) all = all && s.materials()[size_t(m)]->absorbs_everything();
    black[i] = all && !check_closed(o.mesh);
    any = any || black[i];
  }
  if (!any) return w;
  const auto enclosing = [&](const vec3& p, const auto& warn) {
    const std::vector<int> n = crossings_from(s, p);
    for (size_t i = 0; i < n.size(); ++i)
      if (black[i] && n[i] % 2 == 1) warn(s.objects()[i].id);
  };
  for (size_t i = 0; i < s.sources().size(); ++i) {
    const vec3 p = s.sources()[i]->reference_point();
    enclosing(p, [&](const std::string& id) {
      w.push_back("source " + std::to_string(i) + " at " + point_text(p) +
                  " lies inside the closed absorber '" + id + "': all of its light is absorbed there");
    });
  }
  for (const irradiance_detector& d : s.detectors())
    if (!d.receiver)  // on faces, which the checks of objects cover
    enclosing(d.surface_point(0.0, 0.0), [&](const std::string& id) {
      w.push_back("detector '" + d.id + "' lies inside the closed absorber '" + id +
                  "': no light can reach it");
    });
  return w;
}

}  // namespace lg
