#include "lightguide/variants.h"

#include <cctype>
#include <cmath>
#include <cstdio>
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

std::string value_label(const json& v) {
  if (v.is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v.get<double>());
    return buf;
  }
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
  return s;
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
    const double from = s.number("from"), to = s.number("to");
    const int64_t steps = s.integer_in("steps", std::nullopt, 2, 10000);
    for (int64_t i = 0; i < steps; ++i) a.values.push_back(from + (to - from) * double(i) / double(steps - 1));
  }
  return a;
}

}  // namespace

std::vector<variant> read_variants(const spec_node& root) {
  std::vector<variant> out{{"base", {}}};
  std::set<std::string> names{"base"};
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
      if (!names.insert(v.name).second) e.fail_key("name", "'" + v.name + "' is used twice");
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
        v.name += value_label(json(last)) + "=" + value_label(axes[a].values[idx[a]]);
        v.set.push_back({p, axes[a].values[idx[a]]});
      }
      if (!names.insert(v.name).second) s.fail("sweep point '" + v.name + "' is named twice");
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
