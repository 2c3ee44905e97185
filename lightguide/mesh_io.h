// Reading and writing triangle meshes (STL ASCII/binary, OBJ, PLY, OFF) through CGAL's IO.
#pragma once

#include <stdexcept>
#include <string>

#include "core/mesh.h"

namespace lg {

class mesh_io_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Polygons are fan-triangulated; duplicate points (STL stores each triangle's own) are merged.
// Throws mesh_io_error naming the file on failure.
triangle_mesh read_mesh_file(const std::string& path);
// Writes one group per role for OBJ; PLY and STL get plain triangles.
void write_mesh_file(const std::string& path, const triangle_mesh& m);

}  // namespace lg
