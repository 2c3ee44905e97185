#include "lightguide/spec_node.h"

#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

namespace lg {
namespace {

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// "in [lo, hi]", "> lo", ... as the range messages read.
std::string range_text(double lo, double hi, bool lo_open = false, bool hi_open = false) {
  if (std::isinf(hi)) return std::string(lo_open ? "> " : ">= ") + format_number(lo);
  if (std::isinf(lo)) return std::string(hi_open ? "< " : "<= ") + format_number(hi);
  return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

std::string show(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

}  // namespace

std::string json_type_name(const json& v) {
  switch (v.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: return "an integer";
    case json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

namespace {

// "FILE:LINE:COLUMN: reason", the line (at most 100 characters around the column) and a caret
// under the column (Tungsten's habit). byte is 0-based.
std::string located_message(const std::string& text, const std::string& file, size_t byte,
                            const std::string& reason) {
  byte = std::min(byte, text.size());
  size_t line = 1, line_start = 0;
  for (size_t i = 0; i < byte; ++i)
    if (text[i] == '\n') ++line, line_start = i + 1;
  const size_t line_end = std::min(text.find('\n', line_start), text.size());
  const size_t column = byte - line_start + 1;
  size_t from = line_start, to = line_end;
  if (to - from > 100) {
    from = column - 1 >= 50 ? byte - 50 : line_start;
    to = std::min(line_end, from + 100);
  }
  std::ostringstream msg;
  msg << file << ":" << line << ":" << column << ": " << reason << "\n  "
      << text.substr(from, to - from) << "\n  " << std::string(byte - from, ' ') << "^";
  return msg.str();
}

// Where nlohmann's number overflow happened (its out_of_range error has no position): the
// first occurrence of the token that is a whole number token in the text.
size_t find_number_token(const std::string& text, const std::string& token) {
  const auto is_number_char = [](char c) {
    return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.' ||
           c == 'e' || c == 'E';
  };
  for (size_t at = text.find(token); at != std::string::npos; at = text.find(token, at + 1)) {
    const bool starts = at == 0 || !is_number_char(text[at - 1]);
    const bool ends = at + token.size() == text.size() || !is_number_char(text[at + token.size()]);
    if (starts && ends) return at;
  }
  return text.size();
}

// "line L, column C" of byte `at` (0-based).
std::string line_column(const std::string& text, size_t at) {
  size_t line = 1, start = 0;
  for (size_t i = 0; i < at && i < text.size(); ++i)
    if (text[i] == '\n') ++line, start = i + 1;
  return "line " + std::to_string(line) + ", column " + std::to_string(at - start + 1);
}

// nlohmann keeps the last of duplicate keys silently, so {"radius": 5, ..., "radius": 50} would
// run with 50 while the reader sees 5. A second pass over text already known to be valid JSON
// finds them: a stack of objects (keys seen, with their offsets) and arrays (element index).
void check_duplicate_keys(const std::string& text, const std::string& file) {
  struct frame {
    bool object;
    json::json_pointer at;
    std::map<std::string, size_t> keys;  // key -> byte offset of its first occurrence
    std::string key;                     // the current member's key
    size_t index = 0;                    // the current array element
  };
  std::vector<frame> stack;
  const auto child_pointer = [&] {
    if (stack.empty()) return json::json_pointer();
    const frame& f = stack.back();
    return f.object ? f.at / f.key : f.at / f.index;
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '{' || c == '[') {
      stack.push_back({c == '{', child_pointer(), {}, {}, 0});
    } else if (c == '}' || c == ']') {
      stack.pop_back();
    } else if (c == ',' && !stack.empty() && !stack.back().object) {
      ++stack.back().index;
    } else if (c == '"') {
      size_t end = i + 1;
      while (text[end] != '"') end += text[end] == '\\' ? 2 : 1;
      const size_t after = text.find_first_not_of(" \t\r\n", end + 1);
      if (!stack.empty() && stack.back().object && after != std::string::npos && text[after] == ':') {
        // Escapes decoded, so that "a" and "\u0061" are the same key.
        const std::string token = text.substr(i, end + 1 - i);
        const std::string key =
            token.find('\\') == std::string::npos ? token.substr(1, token.size() - 2)
                                                   : json::parse(token).get<std::string>();
        frame& f = stack.back();
        f.key = key;
        const auto [it, fresh] = f.keys.emplace(key, i);
        if (!fresh)
          throw spec_error(located_message(
              text, file, i,
              "duplicate key \"" + key + "\" at " + (f.at / key).to_string() +
                  " (first at " + line_column(text, it->second) + ")"));
      }
      i = end;
    }
  }
}

}  // namespace

json parse_spec_text(const std::string& text, const std::string& file) {
  try {
    json j = json::parse(text);
    check_duplicate_keys(text, file);
    return j;
  } catch (const spec_error&) {
    throw;
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset (1-based, at or just past the problem).
    std::string what = e.what();
    const auto colon = what.find("error");
    std::string reason = what;
    if (auto p = what.find(": ", colon == std::string::npos ? 0 : colon); p != std::string::npos)
      reason = what.substr(p + 2);
    throw spec_error(
        located_message(text, file, e.byte > 0 ? e.byte - 1 : 0, "malformed JSON: " + reason));
  } catch (const json::out_of_range& e) {
    // 406: a number beyond the double range, e.g. 1e400 ("number overflow parsing '1e400'").
    const std::string what = e.what();
    const size_t open = what.find('\''), close = what.rfind('\'');
    if (e.id != 406 || open == std::string::npos || close <= open)
      throw spec_error(file + ": " + what);
    const std::string token = what.substr(open + 1, close - open - 1);
    throw spec_error(
        located_message(text, file, find_number_token(text, token),
                        "number out of range: " + token + " (numbers must be finite doubles)"));
  }
}

void spec_node::fail(const std::string& message) const {
  throw spec_error(ctx_->file, pointer(), message);
}

void spec_node::fail_key(const std::string& key, const std::string& message) const {
  throw spec_error(ctx_->file, member_ptr(key).to_string(), message);
}

void spec_node::require_object() const {
  if (!value_->is_object()) fail("must be an object, got " + json_type_name(*value_));
}

bool spec_node::has(const std::string& key) const {
  require_object();
  ctx_->known[pointer()].insert(key);
  return value_->contains(key);
}

const json& spec_node::member(const std::string& key) const {
  if (!has(key)) fail_key(key, "is required");
  return (*value_)[key];
}

spec_node spec_node::child(const std::string& key) const {
  return spec_node(ctx_, &member(key), member_ptr(key));
}

spec_node spec_node::element(size_t i) const {
  return spec_node(ctx_, &(*value_)[i], ptr_ / i);
}

std::vector<std::string> spec_node::member_names() const {
  require_object();
  std::vector<std::string> names;
  for (auto it = value_->begin(); it != value_->end(); ++it) names.push_back(it.key());
  return names;
}

void spec_node::record(const std::string& key, const json& v) const {
  ctx_->resolved[member_ptr(key)] = v;
}

double spec_node::number(const std::string& key) const {
  return number_in(key, std::nullopt, -HUGE_VAL, HUGE_VAL);
}

double spec_node::number(const std::string& key, double fallback) const {
  return number_in(key, fallback, -HUGE_VAL, HUGE_VAL);
}

double spec_node::number_in(const std::string& key, std::optional<double> fallback, double lo,
                            double hi, bool lo_open, bool hi_open) const {
  double v;
  if (!has(key)) {
    if (!fallback) fail_key(key, "is required");
    v = *fallback;
  } else {
    const json& j = (*value_)[key];
    if (!j.is_number()) fail_key(key, "must be a number, got " + json_type_name(j) + " " + show(j));
    v = j.get<double>();
    if (!std::isfinite(v)) fail_key(key, "must be a finite number, got " + show(j));
    const bool below = lo_open ? v <= lo : v < lo;
    const bool above = hi_open ? v >= hi : v > hi;
    if (below || above)
      fail_key(key, "must be " + range_text(lo, hi, lo_open, hi_open) + ", got " + format_number(v));
  }
  record(key, v);
  return v;
}

int64_t spec_node::integer_in(const std::string& key, std::optional<int64_t> fallback, int64_t lo,
                              int64_t hi) const {
  int64_t v;
  if (!has(key)) {
    if (!fallback) fail_key(key, "is required");
    v = *fallback;
  } else {
    const json& j = (*value_)[key];
    if (j.is_number_float()) {
      const double d = j.get<double>();
      if (!std::isfinite(d) || d != std::floor(d))
        fail_key(key, "must be an integer, got " + show(j));
      // Beyond 2^53 a double is no exact integer; such values are out of every range used.
      if (std::abs(d) > 9e15)
        fail_key(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                          show(j));
      v = int64_t(d);
    } else if (j.is_number_unsigned()) {
      const uint64_t u = j.get<uint64_t>();
      if (u > uint64_t(INT64_MAX)) fail_key(key, "is too large: " + show(j));
      v = int64_t(u);
    } else if (j.is_number_integer()) {
      v = j.get<int64_t>();
    } else {
      fail_key(key, "must be an integer, got " + json_type_name(j) + " " + show(j));
    }
    if (v < lo || v > hi)
      fail_key(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                        std::to_string(v));
  }
  record(key, v);
  return v;
}

bool spec_node::boolean(const std::string& key, std::optional<bool> fallback) const {
  bool v;
  if (!has(key)) {
    if (!fallback) fail_key(key, "is required");
    v = *fallback;
  } else {
    const json& j = (*value_)[key];
    if (!j.is_boolean()) fail_key(key, "must be true or false, got " + json_type_name(j) + " " + show(j));
    v = j.get<bool>();
  }
  record(key, v);
  return v;
}

std::string spec_node::string(const std::string& key, std::optional<std::string> fallback) const {
  std::string v;
  if (!has(key)) {
    if (!fallback) fail_key(key, "is required");
    v = *fallback;
  } else {
    const json& j = (*value_)[key];
    if (!j.is_string()) fail_key(key, "must be a string, got " + json_type_name(j) + " " + show(j));
    v = j.get<std::string>();
  }
  record(key, v);
  return v;
}

vec3 spec_node::vector3(const std::string& key, std::optional<vec3> fallback) const {
  vec3 v;
  if (!has(key)) {
    if (!fallback) fail_key(key, "is required");
    v = *fallback;
  } else {
    const json& j = (*value_)[key];
    if (!j.is_array() || j.size() != 3)
      fail_key(key, "must be an array of 3 numbers [x, y, z], got " + show(j));
    for (int i = 0; i < 3; ++i) {
      if (!j[i].is_number())
        throw spec_error(ctx_->file, (member_ptr(key) / size_t(i)).to_string(),
                         "must be a number, got " + json_type_name(j[i]) + " " + show(j[i]));
      v[i] = j[i].get<double>();
      if (!std::isfinite(v[i]))
        throw spec_error(ctx_->file, (member_ptr(key) / size_t(i)).to_string(),
                         "must be a finite number");
    }
  }
  record(key, json::array({v.x(), v.y(), v.z()}));
  return v;
}

vec3 spec_node::direction(const std::string& key, std::optional<vec3> fallback) const {
  const vec3 v = vector3(key, fallback);
  // Scaled first: the norm of [1e300, 0, 0] overflows and would give a zero direction.
  const double m = v.cwiseAbs().maxCoeff();
  if (!(m > 0.0)) fail_key(key, "must be a non-zero direction");
  const vec3 u = v / m;
  return u / u.norm();
}

vec3 spec_node::point(const std::string& key, std::optional<vec3> fallback) const {
  const vec3 v = vector3(key, fallback);
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(v[i]) <= max_length_mm))
      throw spec_error(ctx_->file, (member_ptr(key) / size_t(i)).to_string(),
                       "must be " + range_text(-max_length_mm, max_length_mm) + " mm, got " +
                           format_number(v[i]));
  return v;
}

double spec_node::length(const std::string& key, std::optional<double> fallback,
                         bool zero_ok) const {
  if (!zero_ok) return number_in(key, fallback, min_length_mm, max_length_mm);
  const double v = number_in(key, fallback, 0.0, max_length_mm);
  if (v != 0.0 && v < min_length_mm)
    fail_key(key, "must be 0 or " + range_text(min_length_mm, max_length_mm) + " mm, got " +
                      format_number(v));
  return v;
}

std::array<double, 2> spec_node::pair_positive(const std::string& key) const {
  const json& j = member(key);
  if (!j.is_array() || j.size() != 2) fail_key(key, "must be an array of 2 numbers, got " + show(j));
  std::array<double, 2> r;
  for (size_t i = 0; i < 2; ++i) {
    const auto p = (member_ptr(key) / i).to_string();
    if (!j[i].is_number()) throw spec_error(ctx_->file, p, "must be a number, got " + show(j[i]));
    r[i] = j[i].get<double>();
    if (!std::isfinite(r[i]) || r[i] <= 0.0)
      throw spec_error(ctx_->file, p, "must be > 0, got " + show(j[i]));
  }
  record(key, json::array({r[0], r[1]}));
  return r;
}

std::array<double, 2> spec_node::pair_in(const std::string& key, double lo, double hi) const {
  const json& j = member(key);
  if (!j.is_array() || j.size() != 2) fail_key(key, "must be an array of 2 numbers, got " + show(j));
  std::array<double, 2> r;
  for (size_t i = 0; i < 2; ++i) {
    const auto p = (member_ptr(key) / i).to_string();
    if (!j[i].is_number()) throw spec_error(ctx_->file, p, "must be a number, got " + show(j[i]));
    r[i] = j[i].get<double>();
    if (!(r[i] >= lo && r[i] <= hi))
      throw spec_error(ctx_->file, p, "must be " + range_text(lo, hi) + ", got " + show(j[i]));
  }
  record(key, json::array({r[0], r[1]}));
  return r;
}

std::array<int64_t, 2> spec_node::int_pair_in(const std::string& key, int64_t lo, int64_t hi) const {
  const json& j = member(key);
  if (!j.is_array() || j.size() != 2)
    fail_key(key, "must be an array of 2 integers, got " + show(j));
  std::array<int64_t, 2> r;
  for (size_t i = 0; i < 2; ++i) {
    const auto p = (member_ptr(key) / i).to_string();
    if (!j[i].is_number_integer() && !j[i].is_number_unsigned())
      throw spec_error(ctx_->file, p, "must be an integer, got " + show(j[i]));
    r[i] = j[i].get<int64_t>();
    if (r[i] < lo || r[i] > hi)
      throw spec_error(ctx_->file, p,
                       "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                           std::to_string(r[i]));
  }
  record(key, json::array({r[0], r[1]}));
  return r;
}

namespace {

void walk_unknown(const spec_context& ctx, const json& v, const json::json_pointer& ptr) {
  if (v.is_object()) {
    const auto it = ctx.known.find(ptr.to_string());
    // Objects nobody looked at are values (e.g. variant payloads): only check visited ones.
    if (it == ctx.known.end()) return;
    for (auto m = v.begin(); m != v.end(); ++m) {
      if (!it->second.count(m.key())) {
        std::string valid;
        for (const auto& k : it->second) valid += (valid.empty() ? "" : ", ") + k;
        throw spec_error(ctx.file, (ptr / m.key()).to_string(),
                         "unknown key '" + m.key() + "' (this object takes: " + valid + ")");
      }
      walk_unknown(ctx, m.value(), ptr / m.key());
    }
  } else if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) walk_unknown(ctx, v[i], ptr / i);
  }
}

}  // namespace

void report_unknown_keys(const spec_context& ctx) { walk_unknown(ctx, ctx.root, json::json_pointer()); }

}  // namespace lg
