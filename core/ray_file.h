// Ray files: measured or simulated rays (start point, direction, flux, optional wavelength) as
// goniophotometers and LED makers ship them. Readers for plain text (core/ray_file_text.cpp),
// IES TM-25 and LightTools binary (core/ray_file_binary.cpp); the source that emits them is
// core/sources/ray_file.cpp. Coordinates stay in the file's units and frame here.
#pragma once

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace lg {

// "PATH: line 12: field 'dz': ..." (text) or "PATH: ray 7 (byte 36732): ..." (binary).
class ray_file_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr uint64_t max_ray_file_bytes = 2ull << 30;  // 2 GiB: ~75 million TM-25 rays

// Single precision, as TM-25 and LightTools store them (32 bytes a ray).
struct ray_record {
  float x, y, z;     // start point, file units
  float dx, dy, dz;  // unit direction (normalised by the reader)
  float flux;        // >= 0; lm when ray_set::photometric, else relative weights (W)
  float wavelength_nm;  // NaN when the file has none
};

struct ray_set {
  std::vector<ray_record> rays;
  std::string format;            // "text", "tm25", "lighttools"
  bool photometric = true;       // the flux column is in lm (else radiometric, W)
  bool has_wavelength = false;
  double mm_per_unit = 0.0;      // the file's own length unit, 0 when it does not say
  double header_flux_lm = std::numeric_limits<double>::quiet_NaN();  // binary headers, NaN: none
  // Where ray k came from, for messages about it after reading: text, its line
  // (line_of[k]); binary, its record at data_offset + k * record_bytes.
  std::vector<uint32_t> line_of;
  uint64_t data_offset = 0, record_bytes = 0;
  double flux_sum() const;
  // "line 12" (text) or "ray 7 (byte 36732)" (binary).
  std::string location(size_t k) const;
};

// At most how many rays the bytes can hold in that format (text: its lines; binary: the
// header's count, checked against the size), without reading them: what the memory budget is
// checked against before anything is built. Throws ray_file_error as the readers do.
uint64_t ray_capacity(const std::string& bytes, const std::string& path, const std::string& format);
// Bytes a ray set of n rays and its source hold (records, line numbers, cumulative flux).
inline uint64_t ray_set_memory_bytes(uint64_t n) { return n * (sizeof(ray_record) + 4 + 8); }

// format: "auto" (TM-25 by its "TM25" signature, LightTools by "LTRF", else text), "text",
// "tm25" or "lighttools". `path` names the file in messages only. Throws ray_file_error; an
// empty file or one without rays is an error, so is a zero or non-finite direction.
ray_set read_ray_file(const std::string& bytes, const std::string& path, const std::string& format);
ray_set read_text_rays(const std::string& text, const std::string& path);
ray_set read_tm25_rays(const std::string& bytes, const std::string& path);
ray_set read_lighttools_rays(const std::string& bytes, const std::string& path);
// The binary headers' ray counts, checked against the file's size.
uint64_t tm25_ray_count(const std::string& bytes, const std::string& path);
uint64_t lighttools_ray_count(const std::string& bytes, const std::string& path);

// Validates and normalises one ray's direction; `where` prefixes the message.
void finish_ray(ray_record& r, double dx, double dy, double dz, const std::string& where);

}  // namespace lg
