#include "cli/optimize_history.h"

#include <charconv>
#include <cmath>
#include <filesystem>

#include "cli/checkpoint_file.h"
#include "core/input_file.h"
#include "core/text_lines.h"

namespace lg {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Fields of a CSV line; double quotes around a field (the header's pointers) with "" inside.
std::vector<std::string> csv_split(std::string_view line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') f.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else f.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

std::string read_whole(const std::string& file, const char* what) {
  try {
    return read_input_file(file, max_spec_bytes, what);
  } catch (const input_file_error& e) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(file, ec))) throw spec_error(file + ": missing; nothing to resume");
    throw spec_error(e.what());
  }
}

}  // namespace

history_rows::history_rows(const std::string& file, const std::string& header) : file_(file) {
  const std::string text = read_whole(file, "a history file");
  line_cursor lines(text);
  std::string_view l;
  if (!lines.next(l) || l != header)
    throw spec_error(file + ":1: the columns are not this optimisation's (expected '" + printable_excerpt(header, 200) +
                     "', got '" + printable_excerpt(l, 200) + "')");
  names_ = csv_split(header);
  while (lines.next(l)) {
    if (l.empty() && lines.at_end()) break;
    std::vector<std::string> f = csv_split(l);
    if (f.size() != names_.size())
      throw spec_error(file + ":" + std::to_string(lines.line_number()) + ": a row has " + std::to_string(f.size()) +
                       " fields, the header " + std::to_string(names_.size()));
    rows_.push_back(std::move(f));
    lines_.push_back(lines.line_number());
  }
  for (size_t r = 0; r < rows_.size(); ++r) run(r);  // numbered 0, 1, 2, ...: no row twice or missing
}

void history_rows::fail(size_t row, size_t col, const std::string& what) const {
  throw spec_error(file_ + ":" + std::to_string(lines_[row]) + ": column " + printable_excerpt(names_[col], 80) + ": " +
                   what + ", got '" + printable_excerpt(rows_[row][col]) + "' (a damaged history: start afresh)");
}

int history_rows::run(size_t row) const {
  const int r = integer(row, 0, 0, 1'000'000);
  if (r != int(row))
    fail(row, 0, "the runs must be numbered 0, 1, 2, ... in order (this row should be run " + std::to_string(row) + ")");
  return r;
}

double history_rows::number(size_t row, size_t col) const {
  const std::string& t = rows_[row][col];
  if (t.empty()) return NAN;
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v)) fail(row, col, "not a number");
  return v;
}

uint64_t history_rows::count(size_t row, size_t col) const {
  const std::string& t = rows_[row][col];
  uint64_t v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || v == 0) fail(row, col, "not a count");
  return v;
}

int history_rows::integer(size_t row, size_t col, int lo, int hi) const {
  const std::string& t = rows_[row][col];
  int v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || v < lo || v > hi)
    fail(row, col, "not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

bool history_rows::flag(size_t row, size_t col) const {
  const std::string& t = rows_[row][col];
  if (t != "true" && t != "false") fail(row, col, "not true or false");
  return t == "true";
}

namespace {

json inputs_of(const design& d) {
  json inputs = json::array();
  for (const std::string& f : d.inputs)
    inputs.push_back({{"file", fs::absolute(f).lexically_normal().string()}, {"fingerprint", file_fingerprint(f)}});
  return inputs;
}

// The checksum over everything but itself.
std::string checksum_of(json state) {
  state.erase("checksum");
  return text_fingerprint(state.dump());
}

}  // namespace

json optimize_state(const json& spec, const std::string& file, const std::string& base_dir, uint64_t photons,
                    const design& base) {
  json s = {{"format", 2}, {"spec", spec}, {"spec_file", file}, {"base_dir", base_dir}, {"inputs", inputs_of(base)}};
  if (photons) s["photons"] = photons;
  s["checksum"] = checksum_of(s);
  return s;
}

json read_optimize_state(const std::string& dir) {
  const std::string file = (fs::path(dir) / "optimize.json").string();
  const std::string text = read_whole(file, "an optimisation state");
  const json s = json::parse(text, nullptr, false);
  const auto bad = [&](const std::string& why) -> spec_error {
    return spec_error(file + ": " + why + "; not an optimisation this lightguide can resume (start afresh)");
  };
  if (s.is_discarded() || !s.is_object()) throw bad("not valid JSON");
  if (!s.contains("format") || s["format"] != 2) throw bad("written by another version of lightguide");
  if (!s.contains("checksum") || !s["checksum"].is_string() || s["checksum"].get<std::string>() != checksum_of(s))
    throw bad("edited or damaged since optimize wrote it (its checksum does not match)");
  if (!s.contains("spec") || !s["spec"].is_object() || !s.contains("spec_file") || !s["spec_file"].is_string() ||
      !s.contains("base_dir") || !s["base_dir"].is_string() || !s.contains("inputs") || !s["inputs"].is_array() ||
      (s.contains("photons") && !s["photons"].is_number_unsigned()))
    throw bad("a key is missing or of the wrong type");
  return s;
}

void check_optimize_inputs(const json& state, const design& base, const std::string& dir) {
  const json now = inputs_of(base);
  const std::string where = (fs::path(dir) / "optimize.json").string();
  for (const json& was : state["inputs"]) {
    const std::string f = was.value("file", std::string());
    bool found = false;
    for (const json& n : now)
      if (n["file"] == f) {
        found = true;
        if (n["fingerprint"] != was.value("fingerprint", json()))
          throw spec_error(f + ": changed since the optimisation in " + dir +
                           " began (its runs read the old one); start afresh into a new folder");
      }
    if (!found) throw spec_error(where + ": the optimisation read " + f + ", which the spec no longer reads");
  }
  if (now.size() != state["inputs"].size())
    throw spec_error(where + ": the spec now reads other files than when the optimisation began; start afresh");
}

}  // namespace lg
