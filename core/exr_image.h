// Single-channel float images written as OpenEXR (channel "Y", so viewers show it as luminance).
#pragma once

#include <string>
#include <vector>

namespace lg {

// values are row-major with row 0 at the image top.
void write_exr_luminance(const std::string& path, int width, int height,
                         const std::vector<float>& values);

}  // namespace lg
