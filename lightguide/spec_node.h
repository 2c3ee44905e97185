// spec_node: a view of one JSON value in a design spec that knows its file and JSON pointer,
// records which keys were asked for (so leftovers are reported as unknown keys, pbrt's
// ReportUnused habit) and builds the fully resolved spec (defaults filled in) as it is read.
#pragma once

#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>
#include <unordered_map>

#include "core/math.h"
#include "core/memory_budget.h"

namespace lg {

using json = nlohmann::json;

// What the arithmetic carries: lengths squared, areas over 4096^2 cells and flux ratios stay
// far from double's limits (and lux from float's, in the EXR maps) inside these bounds.
inline constexpr double min_length_mm = 1e-6;  // 1 nm
inline constexpr double max_length_mm = 1e7;   // 10 km; also bounds every coordinate
// Flux within 24 orders of magnitude keeps photon weights, lux and their squares finite.
inline constexpr double min_flux_lm = 1e-12, max_flux_lm = 1e12;

// Numbers read from files (photometric and ray files) held to the spec's own limits: "" when
// the value is fine, else what is wrong in the words a spec key gets ("must be in [1e-06,
// 1e+07] mm, got 3.048e+18"), for the caller to put after the file's name and line.
std::string length_problem(double mm);
std::string coordinate_problem(double mm);
std::string flux_problem(double lm);

// An error in a design spec. what() reads "FILE: /json/pointer: message".
class spec_error : public std::runtime_error {
 public:
  spec_error(const std::string& file, const std::string& pointer, const std::string& message)
      : std::runtime_error(file + ": " + (pointer.empty() ? std::string("/") : pointer) + ": " +
                           message) {}
  explicit spec_error(const std::string& full) : std::runtime_error(full) {}
};

// A ray_file source's rule (lightguide/spec_sources.cpp): rays are taken without replacement,
// so a run may trace at most `rays` photons unless the source says "reuse": true.
struct ray_file_limit {
  std::string pointer;  // the source's "/sources/i/file"
  std::string file;     // as opened
  uint64_t rays = 0;
  bool reuse = false;
};

struct spec_context {
  std::string file;                                        // as shown in messages
  std::string base_dir;                                    // for relative paths in the spec
  json root;                                               // the parsed spec
  json resolved = json::object();                          // what was used, defaults included
  std::unordered_map<std::string, std::set<std::string>> known;  // pointer -> keys asked for
  // Files the spec made us read (meshes), as opened: `run --resume` fingerprints them all.
  mutable std::vector<std::string> inputs;
  // What the spec makes lightguide build, estimated before it is built (core/memory_budget.h).
  mutable memory_budget budget;
  mutable std::vector<ray_file_limit> ray_limits;
};

// Parses JSON text; syntax errors become spec_errors with line, column and a caret.
json parse_spec_text(const std::string& text, const std::string& file);

class spec_node {
 public:
  spec_node(std::shared_ptr<spec_context> ctx, const json* value, json::json_pointer ptr)
      : ctx_(std::move(ctx)), value_(value), ptr_(std::move(ptr)) {}

  const json& value() const { return *value_; }
  std::string pointer() const { return ptr_.to_string(); }
  const spec_context& context() const { return *ctx_; }
  [[noreturn]] void fail(const std::string& message) const;
  [[noreturn]] void fail_key(const std::string& key, const std::string& message) const;

  bool is_object() const { return value_->is_object(); }
  bool is_string() const { return value_->is_string(); }
  bool is_array() const { return value_->is_array(); }
  void require_object() const;

  // Object members. has() marks the key as known even when absent.
  bool has(const std::string& key) const;
  spec_node child(const std::string& key) const;  // required member
  size_t size() const { return value_->size(); }
  spec_node element(size_t i) const;  // array element
  std::vector<std::string> member_names() const;

  // Typed readers; each checks type, finiteness and range and records the value used.
  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  double number_in(const std::string& key, std::optional<double> fallback, double lo, double hi,
                   bool lo_open = false, bool hi_open = false) const;
  int64_t integer_in(const std::string& key, std::optional<int64_t> fallback, int64_t lo,
                     int64_t hi) const;
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt) const;
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt) const;
  vec3 vector3(const std::string& key, std::optional<vec3> fallback = std::nullopt) const;
  vec3 direction(const std::string& key, std::optional<vec3> fallback = std::nullopt) const;  // unit
  // A position (mm): each coordinate within +-max_length_mm.
  vec3 point(const std::string& key, std::optional<vec3> fallback = std::nullopt) const;
  std::array<double, 2> pair_positive(const std::string& key) const;
  std::array<double, 2> pair_in(const std::string& key, double lo, double hi,
                                bool lo_open = false) const;
  // A length (mm) in [min_length_mm, max_length_mm]; zero_ok also takes exactly 0.
  double length(const std::string& key, std::optional<double> fallback = std::nullopt,
                bool zero_ok = false) const;
  std::array<int64_t, 2> int_pair_in(const std::string& key, int64_t lo, int64_t hi) const;

  // Records a resolved value for this node's member (used for computed or inline entries).
  void record(const std::string& key, const json& v) const;

 private:
  json::json_pointer member_ptr(const std::string& key) const { return ptr_ / key; }
  const json& member(const std::string& key) const;  // required, fails if absent

  std::shared_ptr<spec_context> ctx_;
  const json* value_;
  json::json_pointer ptr_;
};

// Unknown keys anywhere in the spec: throws naming the first, with the keys that object takes.
void report_unknown_keys(const spec_context& ctx);

// Human name of a JSON value's type, for messages.
std::string json_type_name(const json& v);

}  // namespace lg
