#include "core/png_image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace lg {
namespace {

void append_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + n);
}
void no_flush(png_structp) {}

struct read_cursor {
  const std::vector<uint8_t>* bytes;
  size_t pos;
};
void read_bytes(png_structp png, png_bytep data, png_size_t n) {
  auto* c = static_cast<read_cursor*>(png_get_io_ptr(png));
  if (c->pos + n > c->bytes->size()) png_error(png, "truncated PNG");
  std::memcpy(data, c->bytes->data() + c->pos, n);
  c->pos += n;
}

// libpng reports errors by longjmp: the function that calls setjmp holds no C++ object.
bool libpng_encode(std::vector<uint8_t>* out, int w, int h, int channels, png_bytep* rows,
                   png_text* text, int n_text) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, append_bytes, no_flush);
  png_set_compression_level(png, 9);  // maps are small; the smallest file wins
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8,
               channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);  // the colours are sRGB values
  if (n_text > 0) png_set_text(png, info, text, n_text);
  png_set_rows(png, info, rows);
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// As libpng_encode: setjmp in a function whose C++ objects all live in the caller.
bool libpng_decode(read_cursor* cursor, png_pixels* r) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, cursor, read_bytes);
  png_read_info(png, info);
  png_set_expand(png);  // palette to RGB, grey below 8 bits to 8, tRNS to alpha
  png_set_strip_16(png);
  png_read_update_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  const size_t stride = png_get_rowbytes(png, info);
  if (size_t(h) * stride > (size_t(1) << 31)) png_error(png, "image too large");
  r->width = int(w);
  r->height = int(h);
  r->channels = int(png_get_channels(png, info));
  r->pixels.resize(stride * h);  // a bad_alloc here cannot happen below the 2 GiB cap above
  for (png_uint_32 y = 0; y < h; ++y) png_read_row(png, r->pixels.data() + y * stride, nullptr);
  png_read_end(png, info);
  png_textp t = nullptr;
  int n = 0;
  png_get_text(png, info, &t, &n);
  for (int k = 0; k < n; ++k) r->text.emplace_back(t[k].key, std::string(t[k].text, t[k].text_length));
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  out.close();  // a full disk often shows only when the buffer is flushed
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

std::vector<uint8_t> encode_png(int w, int h, int channels, const std::vector<uint8_t>& px,
                                const png_texts& text) {
  if (w <= 0 || h <= 0 || (channels != 1 && channels != 3) ||
      px.size() != size_t(w) * size_t(h) * size_t(channels))
    throw std::invalid_argument("encode_png: size does not match the data");
  std::vector<uint8_t> out;
  std::vector<png_bytep> rows(static_cast<size_t>(h));
  for (int y = 0; y < h; ++y)
    rows[size_t(y)] = const_cast<png_bytep>(px.data() + size_t(y) * size_t(w) * size_t(channels));
  std::vector<png_text> entries(text.size());
  for (size_t k = 0; k < text.size(); ++k) {
    entries[k].compression = PNG_TEXT_COMPRESSION_NONE;
    entries[k].key = const_cast<char*>(text[k].first.c_str());
    entries[k].text = const_cast<char*>(text[k].second.c_str());
    entries[k].text_length = text[k].second.size();
  }
  if (!libpng_encode(&out, w, h, channels, rows.data(), entries.data(), int(entries.size())))
    throw std::runtime_error("encode_png: libpng failed");
  return out;
}

void write_png_grey(const std::string& path, int w, int h, const std::vector<uint8_t>& px) {
  write_bytes(path, encode_png(w, h, 1, px));
}

void write_png_rgb(const std::string& path, int w, int h, const std::vector<uint8_t>& px,
                   const png_texts& text) {
  write_bytes(path, encode_png(w, h, 3, px, text));
}

png_pixels decode_png_bytes(const std::vector<uint8_t>& bytes) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0)
    throw std::runtime_error("not a PNG file");
  png_pixels r;
  read_cursor cursor{&bytes, 0};
  if (!libpng_decode(&cursor, &r)) throw std::runtime_error("malformed PNG file");
  return r;
}

png_pixels read_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  try {
    return decode_png_bytes(bytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace lg
