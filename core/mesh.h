// Triangle meshes with a surface role per face. Roles name parts of an object (e.g. "wall",
// "entrance") so that materials and detectors can refer to them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/math.h"

namespace lg {

struct triangle_mesh {
  std::vector<vec3> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<uint16_t> face_role;  // one per triangle, index into roles
  std::vector<std::string> roles{"surface"};

  size_t add_vertex(const vec3& p) {
    positions.push_back(p);
    return positions.size() - 1;
  }
  void add_triangle(size_t a, size_t b, size_t c, uint16_t role = 0) {
    triangles.push_back({uint32_t(a), uint32_t(b), uint32_t(c)});
    face_role.push_back(role);
  }
  uint16_t role_index(const std::string& name);  // adds the role if new
  void append(const triangle_mesh& other);        // merges roles by name
  std::string to_string() const;
};

// Checks that the mesh bounds a solid: every edge is shared by exactly two faces that use it
// in opposite directions, and no face is degenerate. Returns a message naming the first bad
// face, or nothing when the mesh is closed.
std::optional<std::string> check_closed(const triangle_mesh& m);

// Signed volume (mm^3); positive when faces wind counter-clockwise seen from outside.
double signed_volume(const triangle_mesh& m);
double surface_area(const triangle_mesh& m);
void flip_orientation(triangle_mesh& m);

}  // namespace lg
