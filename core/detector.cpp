#include "core/detector.h"

#include <cstdio>

namespace lg {

std::string irradiance_plane::to_string() const {
  char b[256];
  std::snprintf(b, sizeof b, "irradiance_plane[%s, %g x %g mm, %d x %d cells, %s]", id.c_str(),
                width, height, nx, ny, absorbing ? "absorbing" : "virtual");
  return b;
}

}  // namespace lg
