// The only translation unit of the mesh readers that includes CGAL (slow to compile).
#include "lightguide/mesh_io.h"

#include "core/input_file.h"

#include <CGAL/IO/GOCAD.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cerrno>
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

// "PATH:LINE: reason" for errors found at a line of a text file.
[[noreturn]] void fail_at(const std::string& path, size_t line, const std::string& reason) {
  throw mesh_io_error(path + ":" + std::to_string(line) + ": " + reason);
}

// The 1-based line of byte `at`.
size_t line_of(const std::string& data, size_t at) {
  return 1 + size_t(std::count(data.begin(), data.begin() + std::min(at, data.size()), '\n'));
}

std::string shown(const std::string& token) {
  return token.size() > 40 ? token.substr(0, 37) + "..." : token;
}

// STL, ASCII and binary. Our own rather than CGAL's: CGAL merges points through a std::map
// while reading, which NaN coordinates corrupt (a NaN vertex silently becomes another one),
// and it trusts the binary facet count. Every facet gets its own three points here; the caller
// checks them and merges duplicates. Binary when the size is exactly 84 + 50 x the facet
// count in the header (some binary files start with "solid" too), else ASCII.
void read_stl(const std::string& path, const std::string& data, point_list& points,
              polygon_list& polygons) {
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

// Whitespace-separated tokens of one line, without its comment.
std::vector<std::string> tokens_of(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> t;
  for (std::string w; in >> w;) t.push_back(w);
  return t;
}

// OBJ (v and f; texture, normal, group and material lines are skipped). Our own rather than
// CGAL's, so that a bad face index is an error naming the line and the index as written: CGAL's
// reader let index 0 and one past the last vertex through and read "1e20" as "1".
void read_obj(const std::string& path, const std::string& data, point_list& points,
              polygon_list& polygons) {
  // Positive indices may point forward (CGAL allowed it): count the vertices first.
  size_t total = 0;
  for (size_t at = 0; at < data.size();) {
    at = data.find_first_not_of(" \t", at);
    if (at == std::string::npos) break;
    if (data[at] == 'v' && at + 1 < data.size() && std::isspace(static_cast<unsigned char>(data[at + 1])) &&
        data[at + 1] != '\n')
      ++total;
    at = data.find('\n', at);
    if (at == std::string::npos) break;
    ++at;
  }
  std::istringstream in(data);
  std::string line;
  for (size_t n = 1; std::getline(in, line); ++n) {
    const std::vector<std::string> t = tokens_of(line);
    if (t.empty()) continue;
    if (t[0] == "v") {
      if (t.size() < 4) fail_at(path, n, "a vertex needs 3 coordinates");
      double c[3];
      for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        c[k] = std::strtod(t[k + 1].c_str(), &end);
        if (*end != '\0') fail_at(path, n, "'" + shown(t[k + 1]) + "' is not a number");
      }
      points.emplace_back(c[0], c[1], c[2]);
    } else if (t[0] == "f") {
      std::vector<std::size_t> face;
      for (size_t k = 1; k < t.size(); ++k) {
        const std::string index = t[k].substr(0, t[k].find('/'));  // v, v/vt, v//vn, v/vt/vn
        const auto out_of_range = [&] {
          fail_at(path, n, "index " + shown(index) + " out of range (the file has " +
                               std::to_string(total) + " vertices)");
        };
        char* end = nullptr;
        errno = 0;
        const long long i = std::strtoll(index.c_str(), &end, 10);
        if (index.empty() || *end != '\0') {
          // A number but not an integer index (1e20, 2.5) is out of range as well.
          std::strtod(index.c_str(), &end);
          if (index.empty() || *end != '\0')
            fail_at(path, n, "'" + shown(t[k]) + "' is not a vertex index");
          out_of_range();
        }
        if (errno == ERANGE || i == 0) out_of_range();
        if (i > 0 && uint64_t(i) > total) out_of_range();
        // Negative: relative to the vertices read so far (-1 is the last one).
        if (i < 0 && uint64_t(-(i + 1)) >= points.size()) out_of_range();
        face.push_back(i > 0 ? size_t(i - 1) : size_t(int64_t(points.size()) + i));
      }
      if (face.size() < 3)
        fail_at(path, n, "a face needs at least 3 vertices, this one has " +
                             std::to_string(face.size()));
      polygons.push_back(std::move(face));
    }
  }
}

// OFF and PLY headers give element counts that CGAL's readers reserve memory for: a count the
// file cannot hold (an OFF header claiming 2e9 vertices in 100 bytes) would end in bad_alloc.
// Every vertex and face takes at least 2 bytes per value in text and 1 in binary files.
void check_off_header(const std::string& path, const std::string& data) {
  std::istringstream in(data);
  std::string line;
  std::vector<std::pair<std::string, size_t>> words;  // token, line
  for (size_t n = 1; words.size() < 6 && std::getline(in, line); ++n)
    for (const std::string& w : tokens_of(line)) words.push_back({w, n});
  size_t k = 0;
  if (k < words.size() && words[k].first.find("OFF") != std::string::npos) {
    if (words[k].first == "nOFF") ++k;  // a dimension follows
    ++k;
  }
  uint64_t count[2];
  if (k < words.size() && words[k].first == "BINARY") {
    // The counts follow the header line as big-endian 32-bit integers.
    const size_t at = data.find('\n', data.find("BINARY")) + 1;
    if (at == 0 || at + 8 > data.size()) return;  // CGAL reports the short file
    for (int c = 0; c < 2; ++c) {
      const auto* b = reinterpret_cast<const unsigned char*>(data.data() + at + 4 * c);
      count[c] = uint64_t(b[0]) << 24 | uint64_t(b[1]) << 16 | uint64_t(b[2]) << 8 | b[3];
    }
  } else {
    if (k + 1 >= words.size()) return;  // CGAL reports the short header
    for (int c = 0; c < 2; ++c) {
      const std::string& w = words[k + size_t(c)].first;
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(w.c_str(), &end, 10);
      if (*end != '\0' || errno == ERANGE || v < 0)
        fail_at(path, words[k + size_t(c)].second,
                "the header's " + std::string(c ? "face" : "vertex") + " count '" + shown(w) +
                    "' is not a count");
      count[c] = uint64_t(v);
    }
  }
  // 3 coordinates a vertex, a size and 3 indices a face.
  if (count[0] > data.size() || count[1] > data.size() ||
      6 * count[0] + 8 * count[1] > data.size() + 1)
    fail_at(path, words[k].second,
            "the header claims " + std::to_string(count[0]) + " vertices and " +
                std::to_string(count[1]) + " faces; a file of " + std::to_string(data.size()) +
                " bytes cannot hold them");
}

// ASCII OFF, our own rather than CGAL's: CGAL converts colours with out-of-range casts (a
// colour 65025 is undefined behaviour) and trusts its counts. One vertex or face per line, as
// every writer we know does: a vertex's first three numbers are its position (normals,
// colours and texture coordinates after them are ignored), a face is "n i1 ... in" with
// optional colour values after. The header's counts must match what follows.
void read_off(const std::string& path, const std::string& data, point_list& points,
              polygon_list& polygons) {
  std::istringstream in(data);
  std::string line;
  size_t n = 0;
  std::vector<std::string> t;
  const auto next = [&] {  // the next line with tokens; false at the end
    while (std::getline(in, line)) {
      ++n;
      t = tokens_of(line);
      if (!t.empty()) return true;
    }
    return false;
  };
  const auto number = [&](const std::string& w, const char* what) {
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (w.empty() || *end != '\0' || !std::isfinite(v))
      fail_at(path, n, std::string(what) + " '" + shown(w) + "' is not a finite number");
    return v;
  };
  const auto count = [&](const std::string& w, const char* what) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(w.c_str(), &end, 10);
    if (w.empty() || *end != '\0' || errno == ERANGE || v < 0)
      fail_at(path, n, std::string("the ") + what + " '" + shown(w) + "' is not a count");
    return uint64_t(v);
  };
  if (!next()) throw mesh_io_error(path + ": empty OFF file");
  size_t k = 0;
  const std::string& key = t[0];
  if (key.size() >= 3 && key.compare(key.size() - 3, 3, "OFF") == 0) {
    const std::string prefix = key.substr(0, key.size() - 3);
    if (prefix.find_first_of("4n") != std::string::npos)
      fail_at(path, n, "'" + shown(key) + "': only 3-D OFF files are read");
    if (prefix.find_first_not_of("STCN") != std::string::npos)
      fail_at(path, n, "'" + shown(key) + "' is not an OFF keyword");
    ++k;
    if (k < t.size() && t[k] == "BINARY")
      fail_at(path, n, "binary OFF is not read: write ASCII OFF, STL, OBJ or PLY");
    if (k == t.size()) {  // the counts are on the next line
      if (!next()) fail_at(path, n, "the header's counts are missing");
      k = 0;
    }
  }
  if (t.size() < k + 2) fail_at(path, n, "the header needs a vertex and a face count");
  const uint64_t nv = count(t[k], "vertex count"), nf = count(t[k + 1], "face count");
  points.reserve(size_t(std::min<uint64_t>(nv, data.size() / 6)));
  for (uint64_t v = 0; v < nv; ++v) {
    if (!next())
      fail_at(path, n, "the header promises " + std::to_string(nv) + " vertices, the file ends after " +
                           std::to_string(v));
    if (t.size() < 3) fail_at(path, n, "a vertex needs 3 coordinates");
    points.emplace_back(number(t[0], "coordinate"), number(t[1], "coordinate"),
                        number(t[2], "coordinate"));
  }
  for (uint64_t f = 0; f < nf; ++f) {
    if (!next())
      fail_at(path, n, "the header promises " + std::to_string(nf) + " faces, the file ends after " +
                           std::to_string(f));
    const uint64_t size = count(t[0], "face's vertex count");
    if (size < 3) fail_at(path, n, "a face needs at least 3 vertices, this one has " + std::to_string(size));
    if (size > t.size() - 1)
      fail_at(path, n, "the face claims " + std::to_string(size) + " vertices, the line holds " +
                           std::to_string(t.size() - 1));
    std::vector<std::size_t> face;
    for (uint64_t i = 1; i <= size; ++i) {
      char* end = nullptr;
      errno = 0;
      const long long index = std::strtoll(t[i].c_str(), &end, 10);
      if (*end != '\0' || errno == ERANGE || index < 0 || uint64_t(index) >= nv)
        fail_at(path, n, "index " + shown(t[i]) + " out of range (the file has " +
                             std::to_string(nv) + " vertices, counted from 0)");
      face.push_back(size_t(index));
    }
    polygons.push_back(std::move(face));
  }
}

void check_ply_header(const std::string& path, const std::string& data) {
  const size_t header_end = data.find("end_header");
  if (header_end == std::string::npos) return;  // CGAL reports it
  const uint64_t body = data.size() - header_end;
  std::istringstream in(data.substr(0, header_end));
  std::string line;
  uint64_t needed = 0, count = 0, properties = 0;
  size_t element_line = 0;
  const auto close_element = [&] {
    if (count <= body) needed += count * std::max<uint64_t>(properties, 1);
    if (count > body || needed > body)
      fail_at(path, element_line,
              "the header declares " + std::to_string(count) +
                  " elements here; the file's data (" + std::to_string(body) +
                  " bytes) cannot hold them");
    count = properties = 0;
  };
  for (size_t n = 1; std::getline(in, line); ++n) {
    const std::vector<std::string> t = tokens_of(line);
    if (t.size() >= 3 && t[0] == "element") {
      close_element();
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(t[2].c_str(), &end, 10);
      if (*end != '\0' || errno == ERANGE || v < 0)
        fail_at(path, n, "element count '" + shown(t[2]) + "' is not a count");
      count = uint64_t(v);
      element_line = n;
    } else if (!t.empty() && t[0] == "property") {
      ++properties;
    }
  }
  close_element();
}

}  // namespace

triangle_mesh read_mesh_file(const std::string& path) {
  // Only a regular file within the size limit (not a FIFO, a device or a 2 GiB file).
  std::string data;
  try {
    data = read_input_file(path, max_mesh_bytes, "a mesh file");
  } catch (const input_file_error& e) {
    throw mesh_io_error(e.what());
  }
  point_list points;
  polygon_list polygons;
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".stl") {
    read_stl(path, data, points, polygons);
  } else if (ext == ".obj") {
    read_obj(path, data, points, polygons);
  } else if (ext == ".off") {
    check_off_header(path, data);
    read_off(path, data, points, polygons);
  } else {
    // CGAL reads the bytes already read and checked, not the path again.
    if (ext == ".ply") check_ply_header(path, data);
    std::istringstream in(data, std::ios::in | std::ios::binary);
    bool ok = false;
    try {
      const auto np = CGAL::parameters::verbose(false);
      if (ext == ".ply") ok = CGAL::IO::read_PLY(in, points, polygons, np);
      else if (ext == ".ts") ok = CGAL::IO::read_GOCAD(in, points, polygons, np);
      else throw mesh_io_error(path + ": unsupported mesh format (use .stl, .obj, .ply, .off or .ts)");
    } catch (const std::bad_alloc&) {
      throw mesh_io_error(path + ": cannot read mesh: out of memory (counts beyond the file?)");
    } catch (const mesh_io_error&) {
      throw;
    } catch (const std::exception& e) {
      throw mesh_io_error(path + ": cannot read mesh: " + e.what());
    }
    if (!ok) throw mesh_io_error(path + ": cannot read mesh (malformed file)");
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
    // The shortest text that reads back as the very double stored: nothing lost (9 digits
    // moved vertices) and no noise digits (17 digits print 0.1 as 0.10000000000000001).
    const auto number = [](double v) {
      char buf[32];
      const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
      return std::string(buf, end);
    };
    for (const auto& part : parts)
      for (const vec3& p : part.mesh->positions)
        out << "v " << number(p.x()) << ' ' << number(p.y()) << ' ' << number(p.z()) << '\n';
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
    out.close();  // a full disk often shows only when the buffer is flushed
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
