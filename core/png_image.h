// 8-bit PNG files (greyscale or RGB) through libpng: deflate-compressed, with optional tEXt
// entries (e.g. the colour scale of a map), and decoding for tests and tools.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace lg {

using png_texts = std::vector<std::pair<std::string, std::string>>;  // tEXt key, text

// pixels: row-major, row 0 at the top, `channels` bytes per pixel (1 grey, 3 RGB). Throws
// std::invalid_argument when the size does not match the data.
std::vector<uint8_t> encode_png(int width, int height, int channels,
                                const std::vector<uint8_t>& pixels, const png_texts& text = {});

// One byte per pixel.
void write_png_grey(const std::string& path, int width, int height,
                    const std::vector<uint8_t>& pixels);
// Three bytes (r, g, b) per pixel.
void write_png_rgb(const std::string& path, int width, int height,
                   const std::vector<uint8_t>& pixels, const png_texts& text = {});

struct png_pixels {
  int width = 0, height = 0, channels = 0;  // channels 1 (grey), 2, 3 (RGB) or 4
  std::vector<uint8_t> pixels;              // row-major, row 0 at the top, 8 bits each
  png_texts text;
};
// Decodes any PNG libpng reads, expanded to 8 bits per channel (palette to RGB). Throws
// std::runtime_error on a malformed file.
png_pixels decode_png_bytes(const std::vector<uint8_t>& bytes);
png_pixels read_png(const std::string& path);

}  // namespace lg
