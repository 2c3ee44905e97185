// Detectors in a spec: "detectors": [{"type": "irradiance_plane", ...}].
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
//     [0,1,0]); fov_deg (deg, 40, (0, 170)): full vertical field of view; pixels ([w, h],
//     [1, 4096] each); aperture_radius_mm (mm, 0, >= 0): a thin lens of this radius, 0 = a
//     pinhole; focus_distance_mm (mm, required with a lens, > 0): the plane in focus, along
//     the viewing direction. Estimates the mean luminance (cd/m^2) per pixel over the pixel
//     and the lens; needs a solver that traces eye paths (not forward).
//   luminance_meter: id (string); position (vec3, mm): centre of the aperture; direction
//     (vec3): where it points; half_angle_deg (deg, required, (0, 90)): acceptance half-angle;
//     aperture_radius_mm (mm, 0, >= 0): aperture disc normal to direction, 0 = a point. One
//     reading: the luminance (cd/m^2) averaged over the aperture and the acceptance cone,
//     weighted by the cosine to the axis (flux through the aperture within the cone over its
//     etendue), as a spot luminance meter reads.
#include <cmath>

#include "lightguide/spec_build.h"

namespace lg {

namespace {

void read_camera(const spec_node& entry, build_state& st) {
  luminance_camera c;
  c.id = read_unique_id(entry, st);
  c.position = entry.vector3("position");
  c.look_at = entry.vector3("look_at");
  if ((c.look_at - c.position).norm() < 1e-9) entry.fail_key("look_at", "must differ from position");
  c.up = entry.direction("up", vec3::UnitY());
  if ((c.look_at - c.position).normalized().cross(c.up).norm() < 1e-9)
    entry.fail_key("up", "must not be parallel to the viewing direction");
  c.fov_deg = entry.number_in("fov_deg", 40.0, 0.0, 170.0, true, true);
  const auto px = entry.int_pair_in("pixels", 1, 4096);
  c.width = int(px[0]);
  c.height = int(px[1]);
  c.aperture_radius_mm = entry.number_in("aperture_radius_mm", 0.0, 0.0, 1e6);
  if (c.aperture_radius_mm > 0.0)
    c.focus_distance_mm = entry.number_in("focus_distance_mm", std::nullopt, 0.0, 1e9, true);
  else if (entry.has("focus_distance_mm"))
    entry.fail_key("focus_distance_mm", "needs aperture_radius_mm > 0 (a pinhole is in focus everywhere)");
  st.scn.add_camera(std::move(c));
}

void read_meter(const spec_node& entry, build_state& st) {
  luminance_camera c;
  c.kind = camera_kind::meter;
  c.id = read_unique_id(entry, st);
  c.position = entry.vector3("position");
  const vec3 dir = entry.direction("direction");
  c.look_at = c.position + dir;
  c.up = std::abs(dir.y()) < 0.9 ? vec3::UnitY() : vec3::UnitX();
  c.half_angle_deg = entry.number_in("half_angle_deg", std::nullopt, 0.0, 90.0, true, true);
  c.aperture_radius_mm = entry.number_in("aperture_radius_mm", 0.0, 0.0, 1e6);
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
  d.id = read_unique_id(entry, st);
  if (type == "cylinder_surface") {
    d.shape = detector_shape::cylinder;
    const vec3 base = entry.vector3("base");
    d.normal = entry.direction("axis");
    d.up = entry.direction("up", vec3::UnitY());
    if (std::abs(d.up.dot(d.normal)) > 1.0 - 1e-9) entry.fail_key("up", "must not be parallel to axis");
    d.width = entry.number_in("length", std::nullopt, 0.0, HUGE_VAL, true);
    d.radius = entry.number_in("radius", std::nullopt, 0.0, HUGE_VAL, true);
    d.height = 2.0 * pi * d.radius;
    d.center = base + 0.5 * d.width * d.normal;
  } else {
    d.center = entry.vector3("center");
    d.normal = entry.direction("normal");
    d.up = entry.direction("up", vec3::UnitY());
    if (std::abs(d.up.dot(d.normal)) > 1.0 - 1e-9) entry.fail_key("up", "must not be parallel to normal");
    const auto size = entry.pair_positive("size");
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
