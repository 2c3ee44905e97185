// Ray files: the format dispatch and what all readers share (core/ray_file.h).
#include <cmath>

#include "core/ray_file.h"
#include "core/text_lines.h"

namespace lg {

double ray_set::flux_sum() const {
  double s = 0.0;
  for (const ray_record& r : rays) s += double(r.flux);
  return s;
}

void finish_ray(ray_record& r, double dx, double dy, double dz, const std::string& where) {
  const double n = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!std::isfinite(n)) throw ray_file_error(where + ": direction is not finite");
  // A direction this short cannot have come from a unit vector: zero, or garbage.
  if (!(n > 1e-6)) throw ray_file_error(where + ": direction (dx, dy, dz) is zero");
  if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z))
    throw ray_file_error(where + ": position is not finite (in single precision)");
  if (!std::isfinite(r.flux) || r.flux < 0.0f) throw ray_file_error(where + ": flux must be finite and >= 0");
  r.dx = float(dx / n), r.dy = float(dy / n), r.dz = float(dz / n);
}

std::string ray_set::location(size_t k) const {
  if (k < line_of.size()) return "line " + std::to_string(line_of[k]);
  return "ray " + std::to_string(k) + " (byte " + std::to_string(data_offset + uint64_t(k) * record_bytes) + ")";
}

namespace {

std::string resolved_format(const std::string& bytes, const std::string& path, const std::string& format) {
  if (format == "auto") {
    // By signature first (binary files carry one), then text.
    if (bytes.compare(0, 4, "TM25") == 0) return "tm25";
    if (bytes.compare(0, 4, "LTRF") == 0) return "lighttools";
    return "text";
  }
  if (format == "text" || format == "tm25" || format == "lighttools") return format;
  throw ray_file_error(path + ": unknown ray file format '" + printable_excerpt(format) +
                       "' (valid: auto, text, tm25, lighttools)");
}

}  // namespace

ray_set read_ray_file(const std::string& bytes, const std::string& path, const std::string& format) {
  const std::string f = resolved_format(bytes, path, format);
  if (f == "text") return read_text_rays(bytes, path);
  if (f == "tm25") return read_tm25_rays(bytes, path);
  return read_lighttools_rays(bytes, path);
}

uint64_t ray_capacity(const std::string& bytes, const std::string& path, const std::string& format) {
  const std::string f = resolved_format(bytes, path, format);
  if (f == "text") {
    // Every line ending, or a lone last line: \n, \r\n and \r all end one line.
    uint64_t lines = 1;
    for (size_t i = 0; i < bytes.size(); ++i)
      if (bytes[i] == '\n' || (bytes[i] == '\r' && (i + 1 == bytes.size() || bytes[i + 1] != '\n'))) ++lines;
    return lines;
  }
  if (f == "tm25") return tm25_ray_count(bytes, path);
  return lighttools_ray_count(bytes, path);
}

}  // namespace lg
