// Detectors in a spec: "detectors": [{"type": "irradiance_plane", ...}].
//   Every id names result files (ID.csv, ...): 1 to 100 characters of A-Z a-z 0-9 . _ -, not
//   starting with '.' or '-', and no two detectors' or cameras' files may share a name, letter
//   case ignored (macOS and Windows file systems). Lengths are in [1e-6, 1e7] mm, coordinates
//   within +-1e7 mm.
//   irradiance_plane: id (string); center (vec3, mm); normal (vec3, front side); up (vec3,
//     [0,1,0], the detector's local +y); size ([w, h], mm); cells ([nx, ny], [1, 4096] each);
//     absorbing (bool, true): true stops photons; false is a virtual plane that counts and
//     lets them pass. Counts photons arriving at its front side. Cells are reported in the
//     detector's own frame: x along up x normal, y along up, origin at the centre.
//     uniformity_roi_mm ([x_min, y_min, x_max, y_max], mm, whole grid): uniformity metrics
//     over the cells whose centres lie inside (at least one must);
//     uniformity_targets ({metric: number >= 0}, none): pass thresholds for min_over_max,
//     min_over_mean, nine_point, thirteen_point (value >= target) and cv (value <= target);
//     see analysis/uniformity.h.
//   cylinder_surface: id (string); base (vec3, mm): centre of the start circle; axis (vec3);
//     length (mm, > 0); radius (mm, > 0); up (vec3, [0,1,0], not parallel to axis): where
//     azimuth 0 lies; cells ([n_axial, n_azimuthal], [1, 4096] each); absorbing (bool, true);
//     uniformity_roi_mm / uniformity_targets as above. Counts the light leaving the cylinder's
//     inside (a guide's emission); cells are reported with x = distance along the axis from
//     the middle and y = arc length from azimuth 0 (towards axis x up), see core/detector.h.
//   luminance_camera: id (string); position (vec3, mm); look_at (vec3, mm); up (vec3,
//     [0,1,0]); fov_deg (deg, 40, [0.001, 170)): full vertical field of view; pixels ([w, h],
//     [1, 4096] each); aperture_radius_mm (mm, 0): a thin lens of this radius, 0 = a
//     pinhole; focus_distance_mm (mm, required with a lens, > 0): the plane in focus, along
//     the viewing direction. Estimates the mean luminance (cd/m^2) per pixel over the pixel
//     and the lens; needs a solver that traces eye paths (not forward).
//   luminance_meter: id (string); position (vec3, mm): centre of the aperture; direction
//     (vec3): where it points; half_angle_deg (deg, required, [0.001, 90)): acceptance half-angle;
//     aperture_radius_mm (mm, 0): aperture disc normal to direction, 0 = a point. One
//     reading: the luminance (cd/m^2) averaged over the aperture and the acceptance cone,
//     weighted by the cosine to the axis (flux through the aperture within the cone over its
//     etendue), as a spot luminance meter reads.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "lightguide/spec_build.h"

namespace lg {

namespace {

constexpr size_t max_id_length = 100;
// Smallest field of view or acceptance angle: below it the solid angles that divide the
// luminance underflow.
constexpr double min_angle_deg = 1e-3;

// Names every run writes beside the detectors' files (analysis/results.cpp, cli/), and the
// compare folder's records, which the output folder checks look for.
constexpr const char* fixed_output_names[] = {"summary.json", "report.html",    "timing.json",
                                              "checkpoint.lgck", "spec.json", "comparison.csv"};

enum class output_kind { irradiance, camera, meter };

// The files an id writes into the results folder, as analysis/results.cpp write_results names
// them (temporaries start with '.', which no id does); a meter writes none (its reading is in
// summary.json).
std::vector<std::string> output_names(const std::string& id, output_kind kind) {
  if (kind == output_kind::irradiance)
    return {id + ".csv", id + "_profile.csv", id + "_grid.csv", id + ".exr"};
  if (kind == output_kind::camera) return {id + ".csv", id + ".exr", id + ".png"};
  return {};
}

std::string folded(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Reads the id and checks it is a portable file-name stem whose files collide with no earlier
// detector's or camera's (the pointer then names this, the second, entry).
std::string read_output_id(const spec_node& entry, build_state& st, output_kind kind) {
  if (entry.has("id") && entry.value()["id"].is_string()) {
    const std::string id = entry.value()["id"].get<std::string>();
    if (id.empty() || id.size() > max_id_length)
      entry.fail_key("id", "must have 1 to " + std::to_string(max_id_length) + " characters (it names "
                           "result files), got " + std::to_string(id.size()));
    for (const char c : id)
      if (!(std::isalnum(static_cast<unsigned char>(c)) && static_cast<unsigned char>(c) < 128) &&
          c != '.' && c != '_' && c != '-') {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned char>(c));
        entry.fail_key("id", std::string("may hold only A-Z a-z 0-9 . _ - (it names result files), "
                                         "got character ") + code);
      }
    if (id[0] == '.' || id[0] == '-')
      entry.fail_key("id", "must not start with '.' or '-' (it names result files)");
  }
  const std::string id = read_unique_id(entry, st);
  std::vector<std::pair<std::string, std::string>> taken;  // folded file name, who writes it
  for (const char* n : fixed_output_names) taken.push_back({n, "the run itself"});
  for (const auto& d : st.scn.detectors())
    for (const auto& n : output_names(d.id, output_kind::irradiance))
      taken.push_back({folded(n), "detector '" + d.id + "'"});
  for (const auto& c : st.scn.cameras()) {
    const output_kind k = c.kind == camera_kind::meter ? output_kind::meter : output_kind::camera;
    for (const auto& n : output_names(c.id, k)) taken.push_back({folded(n), "camera '" + c.id + "'"});
  }
  for (const std::string& n : output_names(id, kind))
    for (const auto& [other, who] : taken)
      if (folded(n) == other)
        entry.fail_key("id", "'" + id + "' would write " + n + ", a file " + who +
                                 " writes too (letter case ignored): choose another id");
  return id;
}

void read_camera(const spec_node& entry, build_state& st) {
  luminance_camera c;
  c.id = read_output_id(entry, st, output_kind::camera);
  c.position = entry.point("position");
  c.look_at = entry.point("look_at");
  if ((c.look_at - c.position).norm() < 1e-9) entry.fail_key("look_at", "must differ from position");
  c.up = entry.direction("up", vec3::UnitY());
  if ((c.look_at - c.position).normalized().cross(c.up).norm() < 1e-9)
    entry.fail_key("up", "must not be parallel to the viewing direction");
  c.fov_deg = entry.number_in("fov_deg", 40.0, min_angle_deg, 170.0, false, true);
  const auto px = entry.int_pair_in("pixels", 1, 4096);
  c.width = int(px[0]);
  c.height = int(px[1]);
  c.aperture_radius_mm = entry.length("aperture_radius_mm", 0.0, true);
  if (c.aperture_radius_mm > 0.0)
    c.focus_distance_mm = entry.length("focus_distance_mm");
  else if (entry.has("focus_distance_mm"))
    entry.fail_key("focus_distance_mm", "needs aperture_radius_mm > 0 (a pinhole is in focus everywhere)");
  st.scn.add_camera(std::move(c));
}

void read_meter(const spec_node& entry, build_state& st) {
  luminance_camera c;
  c.kind = camera_kind::meter;
  c.id = read_output_id(entry, st, output_kind::meter);
  c.position = entry.point("position");
  const vec3 dir = entry.direction("direction");
  c.look_at = c.position + dir;
  c.up = std::abs(dir.y()) < 0.9 ? vec3::UnitY() : vec3::UnitX();
  c.half_angle_deg = entry.number_in("half_angle_deg", std::nullopt, min_angle_deg, 90.0, false, true);
  c.aperture_radius_mm = entry.length("aperture_radius_mm", 0.0, true);
  c.width = c.height = 1;
  c.fov_deg = 2.0 * c.half_angle_deg;
  st.scn.add_camera(std::move(c));
}

// The names analysis/uniformity.h reports (kept here so the spec library needs no analysis).
constexpr const char* uniformity_metrics[] = {"min_over_max", "min_over_mean", "cv", "nine_point",
                                              "thirteen_point"};

void read_uniformity_keys(const spec_node& entry, const irradiance_detector& d) {
  if (entry.has("uniformity_targets")) {
    const spec_node t = entry.child("uniformity_targets");
    t.require_object();
    for (const std::string& name : t.member_names()) {
      bool known = false;
      for (const char* m : uniformity_metrics) known = known || name == m;
      if (!known)
        t.fail_key(name, "unknown uniformity metric (valid: min_over_max, min_over_mean, cv, "
                         "nine_point, thirteen_point)");
      t.number_in(name, std::nullopt, 0.0, HUGE_VAL);
    }
    if (t.member_names().empty()) entry.record("uniformity_targets", json::object());
  }
  if (entry.has("uniformity_roi_mm")) {
    const spec_node r = entry.child("uniformity_roi_mm");
    const json& v = r.value();
    if (!v.is_array() || v.size() != 4)
      r.fail("must be [x_min, y_min, x_max, y_max] in mm, got " + json_type_name(v));
    std::array<double, 4> b;
    for (size_t i = 0; i < 4; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        r.element(i).fail("must be a finite number");
      b[i] = v[i].get<double>();
    }
    if (!(b[0] < b[2]) || !(b[1] < b[3])) r.fail("needs x_min < x_max and y_min < y_max");
    bool cx = false, cy = false;
    for (int ix = 0; ix < d.nx; ++ix) cx = cx || (d.cell_x(ix) >= b[0] && d.cell_x(ix) <= b[2]);
    for (int iy = 0; iy < d.ny; ++iy) cy = cy || (d.cell_y(iy) >= b[1] && d.cell_y(iy) <= b[3]);
    if (!cx || !cy) r.fail("contains no cell centre of the detector");
    entry.record("uniformity_roi_mm", v);
  }
}

}  // namespace

void read_detector_entry(const spec_node& entry, build_state& st) {
  entry.require_object();
  const std::string type = entry.string("type");
  if (type == "luminance_camera") return read_camera(entry, st);
  if (type == "luminance_meter") return read_meter(entry, st);
  if (type != "irradiance_plane" && type != "cylinder_surface")
    entry.fail_key("type", "unknown detector type '" + type +
                               "' (valid: irradiance_plane, cylinder_surface, luminance_camera, "
                               "luminance_meter)");
  irradiance_detector d;
  d.id = read_output_id(entry, st, output_kind::irradiance);
  if (type == "cylinder_surface") {
    d.shape = detector_shape::cylinder;
    const vec3 base = entry.point("base");
    d.normal = entry.direction("axis");
    d.up = entry.direction("up", vec3::UnitY());
    if (std::abs(d.up.dot(d.normal)) > 1.0 - 1e-9) entry.fail_key("up", "must not be parallel to axis");
    d.width = entry.length("length");
    d.radius = entry.length("radius");
    d.height = 2.0 * pi * d.radius;
    d.center = base + 0.5 * d.width * d.normal;
  } else {
    d.center = entry.point("center");
    d.normal = entry.direction("normal");
    d.up = entry.direction("up", vec3::UnitY());
    if (std::abs(d.up.dot(d.normal)) > 1.0 - 1e-9) entry.fail_key("up", "must not be parallel to normal");
    const auto size = entry.pair_in("size", min_length_mm, max_length_mm);
    d.width = size[0];
    d.height = size[1];
  }
  const auto cells = entry.int_pair_in("cells", 1, 4096);
  d.nx = int(cells[0]);
  d.ny = int(cells[1]);
  d.absorbing = entry.boolean("absorbing", true);
  read_uniformity_keys(entry, d);
  st.scn.add_detector(std::move(d));
}

}  // namespace lg
