// Checks of a built scene that would run but waste the run: sources or detectors shut inside
// a closed black (absorber) object, whose light can never get out or in. Each finding is a
// warning naming the source or detector and the object.
#pragma once

#include <string>
#include <vector>

#include "core/scene.h"

namespace lg {

std::vector<std::string> scene_warnings(const scene& s);

// Ray-parity point-in-mesh test for a closed mesh (exact enough away from the surface).
bool point_inside_closed_mesh(const triangle_mesh& m, const vec3& p);

}  // namespace lg
