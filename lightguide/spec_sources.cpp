// Sources in a spec: "sources": [{"type": ..., "flux_lm": ..., ...}].
//   type             keys (type, default, unit)
//   point            flux_lm ([1e-12, 1e12], lm); position (vec3, mm). Isotropic.
//   lambertian_disc  flux_lm; center (vec3, mm); normal (vec3); radius (mm)
//   lambertian_rect  flux_lm; center; normal; up (vec3, [0,1,0]); size ([w, h], mm)
//   collimated_disc  flux_lm; center; direction (vec3); radius (mm);
//                    divergence_deg (deg, 0, [0, 90]): half-angle, uniform in solid angle
//   surface          flux_lm; geometry (string, a geometry id); role (string, all roles);
//                    side ("front" | "back" | "inside" | "outside", "front"): Lambertian
//                    emission spread evenly over the faces, leaving on that side. inside and
//                    outside need a closed object.
// Lambertian sources emit from their front side only (the side the normal points to).
// Lengths are in [1e-6, 1e7] mm, coordinates within +-1e7 mm (lightguide/spec_node.h); flux
// within 24 orders of magnitude keeps photon weights, lux and their squares finite.
#include <cmath>
#include <functional>

#include "lightguide/spec_build.h"

namespace lg {
namespace {

using source_factory = std::function<std::unique_ptr<source>(const spec_node&, double flux)>;

const std::vector<std::pair<std::string, source_factory>>& source_factories() {
  static const std::vector<std::pair<std::string, source_factory>> table = {
      {"point",
       [](const spec_node& n, double flux) { return make_point_source(flux, n.point("position")); }},
      {"lambertian_disc",
       [](const spec_node& n, double flux) {
         const vec3 c = n.point("center");
         const vec3 normal = n.direction("normal");
         const double r = n.length("radius");
         return make_lambertian_disc(flux, c, normal, r);
       }},
      {"lambertian_rect",
       [](const spec_node& n, double flux) {
         const vec3 c = n.point("center");
         const vec3 normal = n.direction("normal");
         const vec3 up = n.direction("up", vec3::UnitY());
         if (std::abs(up.dot(normal)) > 1.0 - 1e-9) n.fail_key("up", "must not be parallel to normal");
         const auto size = n.pair_in("size", min_length_mm, max_length_mm);
         return make_lambertian_rect(flux, c, normal, up, size[0], size[1]);
       }},
      {"collimated_disc",
       [](const spec_node& n, double flux) {
         const vec3 c = n.point("center");
         const vec3 d = n.direction("direction");
         const double r = n.length("radius");
         const double div = n.number_in("divergence_deg", 0.0, 0.0, 90.0);
         return make_collimated_disc(flux, c, d, r, div);
       }},
  };
  return table;
}

}  // namespace

namespace {

void read_surface_source(const spec_node& n, build_state& st, double flux) {
  const std::string id = n.string("geometry");
  int object = -1;
  for (size_t i = 0; i < st.scn.objects().size(); ++i)
    if (st.scn.objects()[i].id == id) object = int(i);
  if (object < 0) n.fail_key("geometry", "no geometry entry with id '" + id + "'");
  const triangle_mesh& mesh = st.scn.objects()[size_t(object)].mesh;
  int role = -1;
  if (n.has("role")) {
    const std::string name = n.string("role");
    for (size_t r = 0; r < mesh.roles.size(); ++r)
      if (mesh.roles[r] == name) role = int(r);
    if (role < 0) n.fail_key("role", "'" + id + "' has no surface role '" + name + "'");
  }
  const std::string side = n.string("side", "front");
  bool front;
  if (side == "front" || side == "back") {
    front = side == "front";
  } else if (side == "inside" || side == "outside") {
    if (check_closed(mesh)) n.fail_key("side", "inside/outside needs a closed geometry entry");
    // Outward winding has positive signed volume.
    front = (side == "outside") == (signed_volume(mesh) > 0.0);
  } else {
    n.fail_key("side", "must be front, back, inside or outside, got '" + side + "'");
  }
  try {
    st.scn.add_surface_emitter(object, role, front, flux);
  } catch (const std::invalid_argument& e) {
    n.fail(e.what());
  }
}

}  // namespace

void read_source_entry(const spec_node& entry, build_state& st) {
  entry.require_object();
  const std::string type = entry.string("type");
  const double flux = entry.number_in("flux_lm", std::nullopt, 1e-12, 1e12);
  if (type == "surface") return read_surface_source(entry, st, flux);
  std::string valid;
  for (const auto& [name, make] : source_factories()) {
    if (name == type) {
      st.scn.add_source(make(entry, flux));
      return;
    }
    valid += (valid.empty() ? "" : ", ") + name;
  }
  entry.fail_key("type", "unknown source type '" + type + "' (valid: " + valid + ", surface)");
}

}  // namespace lg
