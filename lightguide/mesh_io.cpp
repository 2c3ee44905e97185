// The only translation unit of the mesh readers that includes CGAL (slow to compile).
#include "lightguide/mesh_io.h"

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace lg {

using kernel = CGAL::Simple_cartesian<double>;

namespace {

using point_list = std::vector<kernel::Point_3>;
using polygon_list = std::vector<std::vector<std::size_t>>;

// STL, ASCII and binary. Our own rather than CGAL's: CGAL merges points through a std::map
// while reading, which NaN coordinates corrupt (a NaN vertex silently becomes another one),
// and it trusts the binary facet count. Every facet gets its own three points here; the caller
// checks them and merges duplicates. Binary when the size is exactly 84 + 50 x the facet
// count in the header (some binary files start with "solid" too), else ASCII.
void read_stl(const std::string& path, point_list& points, polygon_list& polygons) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw mesh_io_error(path + ": cannot open");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  uint32_t count = 0;
  if (data.size() >= 84) std::memcpy(&count, data.data() + 80, 4);  // little-endian, as STL
  if (data.size() >= 84 && data.size() == 84 + 50 * uint64_t(count)) {
    for (uint32_t f = 0; f < count; ++f) {
      const char* facet = data.data() + 84 + 50 * size_t(f) + 12;  // after the normal
      for (int k = 0; k < 3; ++k) {
        float c[3];
        std::memcpy(c, facet + 12 * k, 12);
        points.emplace_back(c[0], c[1], c[2]);
      }
      polygons.push_back({points.size() - 3, points.size() - 2, points.size() - 1});
    }
    return;
  }
  std::istringstream text(data);
  std::string word;
  if (!(text >> word) || word != "solid")
    throw mesh_io_error(path + ": neither ASCII STL (no 'solid') nor binary STL (" +
                        std::to_string(data.size()) + " bytes is not 84 + 50 x " +
                        std::to_string(count) + " facets)");
  const auto number = [&](size_t facet) {
    std::string t;
    text >> t;
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0')
      throw mesh_io_error(path + ": facet " + std::to_string(facet) + ": '" + t.substr(0, 40) +
                          "' is not a number");
    return v;
  };
  bool ended = false;
  while (text >> word) {
    if (word == "endsolid") {
      ended = true;
    } else if (word == "solid") {
      ended = false;
    } else if (word == "facet") {
      const size_t f = polygons.size();
      int vertices = 0;
      while (text >> word && word != "endfacet") {
        if (word != "vertex") continue;  // normal, outer loop, endloop
        if (++vertices > 3)
          throw mesh_io_error(path + ": facet " + std::to_string(f) + " has more than 3 vertices");
        const double x = number(f), y = number(f), z = number(f);
        points.emplace_back(x, y, z);
      }
      if (word != "endfacet")
        throw mesh_io_error(path + ": facet " + std::to_string(f) + " has no endfacet");
      if (vertices != 3)
        throw mesh_io_error(path + ": facet " + std::to_string(f) + " has " +
                            std::to_string(vertices) + " vertices, not 3");
      polygons.push_back({points.size() - 3, points.size() - 2, points.size() - 1});
    }
  }
  if (!ended) throw mesh_io_error(path + ": ASCII STL without endsolid");
}

}  // namespace

triangle_mesh read_mesh_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw mesh_io_error(path + ": no such file");
  point_list points;
  polygon_list polygons;
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".stl") {
    read_stl(path, points, polygons);
  } else {
    bool ok = false;
    try {
      ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
    } catch (const std::exception& e) {
      throw mesh_io_error(path + ": cannot read mesh: " + e.what());
    }
    if (!ok)
      throw mesh_io_error(path + ": cannot read mesh (unsupported format or malformed file)");
  }
  // Before merging: NaN breaks the ordering the merge sorts points by. Indices as in the file.
  for (size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].x()) || !std::isfinite(points[i].y()) ||
        !std::isfinite(points[i].z()))
      throw mesh_io_error(path + ": vertex " + std::to_string(i) + " is not finite");
  // Faces too, before the merge indexes with them: CGAL's OBJ reader lets index 0 and one past
  // the last vertex through.
  for (size_t f = 0; f < polygons.size(); ++f) {
    if (polygons[f].size() < 3)
      throw mesh_io_error(path + ": face " + std::to_string(f) + " has fewer than 3 vertices");
    for (size_t v : polygons[f])
      if (v >= points.size())
        throw mesh_io_error(path + ": face " + std::to_string(f) + " refers to a missing vertex");
  }
  CGAL::Polygon_mesh_processing::merge_duplicate_points_in_polygon_soup(points, polygons);

  triangle_mesh m;
  m.positions.reserve(points.size());
  for (const auto& p : points) m.positions.emplace_back(p.x(), p.y(), p.z());
  for (const auto& poly : polygons)
    for (size_t k = 1; k + 1 < poly.size(); ++k) m.add_triangle(poly[0], poly[k], poly[k + 1]);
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
