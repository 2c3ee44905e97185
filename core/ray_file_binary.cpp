// Binary ray files, both little-endian with IEEE 754 single-precision floats.
//
// IES TM-25 (TM-25-13, read also for TM-25-20 files, which keep the layout). The standard's
// text is not public; this layout follows the public descriptions of it (the open readers
// JuliusMuschaweck/TM25RaySetTools and holg/tm25ray, whose docs give byte offsets checked
// against vendor files and the standard's table 4-2):
//   0 "TM25"; 4 i32 version (2013 or 2020); 8 i32 creation method; 12 f32 luminous flux (lm,
//   NaN or 0: unknown); 16 f32 radiant flux (W); 20 u64 ray count; 28 char[28] date; 56 i32
//   start-position flag; 60 i32 spectral identifier (0 none, 1 one wavelength, 2 per ray, 3 one
//   table, 4 a table per ray); 64/68/72 f32 wavelength, min, max; 76 i32 spectral tables; 80
//   i32 additional per-ray items; 84 i32 additional text bytes; reserved to 256.
//   256 8 x i32 flags (0/1): position, direction, radiant flux, wavelength, luminous flux,
//   Stokes, tristimulus, spectrum index. 288: 9 text fields of 4000 bytes (UTF-32).
//   36288: for spectral identifiers 3 and 4, the tables (i32 count, then count (f32 nm, f32
//   value) pairs), the block zero-padded to a multiple of 32 bytes; then 512 bytes per
//   additional item's name; then the additional text. Then the rays, 4 bytes a column: x y z
//   kx ky kz [radiant flux] [wavelength] [luminous flux] [S1 S2 S3 ex ey ez] [X Z] [spectrum
//   index] [additional items]. Positions are in mm.
// Assumed where the descriptions are silent: position and direction columns must be present
// (far-field files without start points are refused); the luminous-flux column is used when
// present, else the radiant one as relative weights; the file must end with the last ray.
//
// LightTools binary (.ray), from the same public sources: 0 "LTRF"; 4 u32 major version (2);
// 8 minor; 12 u32 data type (0 radiometric W, 1 photometric lm); 16 u32 far field (0: rays
// have start points); 20 u32 colour (0 none, 2 wavelength per ray); 24 u32 length unit (0
// system, 1 mm, 2 cm, 3 m, 4 in, 5 ft, 6 um, 7 nm); 28 3 x f32 origin; 40 f32 total flux;
// then records x y z kx ky kz flux [nm]; then "LTRFEND". Refused (meaning not public): version
// 3 (polarisation), tristimulus colour, far-field files, and a non-zero origin.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "core/ray_file.h"

namespace lg {
namespace {

// Little-endian reads, bounds-checked by the callers.
uint32_t u32_at(const std::string& b, size_t i) {
  const auto* p = reinterpret_cast<const unsigned char*>(b.data() + i);
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
int32_t i32_at(const std::string& b, size_t i) { return int32_t(u32_at(b, i)); }
float f32_at(const std::string& b, size_t i) {
  const uint32_t u = u32_at(b, i);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
uint64_t u64_at(const std::string& b, size_t i) { return uint64_t(u32_at(b, i)) | uint64_t(u32_at(b, i + 4)) << 32; }

std::string at_byte(const std::string& path, size_t offset, const char* field) {
  return path + ": byte " + std::to_string(offset) + " (" + field + ")";
}

void need(const std::string& b, size_t end, const std::string& path, const char* what) {
  if (b.size() < end)
    throw ray_file_error(path + ": truncated: " + what + " needs " + std::to_string(end) + " bytes, the file has " +
                         std::to_string(b.size()));
}

// Reads n records of `columns` floats from `start`; the flux and wavelength columns given (-1:
// none).
void read_records(const std::string& b, size_t start, uint64_t n, int columns, int flux_col, int nm_col,
                  const std::string& path, ray_set& out) {
  out.rays.reserve(n);
  out.data_offset = start;
  out.record_bytes = uint64_t(columns) * 4;
  for (uint64_t k = 0; k < n; ++k) {
    const size_t o = start + size_t(k) * size_t(columns) * 4;
    ray_record r{f32_at(b, o), f32_at(b, o + 4), f32_at(b, o + 8), 0, 0, 0, f32_at(b, o + 4 * size_t(flux_col)),
                 nm_col >= 0 ? f32_at(b, o + 4 * size_t(nm_col)) : std::nanf("")};
    // The message prefix is made only for a bad ray (finish_ray throws): 75 million strings
    // would cost more than the rays.
    try {
      finish_ray(r, f32_at(b, o + 12), f32_at(b, o + 16), f32_at(b, o + 20), "");
    } catch (const ray_file_error& e) {
      throw ray_file_error(path + ": ray " + std::to_string(k) + " (byte " + std::to_string(o) + ")" + e.what());
    }
    out.rays.push_back(r);
  }
}

struct tm25_layout {
  uint64_t n = 0;
  size_t offset = 0;  // of the first ray
  int columns = 0;
  int flag[8] = {};
};

tm25_layout tm25_header(const std::string& b, const std::string& path) {
  need(b, 36288, path, "the TM-25 header");
  if (b.compare(0, 4, "TM25") != 0) throw ray_file_error(at_byte(path, 0, "file type") + ": not 'TM25'");
  const int32_t version = i32_at(b, 4);
  if (version != 2013 && version != 2020)
    throw ray_file_error(at_byte(path, 4, "version") + ": " + std::to_string(version) + " (known: 2013, 2020)");
  tm25_layout L;
  L.n = u64_at(b, 20);
  const int32_t spectral = i32_at(b, 60), tables = i32_at(b, 76), items = i32_at(b, 80), text = i32_at(b, 84);
  if (spectral < 0 || spectral > 4)
    throw ray_file_error(at_byte(path, 60, "spectral data identifier") + ": " + std::to_string(spectral) + " (0 to 4)");
  if (items < 0 || items > 1000) throw ray_file_error(at_byte(path, 80, "additional items") + ": " + std::to_string(items));
  if (text < 0) throw ray_file_error(at_byte(path, 84, "additional text size") + ": negative");
  static const char* const flag_names[8] = {"position flag", "direction flag", "radiant flux flag", "wavelength flag",
                                            "luminous flux flag", "Stokes flag", "tristimulus flag", "spectrum index flag"};
  int* flag = L.flag;
  for (int i = 0; i < 8; ++i) {
    flag[i] = i32_at(b, 256 + 4 * size_t(i));
    if (flag[i] != 0 && flag[i] != 1)
      throw ray_file_error(at_byte(path, 256 + 4 * size_t(i), flag_names[i]) + ": " + std::to_string(flag[i]) + " (0 or 1)");
  }
  if (!flag[0] || !flag[1])
    throw ray_file_error(at_byte(path, 256, "position/direction flags") + ": rays without start points or directions are not supported");
  if (!flag[2] && !flag[4]) throw ray_file_error(at_byte(path, 264, "flux flags") + ": the rays carry no flux");

  // The spectral tables, their padding, the additional names and text: the rays follow.
  uint64_t o = 36288;
  if (spectral == 3 || spectral == 4) {
    if (tables < 1 || tables > 1'000'000)
      throw ray_file_error(at_byte(path, 76, "spectral tables") + ": " + std::to_string(tables));
    for (int t = 0; t < tables; ++t) {
      need(b, o + 4, path, "a spectral table");
      const int32_t count = i32_at(b, size_t(o));
      if (count < 0 || count > 100'000'000)
        throw ray_file_error(at_byte(path, size_t(o), "spectral table size") + ": " + std::to_string(count));
      o += 4 + 8 * uint64_t(count);
      if (o > b.size()) need(b, o, path, "the spectral tables");
    }
    o = 36288 + (o - 36288 + 31) / 32 * 32;
  }
  o += 512 * uint64_t(items) + uint64_t(uint32_t(text));
  L.columns = 6 + flag[2] + flag[3] + flag[4] + 6 * flag[5] + 2 * flag[6] + flag[7] + items;
  const uint64_t record = 4 * uint64_t(L.columns);
  if (L.n == 0) throw ray_file_error(at_byte(path, 20, "ray count") + ": no rays");
  // The bytes the header asks for, in floating point: n x record can pass 2^64 and wrap.
  const uint64_t have = b.size() - std::min<uint64_t>(b.size(), o);
  if (o > b.size() || L.n > have / record || o + L.n * record != b.size()) {
    const bool fits = L.n <= (UINT64_MAX - o) / record;  // o + n x record in 64 bits
    char approx[48];
    std::snprintf(approx, sizeof approx, "about %.3g", double(o) + double(L.n) * double(record));
    throw ray_file_error(path + ": " + std::to_string(L.n) + " rays of " + std::to_string(record) +
                         " bytes from byte " + std::to_string(o) + " need " +
                         (fits ? std::to_string(o + L.n * record) : std::string(approx)) +
                         " bytes, the file has " + std::to_string(b.size()));
  }
  L.offset = size_t(o);
  return L;
}

struct lighttools_layout {
  uint64_t n = 0;
  int columns = 0;
  uint32_t type = 0, colour = 0, unit = 0;
};

lighttools_layout lighttools_header(const std::string& b, const std::string& path) {
  need(b, 44 + 7, path, "the LightTools header and trailer");
  if (b.compare(0, 4, "LTRF") != 0) throw ray_file_error(at_byte(path, 0, "file type") + ": not 'LTRF'");
  if (u32_at(b, 4) != 2)
    throw ray_file_error(at_byte(path, 4, "major version") + ": " + std::to_string(u32_at(b, 4)) + " (supported: 2)");
  lighttools_layout L;
  L.type = u32_at(b, 12);
  const uint32_t far = u32_at(b, 16);
  L.colour = u32_at(b, 20);
  L.unit = u32_at(b, 24);
  if (L.type > 1) throw ray_file_error(at_byte(path, 12, "data type") + ": " + std::to_string(L.type) + " (0 or 1)");
  if (far != 0) throw ray_file_error(at_byte(path, 16, "far field") + ": rays without start points are not supported");
  if (L.colour != 0 && L.colour != 2)
    throw ray_file_error(at_byte(path, 20, "colour info") + ": " + std::to_string(L.colour) + " (supported: 0, 2)");
  if (L.unit > 7) throw ray_file_error(at_byte(path, 24, "length unit") + ": " + std::to_string(L.unit) + " (0 to 7)");
  for (size_t i = 28; i < 40; i += 4)
    if (f32_at(b, i) != 0.0f) throw ray_file_error(at_byte(path, i, "origin") + ": non-zero origins are not supported");
  if (b.compare(b.size() - 7, 7, "LTRFEND") != 0) throw ray_file_error(path + ": no 'LTRFEND' at the end");
  L.columns = L.colour == 2 ? 8 : 7;
  const size_t body = b.size() - 44 - 7, record = 4 * size_t(L.columns);
  if (body % record != 0)
    throw ray_file_error(path + ": " + std::to_string(body) + " bytes of rays is not a whole number of " +
                         std::to_string(record) + "-byte records");
  if (body == 0) throw ray_file_error(path + ": no rays");
  L.n = body / record;
  return L;
}

}  // namespace

uint64_t tm25_ray_count(const std::string& b, const std::string& path) { return tm25_header(b, path).n; }
uint64_t lighttools_ray_count(const std::string& b, const std::string& path) { return lighttools_header(b, path).n; }

ray_set read_tm25_rays(const std::string& b, const std::string& path) {
  const tm25_layout L = tm25_header(b, path);
  const int* flag = L.flag;
  ray_set out;
  out.format = "tm25";
  out.mm_per_unit = 1.0;
  out.photometric = flag[4] == 1;
  out.has_wavelength = flag[3] == 1;
  const float lm = f32_at(b, 12);
  if (std::isfinite(lm) && lm > 0.0f) out.header_flux_lm = lm;
  const int flux_col = flag[4] ? 6 + flag[2] + flag[3] : 6;
  read_records(b, L.offset, L.n, L.columns, flux_col, flag[3] ? 6 + flag[2] : -1, path, out);
  return out;
}

ray_set read_lighttools_rays(const std::string& b, const std::string& path) {
  const lighttools_layout L = lighttools_header(b, path);
  static const double units_mm[8] = {0.0, 1.0, 10.0, 1000.0, 25.4, 304.8, 1e-3, 1e-6};
  ray_set out;
  out.format = "lighttools";
  out.photometric = L.type == 1;
  out.has_wavelength = L.colour == 2;
  out.mm_per_unit = units_mm[L.unit];
  const float total = f32_at(b, 40);
  if (out.photometric && std::isfinite(total) && total > 0.0f) out.header_flux_lm = total;
  read_records(b, 44, L.n, L.columns, 6, L.colour == 2 ? 7 : -1, path, out);
  return out;
}

}  // namespace lg
