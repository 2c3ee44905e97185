#include "core/surface_regions.h"

#include <algorithm>
#include <numeric>

namespace lg {

namespace {

struct union_find {
  std::vector<uint32_t> parent;
  explicit union_find(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) { parent[find(a)] = find(b); }
};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

double disc_triangle_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r) {
  // Split the edge a -> b where it crosses the circle; inside pieces add their triangle with
  // the origin, outside pieces the circular sector they subtend.
  const Eigen::Vector2d d = b - a;
  const double A = d.squaredNorm(), B = 2.0 * a.dot(d), C = a.squaredNorm() - r * r;
  double ts[4] = {0.0, 1.0, 1.0, 1.0};
  int n = 1;
  const double disc = B * B - 4.0 * A * C;
  if (A > 0.0 && disc > 0.0) {
    const double s = std::sqrt(disc);
    for (double t : {(-B - s) / (2.0 * A), (-B + s) / (2.0 * A)})
      if (t > 0.0 && t < 1.0) ts[n++] = t;
  }
  ts[n++] = 1.0;
  double area = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d P = a + ts[i] * d, Q = a + ts[i + 1] * d;
    const Eigen::Vector2d M = a + 0.5 * (ts[i] + ts[i + 1]) * d;
    if (M.squaredNorm() <= r * r) area += 0.5 * cross2(P, Q);
    else area += 0.5 * r * r * std::atan2(cross2(P, Q), P.dot(Q));
  }
  return area;
}

void surface_regions::add_mesh(const std::vector<vec3f>& verts,
                               const std::vector<std::array<uint32_t, 3>>& tris,
                               const std::vector<int32_t>& face_surface) {
  const auto normal = [&](uint32_t f) {
    const vec3 a = verts[tris[f][0]].cast<double>();
    const vec3 n = (verts[tris[f][1]].cast<double>() - a).cross(verts[tris[f][2]].cast<double>() - a);
    const double len = n.norm();
    return len > 0.0 ? vec3(n / len) : vec3::Zero();
  };
  // Directed edges by their undirected key; two faces of one surface meeting at a gentle
  // angle with opposite edge directions (consistent winding) belong to one region.
  struct directed {
    uint64_t key;
    uint32_t face;
    int k;
  };
  std::vector<directed> e;
  e.reserve(3 * tris.size());
  for (uint32_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = tris[f][k], b = tris[f][(k + 1) % 3];
      e.push_back({std::min(a, b) << 32 | std::max(a, b), f, k});
    }
  std::sort(e.begin(), e.end(), [](const directed& x, const directed& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });
  union_find uf(tris.size());
  const double cos_limit = std::cos(10.0 * pi / 180.0);
  std::vector<char> shared(e.size(), 0);
  for (size_t i = 0; i < e.size();) {
    size_t j = i;
    while (j < e.size() && e[j].key == e[i].key) ++j;
    if (j - i == 2) {
      const uint32_t f = e[i].face, g = e[i + 1].face;
      const bool opposite = tris[f][size_t(e[i].k)] != tris[g][size_t(e[i + 1].k)];
      if (face_surface[f] == face_surface[g] && opposite && normal(f).dot(normal(g)) > cos_limit) {
        uf.unite(f, g);
        shared[i] = shared[i + 1] = 1;
      }
    }
    i = j;
  }
  std::vector<int32_t> region(tris.size());
  std::vector<int32_t> root_region(tris.size(), -1);
  for (uint32_t f = 0; f < tris.size(); ++f) {
    const uint32_t r = uf.find(f);
    if (root_region[r] < 0) root_region[r] = int32_t(regions_++);
    region[f] = root_region[r];
  }
  for (size_t i = 0; i < e.size(); ++i) {
    if (shared[i]) continue;
    const auto& t = tris[e[i].face];
    edges_.push_back({verts[t[size_t(e[i].k)]].cast<double>(), verts[t[size_t((e[i].k + 1) % 3)]].cast<double>(),
                      region[e[i].face]});
  }
  region_of_.push_back(std::move(region));
}

uint32_t surface_regions::build_node(uint32_t first, uint32_t count, int depth) {
  const uint32_t index = uint32_t(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box;
  for (uint32_t i = first; i < first + count; ++i) box.extend(edges_[i].a), box.extend(edges_[i].b);
  nodes_[index].box = box;
  if (count <= 4 || depth > 40) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis;
  box.diagonal().maxCoeff(&axis);
  const uint32_t mid = first + count / 2;
  std::nth_element(edges_.begin() + first, edges_.begin() + mid, edges_.begin() + first + count,
                   [axis](const edge& x, const edge& y) { return x.a[axis] + x.b[axis] < y.a[axis] + y.b[axis]; });
  const uint32_t l = build_node(first, mid - first, depth + 1);
  const uint32_t r = build_node(mid, first + count - mid, depth + 1);
  nodes_[index].left = l;
  nodes_[index].right = r;
  return index;
}

void surface_regions::finish() {
  nodes_.clear();
  if (!edges_.empty()) build_node(0, uint32_t(edges_.size()), 0);
}

template <class F>
void surface_regions::for_each_near(const vec3& p, double r, F&& f) const {
  if (nodes_.empty()) return;
  const Eigen::AlignedBox3d q(p.array() - r, p.array() + r);
  uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const node& nd = nodes_[stack[--top]];
    if (!nd.box.intersects(q)) continue;
    if (nd.count > 0) {
      for (uint32_t i = nd.first; i < nd.first + nd.count; ++i) f(edges_[i]);
    } else if (top + 2 <= 64) {
      stack[top++] = nd.left;
      stack[top++] = nd.right;
    }
  }
}

void surface_regions::clipped_disc_areas(int g, const vec3& p, const vec3& n, const double* r,
                                         int count, double* area) const {
  for (int i = 0; i < count; ++i) area[i] = pi * r[i] * r[i];
  if (count == 0) return;
  const frame fr(n);
  const double rmax = r[count - 1];
  for_each_near(p, rmax, [&](const edge& e) {
    if (e.region != g) return;
    // Distance from p to the segment: edges farther than the disc contribute a full sector,
    // which the pi r^2 above already holds.
    const vec3 ab = e.b - e.a;
    const double t = std::clamp((p - e.a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    if ((e.a + t * ab - p).squaredNorm() >= rmax * rmax) return;
    const vec3 la = fr.to_local(e.a - p), lb = fr.to_local(e.b - p);
    const Eigen::Vector2d a2(la.x(), la.y()), b2(lb.x(), lb.y());
    const double angle = std::atan2(cross2(a2, b2), a2.dot(b2));
    for (int i = 0; i < count; ++i) area[i] += disc_triangle_area(a2, b2, r[i]) - 0.5 * r[i] * r[i] * angle;
  });
  for (int i = 0; i < count; ++i) area[i] = std::clamp(area[i], 0.0, pi * r[i] * r[i]);
}

}  // namespace lg
