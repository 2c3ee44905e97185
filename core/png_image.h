// 8-bit greyscale PNG for previews, written without external libraries (stored deflate
// blocks): previews are small, and this keeps the dependency list short.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lg {

// pixels: row-major, row 0 at the top, one byte per pixel.
void write_png_grey(const std::string& path, int width, int height,
                    const std::vector<uint8_t>& pixels);

// Tone-maps linear values to 8 bits: scales the 99th percentile to white, sRGB-style gamma.
std::vector<uint8_t> tone_map(const std::vector<float>& values);

}  // namespace lg
