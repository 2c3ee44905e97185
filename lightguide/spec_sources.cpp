// Sources in a spec: "sources": [{"type": ..., "flux_lm": ..., ...}].
//   type             keys (type, default, unit)
//   point            flux_lm ([1e-12, 1e12], lm); position (vec3, mm). Isotropic.
//   lambertian_disc  flux_lm; center (vec3, mm); normal (vec3); radius (mm)
//   lambertian_rect  flux_lm; center; normal; up (vec3, [0,1,0]); size ([w, h], mm)
//                    both: exponent (1, [0, 1e6]): I ~ cos^n; or intensity_profile ([[deg,
//                    relative], ...], from 0 ascending to <= 90, linear in angle); not both
//   ies              file (string, relative to the spec); position (vec3, mm); axis (vec3,
//                    [0,0,-1]: gamma = 0); up (vec3, [1,0,0]: C = 0); flux_lm (optional:
//                    scales the file's distribution to it; default its own integral);
//                    opening ({"disc": {"diameter"}} | {"rect": {"size": [w, h]}}; default
//                    the file's luminous opening, else a point). .ldt: EULUMDAT, else IES.
//   ray_file         file (string, relative to the spec); format ("auto" | "text" | "tm25" |
//                    "lighttools", "auto": by signature); position (vec3 mm, [0,0,0]: where
//                    the file's origin goes); axis (vec3, [0,0,1]: the file's +z); up (vec3,
//                    [0,1,0]: the file's +y); units ("mm" | "m"; default the file's own, else
//                    mm); flux_lm (optional: default the file's flux in lm; required when the
//                    file's flux is radiometric); reuse (bool, false): allow more photons
//                    than rays. Rays are taken without replacement (core/sources/ray_file.cpp):
//                    a run whose photon total is known (forward: photons; sppm/auto: passes x
//                    photons_per_pass, or photons) may not exceed the ray count; a run whose
//                    total is open (time_limit_s / target_error without photons, or a pass
//                    size the program picks) needs reuse: true, and then reuses the rays
//                    cycle by cycle. Photon methods only, like ies.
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
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>

#include "core/input_file.h"
#include "core/photometric_distribution.h"
#include "core/ray_file.h"
#include "core/rng.h"
#include "core/solver_settings.h"
#include "lightguide/spec_build.h"

namespace lg {
namespace {

using source_factory = std::function<std::unique_ptr<source>(const spec_node&, double flux)>;

std::string general_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Sources whose luminance depends on direction (or is undefined: file distributions) are not
// seen by eye paths, so the methods that estimate detectors with eye paths would miss their
// light: 'path' always, 'auto' where it mixes path samples into irradiance detectors.
void require_photon_method(const spec_node& n, const std::string& what) {
  const json& root = n.context().root;
  std::string method = "auto";
  if (root.is_object() && root.contains("solver") && root["solver"].is_object() &&
      root["solver"].contains("method") && root["solver"]["method"].is_string())
    method = root["solver"]["method"].get<std::string>();
  bool detectors = false;
  if (root.is_object() && root.contains("detectors") && root["detectors"].is_array())
    for (const json& d : root["detectors"])
      if (d.is_object() && d.contains("type") && d["type"].is_string() &&
          (d["type"] == "irradiance_plane" || d["type"] == "cylinder_surface"))
        detectors = true;
  if (method == "path" || (method == "auto" && detectors))
    n.fail(what + " is found by photons only (eye paths do not see it), and method '" + method +
           "' estimates detectors with eye paths: use method 'forward' or 'sppm'");
}

emitter_profile read_emitter_profile(const spec_node& n) {
  emitter_profile p;
  if (n.has("exponent") && n.has("intensity_profile"))
    n.fail_key("intensity_profile", "give exponent or intensity_profile, not both");
  p.exponent = n.number_in("exponent", 1.0, 0.0, 1e6);
  if (n.has("intensity_profile")) {
    const spec_node t = n.child("intensity_profile");
    if (!t.is_array() || t.size() < 2)
      n.fail_key("intensity_profile", "must be an array of at least 2 [angle_deg, relative] pairs");
    json used = json::array();
    for (size_t i = 0; i < t.size(); ++i) {
      const spec_node e = t.element(i);
      const json& v = e.value();
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
        e.fail("must be a pair [angle_deg, relative intensity]");
      const double a = v[0].get<double>(), r = v[1].get<double>();
      if (!std::isfinite(a) || !std::isfinite(r)) e.fail("must be finite numbers");
      if (i == 0 && a != 0.0) e.fail("the first angle must be 0 (the normal)");
      if (i > 0 && !(a > p.table.back()[0])) e.fail("angles must ascend");
      if (a > 90.0) e.fail("angles must be at most 90");
      if (r < 0.0) e.fail("relative intensities must be >= 0");
      p.table.push_back({a, r});
      used.push_back({a, r});
    }
    const std::string bad = p.check();
    if (!bad.empty()) n.fail_key("intensity_profile", bad);
    n.record("intensity_profile", used);
  }
  if (!p.lambertian()) require_photon_method(n, "a lambertian source with an exponent other than 1 or a profile");
  return p;
}

// {"type": "ies", ...}: a photometric file's distribution (core/sources/photometric.cpp).
// Every number the file brings in is held to the spec's limits: the opening's sizes to the
// lengths', the flux to flux_lm's, the memory its table takes to the budget.
std::unique_ptr<source> read_ies_source(const spec_node& n) {
  const std::string file = n.string("file");
  std::filesystem::path path(file);
  if (path.is_relative()) path = std::filesystem::path(n.context().base_dir) / path;
  photometric_table t;
  try {
    const std::string text = read_input_file(path.string(), max_spec_bytes, "a photometric file");
    n.context().inputs.push_back(path.string());
    t = read_photometric(text, path.string());
    n.context().budget.reserve(photometric_distribution::memory_bytes(t),
                               "its intensity table (" + std::to_string(t.c_deg.size()) + " C-planes x " +
                                   std::to_string(t.gamma_deg.size()) + " gamma angles, symmetries expanded)");
  } catch (const input_file_error& e) {
    n.fail_key("file", e.what());
  } catch (const photometric_error& e) {
    n.fail_key("file", e.what());
  } catch (const memory_budget_error& e) {
    n.fail_key("file", path.string() + ": " + e.what());
  }
  const vec3 position = n.point("position");
  const vec3 axis = n.direction("axis", -vec3::UnitZ());
  const vec3 up = n.direction("up", vec3::UnitX());
  if (std::abs(up.dot(axis)) > 1.0 - 1e-9) n.fail_key("up", "must not be parallel to axis");
  std::shared_ptr<photometric_distribution> d;
  try {
    if (n.has("flux_lm")) {
      const double flux = n.number_in("flux_lm", std::nullopt, min_flux_lm, max_flux_lm);
      // The table's own flux first (its distribution freed before the scaled one is built).
      const double own = photometric_distribution(t).flux_lm();
      const double scale = flux / own;
      if (!std::isfinite(scale) || !(scale > 0.0))
        n.fail_key("file", path.string() + ": the candela values integrate to " + general_text(own) +
                               " lm, too little to scale to flux_lm " + general_text(flux) +
                               " (the values or the multiplier are wrong)");
      d = std::make_shared<photometric_distribution>(t, scale);
    } else {
      d = std::make_shared<photometric_distribution>(t);
      const std::string bad = flux_problem(d->flux_lm());
      if (!bad.empty())
        n.fail_key("file", path.string() + ": the candela values integrate to a flux that " + bad +
                               ": give flux_lm (or fix the values or the multiplier)");
      n.record("flux_lm", d->flux_lm());
    }
  } catch (const std::invalid_argument& e) {
    n.fail_key("file", path.string() + ": " + e.what());
  }
  photometric_opening o;
  if (n.has("opening")) {
    const spec_node op = n.child("opening");
    op.require_object();
    if (op.has("disc") == op.has("rect")) n.fail_key("opening", "must hold exactly one of disc or rect");
    if (op.has("disc")) {
      const spec_node disc = op.child("disc");
      disc.require_object();
      o.shape = photometric_opening::disc;
      o.width_mm = disc.length("diameter");
    } else {
      const spec_node rect = op.child("rect");
      rect.require_object();
      o.shape = photometric_opening::rect;
      const auto size = rect.pair_in("size", min_length_mm, max_length_mm);
      o.width_mm = size[0], o.height_mm = size[1];
    }
  } else {
    const luminous_opening& f = t.opening;
    if (f.shape == luminous_opening::other)
      n.fail_key("file", "its luminous opening (" + f.description +
                             ") is neither a rectangle nor a disc: give \"opening\" in the spec");
    if (f.shape == luminous_opening::disc) o = {photometric_opening::disc, f.width_mm, f.width_mm};
    if (f.shape == luminous_opening::rect) o = {photometric_opening::rect, f.width_mm, f.length_mm};
    // The opening the spec would hold (and the resolved spec records): the lengths' limits.
    if (o.shape != photometric_opening::point)
      for (const auto& [what, mm] : {std::make_pair(o.shape == photometric_opening::disc ? "diameter" : "width", o.width_mm),
                                     std::make_pair("length", o.height_mm)}) {
        const std::string bad = length_problem(mm);
        if (!bad.empty())
          n.fail_key("file", path.string() + ":" + std::to_string(f.line) + ": the luminous opening's " + what + " " +
                                 bad + "; give \"opening\" in the spec");
      }
    if (o.shape == photometric_opening::disc)
      n.record("opening", {{"disc", {{"diameter", o.width_mm}}}});
    if (o.shape == photometric_opening::rect)
      n.record("opening", {{"rect", {{"size", {o.width_mm, o.height_mm}}}}});
  }
  require_photon_method(n, "an ies source");
  return make_photometric_source(std::move(d), position, axis, up, o, file);
}

// {"type": "ray_file", ...}: measured rays (core/ray_file.h, core/sources/ray_file.cpp). The
// rays' start points, placed, are held to the spec's coordinate limits and their flux to
// flux_lm's; the rays' memory is reserved from the budget before they are read. The count
// rule (no more photons than rays) is checked once the solver is read
// (check_ray_file_limits, lightguide/design.cpp), and again for any command-line override.
std::unique_ptr<source> read_ray_file_source(const spec_node& n) {
  const std::string file = n.string("file");
  const std::string format = n.string("format", "auto");
  std::filesystem::path path(file);
  if (path.is_relative()) path = std::filesystem::path(n.context().base_dir) / path;
  auto rays = std::make_shared<ray_set>();
  try {
    if (format != "auto" && format != "text" && format != "tm25" && format != "lighttools")
      n.fail_key("format", "unknown ray file format '" + format + "' (valid: auto, text, tm25, lighttools)");
    const std::string bytes = read_input_file(path.string(), max_ray_file_bytes, "a ray file");
    n.context().inputs.push_back(path.string());
    const uint64_t capacity = ray_capacity(bytes, path.string(), format);
    n.context().budget.reserve(ray_set_memory_bytes(capacity),
                               "its rays (up to " + std::to_string(capacity) + ")");
    *rays = read_ray_file(bytes, path.string(), format);
  } catch (const input_file_error& e) {
    n.fail_key("file", e.what());
  } catch (const ray_file_error& e) {
    n.fail_key("file", e.what());
  } catch (const memory_budget_error& e) {
    n.fail_key("file", path.string() + ": " + e.what());
  }
  if (format == "auto") n.record("format", rays->format);
  ray_file_placement pl;
  pl.position = n.point("position", vec3::Zero());
  pl.axis = n.direction("axis", vec3::UnitZ());
  pl.up = n.direction("up", vec3::UnitY());
  if (std::abs(pl.up.dot(pl.axis)) > 1.0 - 1e-9) n.fail_key("up", "must not be parallel to axis");
  if (n.has("units")) {
    const std::string u = n.string("units");
    if (u != "mm" && u != "m") n.fail_key("units", "must be \"mm\" or \"m\", got '" + u + "'");
    pl.mm_per_unit = u == "m" ? 1000.0 : 1.0;
    if (rays->mm_per_unit > 0.0 && rays->mm_per_unit != pl.mm_per_unit)
      n.fail_key("units", "the file says its lengths are " + general_text(rays->mm_per_unit) + " mm each");
  } else if (rays->mm_per_unit > 0.0) {
    pl.mm_per_unit = rays->mm_per_unit;
  } else {
    n.record("units", "mm");
  }
  // Every start point where the source puts it (the source's own frame): within the spec's
  // coordinate limits, as a point source's position must be.
  {
    const vec3 ez = pl.axis.normalized(), ey = (pl.up - pl.up.dot(ez) * ez).normalized(), ex = ey.cross(ez);
    for (size_t k = 0; k < rays->rays.size(); ++k) {
      const ray_record& r = rays->rays[k];
      const vec3 p = pl.position + pl.mm_per_unit * (double(r.x) * ex + double(r.y) * ey + double(r.z) * ez);
      for (int i = 0; i < 3; ++i) {
        const std::string bad = coordinate_problem(p[i]);
        if (!bad.empty())
          n.fail_key("file", path.string() + ": " + rays->location(k) + ": the start point's " + "xyz"[i] +
                                 " (placed by position, axis, up and units) " + bad);
      }
    }
  }
  double flux;
  if (n.has("flux_lm")) {
    flux = n.number_in("flux_lm", std::nullopt, min_flux_lm, max_flux_lm);
  } else {
    if (!rays->photometric && !(rays->header_flux_lm > 0.0))
      n.fail_key("file", path.string() + " holds radiometric flux (W) only: give flux_lm");
    flux = rays->header_flux_lm > 0.0 ? rays->header_flux_lm : rays->flux_sum();
    const std::string bad = flux_problem(flux);
    if (!bad.empty())
      n.fail_key("file", path.string() + ": the rays' flux (" +
                             (rays->header_flux_lm > 0.0 ? "the header's total" : "their sum") + ") " + bad +
                             ": give flux_lm");
    n.record("flux_lm", flux);
  }
  if (!(rays->flux_sum() > 0.0)) n.fail_key("file", path.string() + ": every ray has zero flux");
  if (!std::isfinite(rays->flux_sum()))
    n.fail_key("file", path.string() + ": the rays' flux adds up beyond double precision");
  require_photon_method(n, "a ray_file source");
  // Without replacement: the run may not trace more photons than the file has rays, unless
  // it says it accepts reuse (checked against the solver, lightguide/design.cpp).
  const bool reuse = n.boolean("reuse", false);
  n.context().ray_limits.push_back({n.pointer() + "/file", path.string(), uint64_t(rays->rays.size()), reuse});
  const json& root = n.context().root;
  uint64_t seed = solver_settings{}.seed;
  if (root.is_object() && root.contains("solver") && root["solver"].is_object() && root["solver"].contains("seed") &&
      root["solver"]["seed"].is_number_unsigned())
    seed = root["solver"]["seed"].get<uint64_t>();
  return make_ray_file_source(std::move(rays), pl, flux, hash_combine(seed, 0x7a7f11e5ull), file);
}

const std::vector<std::pair<std::string, source_factory>>& source_factories() {
  static const std::vector<std::pair<std::string, source_factory>> table = {
      {"point",
       [](const spec_node& n, double flux) { return make_point_source(flux, n.point("position")); }},
      {"lambertian_disc",
       [](const spec_node& n, double flux) {
         const vec3 c = n.point("center");
         const vec3 normal = n.direction("normal");
         const double r = n.length("radius");
         return make_lambertian_disc(flux, c, normal, r, read_emitter_profile(n));
       }},
      {"lambertian_rect",
       [](const spec_node& n, double flux) {
         const vec3 c = n.point("center");
         const vec3 normal = n.direction("normal");
         const vec3 up = n.direction("up", vec3::UnitY());
         if (std::abs(up.dot(normal)) > 1.0 - 1e-9) n.fail_key("up", "must not be parallel to normal");
         const auto size = n.pair_in("size", min_length_mm, max_length_mm);
         return make_lambertian_rect(flux, c, normal, up, size[0], size[1], read_emitter_profile(n));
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
  if (type == "ies") return st.scn.add_source(read_ies_source(entry));
  if (type == "ray_file") return st.scn.add_source(read_ray_file_source(entry));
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
  entry.fail_key("type", "unknown source type '" + type + "' (valid: " + valid + ", surface, ies, ray_file)");
}

}  // namespace lg
