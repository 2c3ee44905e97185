// Materials in a spec: "materials": {NAME: {"type": TYPE, ...}}; geometry refers to them by
// NAME or holds an inline object.
//
//   type        keys (type, default, unit)
//   mirror      reflectance (number, required, [0,1]); diffuse_fraction (number, 0, [0,1])
//   dielectric  ior (number, required, [1, 5]); absorption_per_mm (number, 0, [0, 1e6], 1/mm)
//   absorber    (none)
//   lambertian  reflectance (number, required, [0,1])
//
// {"type": "dielectric", "ior": 1.49, "absorption_per_mm": 3.5e-5}
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include "lightguide/spec_build.h"

namespace lg {
namespace {

using material_factory = std::function<std::unique_ptr<material>(const spec_node&)>;

// The factory table: one entry per material type (explicit, no static registration).
const std::vector<std::pair<std::string, material_factory>>& material_factories() {
  static const std::vector<std::pair<std::string, material_factory>> table = {
      {"mirror",
       [](const spec_node& n) {
         const double r = n.number_in("reflectance", std::nullopt, 0.0, 1.0);
         const double f = n.number_in("diffuse_fraction", 0.0, 0.0, 1.0);
         return make_mirror(r, f);
       }},
      {"dielectric",
       [](const spec_node& n) {
         const double ior = n.number_in("ior", std::nullopt, 1.0, 5.0);
         const double a = n.number_in("absorption_per_mm", 0.0, 0.0, 1e6);  // 1e6/mm: 1 nm attenuation length
         return make_dielectric(ior, a);
       }},
      {"absorber", [](const spec_node&) { return make_absorber(); }},
      {"lambertian",
       [](const spec_node& n) {
         return make_lambertian(n.number_in("reflectance", std::nullopt, 0.0, 1.0));
       }},
  };
  return table;
}

std::unique_ptr<material> create_material(const spec_node& n) {
  n.require_object();
  const std::string type = n.string("type");
  std::string valid;
  for (const auto& [name, make] : material_factories()) {
    if (name == type) return make(n);
    valid += (valid.empty() ? "" : ", ") + name;
  }
  n.fail_key("type", "unknown material type '" + type + "' (valid: " + valid + ")");
}

}  // namespace

void read_materials(const spec_node& materials, build_state& st) {
  materials.require_object();
  for (const std::string& name : materials.member_names()) {
    const spec_node m = materials.child(name);  // marks the name as known
    if (name.empty()) m.fail("material names must not be empty");
    st.materials[name] = st.scn.add_material(name, create_material(m));
  }
}

int read_material_ref(const spec_node& owner, const std::string& key, build_state& st,
                      const std::string& inline_name) {
  const spec_node ref = owner.child(key);
  if (ref.is_string()) {
    const std::string name = ref.value().get<std::string>();
    owner.record(key, name);
    const auto it = st.materials.find(name);
    if (it == st.materials.end()) {
      std::string known;
      for (const auto& [n, _] : st.materials) known += (known.empty() ? "" : ", ") + n;
      ref.fail("no material named '" + name + "' (defined: " + (known.empty() ? "none" : known) +
               ")");
    }
    return it->second;
  }
  if (!ref.is_object())
    ref.fail("must be a material name or a material object, got " + json_type_name(ref.value()));
  return st.scn.add_material(inline_name, create_material(ref));
}

}  // namespace lg
