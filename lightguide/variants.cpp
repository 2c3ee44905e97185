#include "lightguide/variants.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

namespace lg {
namespace {

json::json_pointer checked_pointer(const spec_node& at, const std::string& ptr) {
  json::json_pointer p;
  try {
    p = json::json_pointer(ptr);
  } catch (const json::exception&) {
    at.fail("'" + ptr + "' is not a JSON pointer");
  }
  if (ptr.empty() || !at.context().root.contains(p))
    at.fail("pointer '" + ptr + "' does not exist in the spec");
  return p;
}

// A value in a folder name: only [A-Za-z0-9.+-] (a shell takes it without quoting), other
// characters as '_'. Numbers with `digits` significant digits.
std::string value_label(const json& v, int digits = 6) {
  if (v.is_number()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v.get<double>());
    return buf;
  }
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) && static_cast<unsigned char>(c) < 128) &&
        c != '.' && c != '-')
      c = '_';
  return s;
}

// A from/to/steps point: from + (to - from) i / (steps - 1) picks up rounding noise (0.1 to 0.9
// in 9 steps gives 0.30000000000000004); rounding to 15 significant digits (the most any
// decimal keeps through a double and back) drops it, moving the value by less than that
// arithmetic's own error. The ends are the spec's values as given; a whole-number point is
// an integer, so integer keys can be swept too.
json sweep_point(const json& from_given, const json& to_given, int64_t i, int64_t steps) {
  if (i == 0) return from_given;
  if (i == steps - 1) return to_given;
  const double from = from_given.get<double>(), to = to_given.get<double>();
  const double v = from + (to - from) * double(i) / double(steps - 1);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  const double clean = std::strtod(buf, nullptr);
  if (clean == std::trunc(clean) && std::abs(clean) < 9.0e15) return int64_t(clean);
  return clean;
}

// Labels for an axis's values, distinct for distinct values: the fewest significant digits
// (at least 6) that tell its numbers apart; values that still share a label (strings that
// differ only in replaced characters) get their 1-based position appended, so a name depends
// only on the spec.
std::vector<std::string> axis_labels(const std::vector<json>& values) {
  std::vector<std::string> labels;
  for (int digits = 6; digits <= 17; ++digits) {
    labels.clear();
    for (const json& v : values) labels.push_back(value_label(v, digits));
    bool clash = false;
    for (size_t a = 0; a < values.size() && !clash; ++a)
      for (size_t b = a + 1; b < values.size() && !clash; ++b)
        clash = values[a].is_number() && values[b].is_number() && labels[a] == labels[b] &&
                values[a] != values[b];
    if (!clash) break;
  }
  std::vector<std::string> out = labels;
  for (size_t a = 0; a < values.size(); ++a)
    for (size_t b = 0; b < values.size(); ++b)
      if (a != b && labels[a] == labels[b] && values[a] != values[b]) {
        out[a] += "-" + std::to_string(a + 1);
        break;
      }
  return out;
}

struct sweep_axis {
  std::string pointer;
  std::vector<json> values;
};

sweep_axis read_sweep(const spec_node& s) {
  s.require_object();
  sweep_axis a;
  a.pointer = s.string("pointer");
  checked_pointer(s.child("pointer"), a.pointer);
  if (s.has("values")) {
    for (const char* k : {"from", "to", "steps"})
      if (s.has(k)) s.fail_key(k, "give either values or from/to/steps");
    const spec_node v = s.child("values");
    if (!v.is_array() || v.size() == 0) v.fail("must be a non-empty array");
    for (size_t i = 0; i < v.size(); ++i) a.values.push_back(v.value()[i]);
    s.record("values", v.value());
  } else {
    // Checked as numbers here; the points start from the values as the spec gives them.
    s.number("from");
    s.number("to");
    const int64_t steps = s.integer_in("steps", std::nullopt, 2, 10000);
    for (int64_t i = 0; i < steps; ++i)
      a.values.push_back(sweep_point(s.value()["from"], s.value()["to"], i, steps));
  }
  return a;
}

}  // namespace

std::vector<variant> read_variants(const spec_node& root) {
  std::vector<variant> out{{"base", {}}};
  // Folder names, letter case ignored: "a" and "A" would be one folder on a case-insensitive
  // file system (macOS, Windows), one run's results overwriting the other's.
  std::map<std::string, std::string> names{{"base", "base"}};
  const auto folded = [](std::string n) {
    for (char& c : n) c = char(std::tolower(static_cast<unsigned char>(c)));
    return n;
  };
  if (root.has("variants")) {
    const spec_node list = root.child("variants");
    if (!list.is_array()) list.fail("must be an array, got " + json_type_name(list.value()));
    for (size_t i = 0; i < list.size(); ++i) {
      const spec_node e = list.element(i);
      e.require_object();
      variant v;
      v.name = e.string("name");
      if (v.name.empty()) e.fail_key("name", "must not be empty");
      // It names the folder DIR/<name>/ beside compare's own files: no ".", "..", hidden names
      // or the names of those files.
      if (v.name[0] == '.' || v.name[0] == '-')
        e.fail_key("name", "must not start with '.' or '-' (it names a folder)");
      if (v.name.size() > 100) e.fail_key("name", "is longer than 100 characters (it names a folder)");
      std::string lower = v.name;
      for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
      if (lower == "comparison.csv" || lower == "report.html")
        e.fail_key("name", "'" + v.name + "' is the name of a file compare writes");
      for (char c : v.name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_')
          e.fail_key("name", "may hold only letters, digits, '.', '-' and '_' (it names a directory)");
      if (const auto [it, fresh] = names.emplace(folded(v.name), v.name); !fresh)
        e.fail_key("name", it->second == v.name ? "'" + v.name + "' is used twice"
                                                : "'" + v.name + "' and '" + it->second +
                                                      "' differ only in letter case (one folder on "
                                                      "case-insensitive file systems)");
      const spec_node set = e.child("set");
      set.require_object();
      for (const std::string& ptr : set.member_names()) {
        set.has(ptr);  // known: the member is a pointer, not a spec key
        checked_pointer(set, ptr);
        v.set.push_back({ptr, set.value()[ptr]});
      }
      e.record("set", set.value());
      out.push_back(std::move(v));
    }
  }
  if (root.has("sweep")) {
    const spec_node s = root.child("sweep");
    std::vector<sweep_axis> axes;
    if (s.is_array()) {
      if (s.size() == 0) s.fail("must not be empty");
      for (size_t i = 0; i < s.size(); ++i) axes.push_back(read_sweep(s.element(i)));
    } else {
      axes.push_back(read_sweep(s));
    }
    // Every combination: the first axis varies slowest.
    size_t total = 1;
    for (const auto& a : axes) {
      total *= a.values.size();  // at most 10000 x 10000: checked before it could overflow
      if (total > 10000) s.fail("makes more than 10000 variants");
    }
    std::vector<std::vector<std::string>> labels;
    for (const auto& a : axes) labels.push_back(axis_labels(a.values));
    for (size_t k = 0; k < total; ++k) {
      variant v;
      size_t rest = k;
      std::vector<size_t> idx(axes.size());
      for (size_t a = axes.size(); a-- > 0;) {
        idx[a] = rest % axes[a].values.size();
        rest /= axes[a].values.size();
      }
      for (size_t a = 0; a < axes.size(); ++a) {
        const std::string& p = axes[a].pointer;
        const std::string last = p.substr(p.rfind('/') + 1);
        if (!v.name.empty()) v.name += "_";
        v.name += value_label(json(last)) + "=" + labels[a][idx[a]];
        v.set.push_back({p, axes[a].values[idx[a]]});
      }
      if (const auto [it, fresh] = names.emplace(folded(v.name), v.name); !fresh)
        s.fail("sweep point '" + v.name + "' is named twice" +
               (it->second == v.name ? std::string() : " (as '" + it->second + "', letter case ignored)"));
      out.push_back(std::move(v));
    }
  }
  return out;
}

json apply_variant(const json& spec, const variant& v) {
  json j = spec;
  j.erase("variants");
  j.erase("sweep");
  for (const auto& [ptr, value] : v.set) j[json::json_pointer(ptr)] = value;
  return j;
}

}  // namespace lg
