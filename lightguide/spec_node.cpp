#include "lightguide/spec_node.h"

#include <cmath>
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

std::string length_problem(double mm) {
  if (mm >= min_length_mm && mm <= max_length_mm) return "";
  return "must be " + range_text(min_length_mm, max_length_mm) + " mm (the spec's limits for lengths), got " +
         format_number(mm);
}

std::string coordinate_problem(double mm) {
  if (mm >= -max_length_mm && mm <= max_length_mm) return "";
  return "must be " + range_text(-max_length_mm, max_length_mm) + " mm (the spec's limits for coordinates), got " +
         format_number(mm);
}

std::string flux_problem(double lm) {
  if (lm >= min_flux_lm && lm <= max_flux_lm) return "";
  return "must be " + range_text(min_flux_lm, max_flux_lm) + " lm (the spec's limits for flux_lm), got " +
         format_number(lm);
}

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
  return pair_in(key, 0.0, HUGE_VAL, true);  // JSON holds no infinity: finite by construction
}

std::array<double, 2> spec_node::pair_in(const std::string& key, double lo, double hi,
                                         bool lo_open) const {
  const json& j = member(key);
  if (!j.is_array() || j.size() != 2) fail_key(key, "must be an array of 2 numbers, got " + show(j));
  std::array<double, 2> r;
  for (size_t i = 0; i < 2; ++i) {
    const auto p = (member_ptr(key) / i).to_string();
    if (!j[i].is_number()) throw spec_error(ctx_->file, p, "must be a number, got " + show(j[i]));
    r[i] = j[i].get<double>();
    if (!((lo_open ? r[i] > lo : r[i] >= lo) && r[i] <= hi))
      throw spec_error(ctx_->file, p, "must be " + range_text(lo, hi, lo_open) + ", got " + show(j[i]));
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
