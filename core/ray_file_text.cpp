// Plain-text ray files: one ray per line, `x y z dx dy dz flux [wavelength_nm]`, separated by
// whitespace and/or commas; `#` starts a comment. An optional first line of names (any order,
// case-insensitive) says which column is which:
//   x, y, z                 start point (file units, the spec's "units")
//   dx|kx|l, dy|ky|m, dz|kz|n   direction (any length but zero; normalised here)
//   flux|flux_lm|power      the ray's flux (lm), >= 0
//   wavelength_nm|wavelength|lambda   optional, nm
// This is also the way to bring in TracePro or other exports whose binary layout is not
// public: export (or convert) them as text columns.
#include <charconv>
#include <cmath>

#include "core/ray_file.h"
#include "core/text_lines.h"

namespace lg {
namespace {

enum column { c_x, c_y, c_z, c_dx, c_dy, c_dz, c_flux, c_wavelength, c_count };
const char* const column_names[c_count] = {"x", "y", "z", "dx", "dy", "dz", "flux", "wavelength_nm"};

int column_of(std::string name) {
  for (char& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
  static const std::pair<const char*, int> aliases[] = {
      {"x", c_x}, {"y", c_y}, {"z", c_z}, {"dx", c_dx}, {"kx", c_dx}, {"l", c_dx},
      {"dy", c_dy}, {"ky", c_dy}, {"m", c_dy}, {"dz", c_dz}, {"kz", c_dz}, {"n", c_dz},
      {"flux", c_flux}, {"flux_lm", c_flux}, {"power", c_flux}, {"wavelength_nm", c_wavelength},
      {"wavelength", c_wavelength}, {"lambda", c_wavelength}};
  for (const auto& [a, c] : aliases)
    if (name == a) return c;
  return -1;
}

// The line's fields, without the comment.
std::vector<std::string_view> split(std::string_view line) {
  const size_t hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (std::isspace(static_cast<unsigned char>(line[i])) || line[i] == ',')) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j])) && line[j] != ',') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

bool parse_number(std::string_view s, double& v) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
}

}  // namespace

ray_set read_text_rays(const std::string& text, const std::string& path) {
  ray_set out;
  out.format = "text";
  std::vector<int> layout;  // file column -> ray column
  bool first = true;
  // Lines end in \n, \r\n or a lone \r; a byte-order mark is skipped (core/text_lines.h).
  line_cursor lines(text);
  const uint64_t capacity = ray_capacity(text, path, "text");
  out.rays.reserve(size_t(capacity));
  out.line_of.reserve(size_t(capacity));
  for (std::string_view line; lines.next(line);) {
    const int line_no = lines.line_number();
    const std::vector<std::string_view> f = split(line);
    if (f.empty()) continue;
    // Made only for a message: a string per ray would cost more than the reading.
    const auto where = [&] { return path + ": line " + std::to_string(line_no); };
    // The header: a first line that starts with a name (a letter) names the columns.
    if (first && (std::isalpha(static_cast<unsigned char>(f[0][0])) || f[0][0] == '_') &&
        f[0] != "inf" && f[0] != "nan") {
      first = false;
      bool seen[c_count] = {};
      for (std::string_view name : f) {
        const int c = column_of(std::string(name));
        if (c < 0)
          throw ray_file_error(where() + ": unknown column name '" + printable_excerpt(name) +
                               "' (valid: x, y, z, dx|kx|l, dy|ky|m, dz|kz|n, flux|flux_lm|power, "
                               "wavelength_nm|wavelength|lambda)");
        if (seen[c]) throw ray_file_error(where() + ": column '" + column_names[c] + "' named twice");
        seen[c] = true;
        layout.push_back(c);
      }
      for (int c = 0; c < c_wavelength; ++c)
        if (!seen[c]) throw ray_file_error(where() + ": no column '" + column_names[c] + "'");
      out.has_wavelength = seen[c_wavelength];
      continue;
    }
    if (first) {
      first = false;
      if (f.size() != 7 && f.size() != 8)
        throw ray_file_error(where() + ": " + std::to_string(f.size()) +
                             " fields; a ray is x y z dx dy dz flux [wavelength_nm] (or name the "
                             "columns in a first line)");
      for (int c = 0; c < int(f.size()); ++c) layout.push_back(c);
      out.has_wavelength = f.size() == 8;
    }
    if (f.size() != layout.size())
      throw ray_file_error(where() + ": " + std::to_string(f.size()) + " fields, expected " +
                           std::to_string(layout.size()));
    double v[c_count] = {0, 0, 0, 0, 0, 0, 0, std::nan("")};
    for (size_t k = 0; k < f.size(); ++k)
      if (!parse_number(f[k], v[layout[k]]))
        throw ray_file_error(where() + ": field '" + column_names[layout[k]] + "': '" + printable_excerpt(f[k]) +
                             "' is not a finite number");
    if (v[c_flux] < 0.0) throw ray_file_error(where() + ": field 'flux': must be >= 0");
    ray_record r{float(v[c_x]), float(v[c_y]), float(v[c_z]), 0, 0, 0, float(v[c_flux]), float(v[c_wavelength])};
    try {
      finish_ray(r, v[c_dx], v[c_dy], v[c_dz], "");
    } catch (const ray_file_error& e) {
      throw ray_file_error(where() + e.what());
    }
    out.rays.push_back(r);
    out.line_of.push_back(uint32_t(line_no));
  }
  if (out.rays.empty()) throw ray_file_error(path + ": no rays");
  return out;
}

}  // namespace lg
