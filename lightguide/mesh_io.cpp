// The only translation unit of the mesh readers that includes CGAL (slow to compile).
#include "lightguide/mesh_io.h"

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>

#include <filesystem>
#include <fstream>

namespace lg {

using kernel = CGAL::Simple_cartesian<double>;

triangle_mesh read_mesh_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw mesh_io_error(path + ": no such file");
  std::vector<kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    throw mesh_io_error(path + ": cannot read mesh: " + e.what());
  }
  if (!ok) throw mesh_io_error(path + ": cannot read mesh (unsupported format or malformed file)");
  CGAL::Polygon_mesh_processing::merge_duplicate_points_in_polygon_soup(points, polygons);

  triangle_mesh m;
  m.positions.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const vec3 v(p.x(), p.y(), p.z());
    if (!v.allFinite()) throw mesh_io_error(path + ": vertex " + std::to_string(i) + " is not finite");
    m.positions.push_back(v);
  }
  for (size_t f = 0; f < polygons.size(); ++f) {
    const auto& poly = polygons[f];
    if (poly.size() < 3)
      throw mesh_io_error(path + ": face " + std::to_string(f) + " has fewer than 3 vertices");
    for (size_t v : poly)
      if (v >= points.size())
        throw mesh_io_error(path + ": face " + std::to_string(f) + " refers to a missing vertex");
    for (size_t k = 1; k + 1 < poly.size(); ++k) m.add_triangle(poly[0], poly[k], poly[k + 1]);
  }
  if (m.triangles.empty()) throw mesh_io_error(path + ": the mesh has no faces");
  return m;
}

void write_mesh_file(const std::string& path, const triangle_mesh& m) {
  write_mesh_file(path, std::vector<named_mesh>{{"", &m}});
}

void write_mesh_file(const std::string& path, const std::vector<named_mesh>& parts) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".obj") {
    // Hand-written so that each role becomes its own group, which CGAL's writer cannot do.
    std::ofstream out(path);
    if (!out) throw mesh_io_error(path + ": cannot open for writing");
    out.precision(9);
    for (const auto& part : parts)
      for (const vec3& p : part.mesh->positions) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    size_t base = 1;  // OBJ indices start at 1
    for (const auto& part : parts) {
      const triangle_mesh& m = *part.mesh;
      for (size_t r = 0; r < m.roles.size(); ++r) {
        bool any = false;
        for (size_t f = 0; f < m.triangles.size(); ++f) {
          if (m.face_role[f] != r) continue;
          if (!any) out << "g " << (part.name.empty() ? m.roles[r] : part.name + "/" + m.roles[r]) << '\n';
          any = true;
          const auto& t = m.triangles[f];
          out << "f " << t[0] + base << ' ' << t[1] + base << ' ' << t[2] + base << '\n';
        }
      }
      base += m.positions.size();
    }
    if (!out) throw mesh_io_error(path + ": write failed");
    return;
  }
  if (ext != ".ply" && ext != ".stl") throw mesh_io_error(path + ": unsupported mesh format (use .obj, .ply or .stl)");
  std::vector<kernel::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& part : parts) {
    const size_t base = points.size();
    for (const vec3& p : part.mesh->positions) points.emplace_back(p.x(), p.y(), p.z());
    for (const auto& t : part.mesh->triangles) polygons.push_back({base + t[0], base + t[1], base + t[2]});
  }
  if (!CGAL::IO::write_polygon_soup(path, points, polygons))
    throw mesh_io_error(path + ": cannot write mesh");
}

}  // namespace lg
