#include "core/mesh.h"

#include <map>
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
  // Directed edge -> face using it. A closed, consistently oriented 2-manifold uses every
  // directed edge exactly once and its reverse exactly once.
  std::map<std::pair<uint32_t, uint32_t>, size_t> directed;
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] >= m.positions.size())
        return "face " + std::to_string(f) + " refers to vertex " + std::to_string(t[k]) +
               " which does not exist";
    const vec3 e1 = m.positions[t[1]] - m.positions[t[0]];
    const vec3 e2 = m.positions[t[2]] - m.positions[t[0]];
    if (e1.cross(e2).norm() <= 1e-14 * std::max(1.0, e1.squaredNorm() + e2.squaredNorm()))
      return "face " + std::to_string(f) + " is degenerate (zero area)";
    for (int k = 0; k < 3; ++k) {
      const auto e = std::make_pair(t[k], t[(k + 1) % 3]);
      auto [it, fresh] = directed.emplace(e, f);
      if (!fresh)
        return "face " + std::to_string(f) + " shares edge (" + std::to_string(e.first) + ", " +
               std::to_string(e.second) + ") with face " + std::to_string(it->second) +
               " in the same direction (non-manifold or inconsistently oriented)";
    }
  }
  for (const auto& [e, f] : directed)
    if (!directed.count({e.second, e.first}))
      return "face " + std::to_string(f) + " has a boundary edge (" + std::to_string(e.first) +
             ", " + std::to_string(e.second) + "): the mesh is open";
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
