#include "core/mesh.h"

#include <algorithm>
#include <sstream>

namespace lg {

uint16_t triangle_mesh::role_index(const std::string& name) {
  for (size_t i = 0; i < roles.size(); ++i)
    if (roles[i] == name) return uint16_t(i);
  roles.push_back(name);
  return uint16_t(roles.size() - 1);
}

void triangle_mesh::append(const triangle_mesh& o) {
  const uint32_t base = uint32_t(positions.size());
  positions.insert(positions.end(), o.positions.begin(), o.positions.end());
  std::vector<uint16_t> remap(o.roles.size());
  for (size_t i = 0; i < o.roles.size(); ++i) remap[i] = role_index(o.roles[i]);
  for (size_t f = 0; f < o.triangles.size(); ++f) {
    const auto& t = o.triangles[f];
    add_triangle(t[0] + base, t[1] + base, t[2] + base, remap[o.face_role[f]]);
  }
}

std::string triangle_mesh::to_string() const {
  std::ostringstream s;
  s << "triangle_mesh[" << positions.size() << " vertices, " << triangles.size()
    << " triangles, roles:";
  for (const auto& r : roles) s << ' ' << r;
  s << ']';
  return s.str();
}

std::optional<std::string> check_closed(const triangle_mesh& m) {
  if (m.triangles.empty()) return "mesh has no faces";
  // The first face (in order) that refers to a missing vertex or has no area.
  size_t bad = m.triangles.size();
  std::string bad_message;
  for (size_t f = 0; f < m.triangles.size() && bad == m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    for (int k = 0; k < 3 && bad_message.empty(); ++k)
      if (t[k] >= m.positions.size())
        bad_message = "face " + std::to_string(f) + " refers to vertex " + std::to_string(t[k]) +
                      " which does not exist";
    if (bad_message.empty()) {
      const vec3 e1 = m.positions[t[1]] - m.positions[t[0]];
      const vec3 e2 = m.positions[t[2]] - m.positions[t[0]];
      if (e1.cross(e2).norm() <= 1e-14 * std::max(1.0, e1.squaredNorm() + e2.squaredNorm()))
        bad_message = "face " + std::to_string(f) + " is degenerate (zero area)";
    }
    if (!bad_message.empty()) bad = f;
  }
  // A closed, consistently oriented 2-manifold uses every directed edge exactly once and its
  // reverse exactly once. Directed edges (from << 32 | to, 3 face + corner) of the faces before
  // the bad one, sorted: 16 bytes an edge (a std::map took about 200 bytes a face).
  std::vector<std::pair<uint64_t, uint64_t>> directed;
  directed.reserve(3 * bad);
  for (size_t f = 0; f < bad; ++f)
    for (int k = 0; k < 3; ++k)
      directed.push_back(
          {uint64_t(m.triangles[f][k]) << 32 | m.triangles[f][(k + 1) % 3], 3 * uint64_t(f) + k});
  std::sort(directed.begin(), directed.end());
  // An edge used twice: report the face that reuses it first in face order, as a scan would.
  size_t reuse = directed.size();
  for (size_t i = 0; i + 1 < directed.size(); ++i)
    if (directed[i + 1].first == directed[i].first &&
        (reuse == directed.size() || directed[i + 1].second < directed[reuse].second) &&
        (i == 0 || directed[i - 1].first != directed[i].first))
      reuse = i + 1;
  if (reuse < directed.size()) {
    const uint64_t e = directed[reuse].first;
    return "face " + std::to_string(directed[reuse].second / 3) + " shares edge (" +
           std::to_string(e >> 32) + ", " + std::to_string(e & 0xffffffffu) + ") with face " +
           std::to_string(directed[reuse - 1].second / 3) +
           " in the same direction (non-manifold or inconsistently oriented)";
  }
  if (bad < m.triangles.size()) return bad_message;
  for (const auto& [e, corner] : directed) {
    const uint64_t reverse = (e & 0xffffffffu) << 32 | e >> 32;
    const auto it =
        std::lower_bound(directed.begin(), directed.end(), std::make_pair(reverse, uint64_t(0)));
    if (it == directed.end() || it->first != reverse)
      return "face " + std::to_string(corner / 3) + " has a boundary edge (" +
             std::to_string(e >> 32) + ", " + std::to_string(e & 0xffffffffu) +
             "): the mesh is open";
  }
  return std::nullopt;
}

double signed_volume(const triangle_mesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles)
    v += m.positions[t[0]].dot(m.positions[t[1]].cross(m.positions[t[2]]));
  return v / 6.0;
}

double surface_area(const triangle_mesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]).norm();
  return 0.5 * a;
}

void flip_orientation(triangle_mesh& m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
}

}  // namespace lg
