#include "core/png_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace lg {
namespace {

uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc = 0xffffffffu) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xff] ^ (crc >> 8);
  return crc;
}

void put32(std::vector<uint8_t>& v, uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(uint8_t(x >> s));
}

void chunk(std::ofstream& out, const char* type, const std::vector<uint8_t>& data) {
  std::vector<uint8_t> buf;
  put32(buf, uint32_t(data.size()));
  buf.insert(buf.end(), type, type + 4);
  buf.insert(buf.end(), data.begin(), data.end());
  std::vector<uint8_t> crc;
  put32(crc, crc32(buf.data() + 4, buf.size() - 4) ^ 0xffffffffu);
  out.write(reinterpret_cast<const char*>(buf.data()), std::streamsize(buf.size()));
  out.write(reinterpret_cast<const char*>(crc.data()), 4);
}

}  // namespace

void write_png_grey(const std::string& path, int w, int h, const std::vector<uint8_t>& px) {
  if (w <= 0 || h <= 0 || px.size() != size_t(w) * size_t(h))
    throw std::invalid_argument("write_png_grey: size does not match the data");
  std::vector<uint8_t> raw;  // each row: filter byte 0, then the pixels
  raw.reserve(size_t(h) * (size_t(w) + 1));
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), px.begin() + ptrdiff_t(y) * w, px.begin() + ptrdiff_t(y + 1) * w);
  }
  // zlib stream of stored (uncompressed) deflate blocks, with an Adler-32 trailer.
  std::vector<uint8_t> z = {0x78, 0x01};
  for (size_t pos = 0; pos < raw.size() || pos == 0;) {
    const size_t n = std::min<size_t>(65535, raw.size() - pos);
    z.push_back(pos + n == raw.size() ? 1 : 0);
    z.push_back(uint8_t(n & 0xff));
    z.push_back(uint8_t(n >> 8));
    z.push_back(uint8_t(~n & 0xff));
    z.push_back(uint8_t((~n >> 8) & 0xff));
    z.insert(z.end(), raw.begin() + ptrdiff_t(pos), raw.begin() + ptrdiff_t(pos + n));
    pos += n;
    if (n == 0) break;
  }
  uint32_t a = 1, b = 0;
  for (uint8_t c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  put32(z, (b << 16) | a);

  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  static const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  out.write(reinterpret_cast<const char*>(signature), 8);
  std::vector<uint8_t> ihdr;
  put32(ihdr, uint32_t(w));
  put32(ihdr, uint32_t(h));
  ihdr.insert(ihdr.end(), {8, 0, 0, 0, 0});  // 8-bit greyscale, deflate, no interlace
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
  out.close();  // a full disk often shows only when the buffer is flushed
  if (!out) throw std::runtime_error(path + ": write failed");
}

std::vector<uint8_t> tone_map(const std::vector<float>& v) {
  std::vector<float> sorted;
  for (float x : v)
    if (std::isfinite(x) && x > 0.0f) sorted.push_back(x);
  float white = 1.0f;
  if (!sorted.empty()) {
    const size_t k = std::min(sorted.size() - 1, size_t(0.99 * double(sorted.size())));
    std::nth_element(sorted.begin(), sorted.begin() + ptrdiff_t(k), sorted.end());
    white = sorted[k] > 0.0f ? sorted[k] : 1.0f;
  }
  std::vector<uint8_t> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const double x = std::clamp(std::isfinite(v[i]) ? double(v[i]) / white : 0.0, 0.0, 1.0);
    const double g = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
    out[i] = uint8_t(std::lround(255.0 * g));
  }
  return out;
}

}  // namespace lg
