// Checks of a built scene that would run but waste the run or bias it: sources or detectors
// shut inside a closed black (absorber) object, whose light can never get out or in, and area
// sources (lambertian_disc, lambertian_rect) that a surface passes through, part of them inside
// a solid or behind a wall. Each finding is a warning naming the source or detector and the
// object.
#pragma once

#include <string>
#include <vector>

#include "core/scene.h"

namespace lg {

// Needs a committed scene (it casts rays through it).
std::vector<std::string> scene_warnings(const scene& s);

}  // namespace lg
