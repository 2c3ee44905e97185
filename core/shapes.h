// Tessellated primitive shapes. Closed shapes are oriented with outward normals.
#pragma once

#include "core/mesh.h"

namespace lg {

// Axis-aligned box; roles "surface".
triangle_mesh make_box(const vec3& center, const vec3& size);
// Closed cylinder from base along axis; roles "side", "base_cap", "top_cap".
triangle_mesh make_cylinder(const vec3& base, const vec3& axis, double radius, double length,
                            int segments);
// Rectangle centred at center, normal n (front side), "up" direction for its local y; size (w, h).
triangle_mesh make_rectangle(const vec3& center, const vec3& normal, const vec3& up, double width,
                             double height);
// Disc with front side along normal.
triangle_mesh make_disc(const vec3& center, const vec3& normal, double radius, int segments);

// UV sphere with `segments` around and segments / 2 rings, outward normals; role "surface".
triangle_mesh make_sphere(const vec3& center, double radius, int segments);

}  // namespace lg
