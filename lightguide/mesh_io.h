// Reading and writing triangle meshes: STL (ASCII and binary) and OBJ with our readers, PLY,
// OFF and GOCAD .ts with CGAL's. Only regular files up to max_mesh_bytes (core/input_file.h).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace lg {

class mesh_io_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Polygons are fan-triangulated; duplicate points (STL stores each triangle's own) are merged.
// Throws mesh_io_error naming the file on failure, including non-finite vertices (index as in
// the file), faces referring to missing vertices ("FILE:LINE: index 1e20 out of range" for
// OBJ) and header counts the file cannot hold (OFF, PLY).
triangle_mesh read_mesh_file(const std::string& path);
// Writes one group per (non-empty) role for OBJ; PLY and STL get plain triangles.
void write_mesh_file(const std::string& path, const triangle_mesh& m);

struct named_mesh {
  std::string name;  // e.g. a geometry id
  const triangle_mesh* mesh;
};
// Several meshes in one file (.obj, .ply or .stl, by extension). OBJ gets one group "name/role"
// per mesh and role (empty roles are left out); PLY and STL get the merged triangles.
void write_mesh_file(const std::string& path, const std::vector<named_mesh>& parts);

}  // namespace lg
