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
//     uniformity_roi_mm (mm, whole grid): the region the uniformity metrics cover, in the
//     detector frame: a rectangle [x_min, y_min, x_max, y_max], a circle {"circle": {"center":
//     [x, y], "radius": r}} or a simple polygon {"polygon": [[x, y], ...]} (>= 3 vertices,
//     either orientation, no edge touching another but its neighbours at their shared vertex).
//     At least one cell centre must lie inside. Cells count by their area share inside, see
//     analysis/uniformity.h;
//     uniformity_targets ({metric: number >= 0}, none): pass thresholds for min_over_max,
//     min_over_mean, nine_point, thirteen_point (value >= target) and cv (value <= target);
//     see analysis/uniformity.h.
//   cylinder_surface: id (string); base (vec3, mm): centre of the start circle; axis (vec3);
//     length (mm, > 0); radius (mm, > 0); up (vec3, [0,1,0], not parallel to axis): where
//     azimuth 0 lies; cells ([n_axial, n_azimuthal], [1, 4096] each); absorbing (bool, true);
//     uniformity_roi_mm / uniformity_targets as above. Counts the light leaving the cylinder's
//     inside (a guide's emission); cells are reported with x = distance along the axis from
//     the middle and y = arc length from azimuth 0 (towards axis x up), see core/detector.h.
//   surface_receiver: id (string); on (string "GEOMETRY_ID/ROLE", or an array of them,
//     required): the faces it counts at, any role of a generated or imported geometry (a
//     generated part's id is GEOMETRY_ID.PART, e.g. bar.back_reflector); measure (string,
//     required): incident (light arriving at the faces), exiting (light leaving them, after
//     they reflected or refracted it) or absorbed (by the faces' material); side (string):
//     which side of the faces the light arrives from or leaves into: outside, inside or both
//     on faces of solids (default: exiting outside, incident inside, absorbed both), front
//     (the side the faces' winding normals point to), back or both on faces that bound no
//     solid (default both); cells ([nu, nv], [1, 4096] each); up (vec3, optional): the
//     frame's y on flat faces, azimuth 0 on a cylinder's side (core/receiver_layout.h);
//     uniformity_roi_mm / uniformity_targets as above. The faces must be flat or the side of
//     a cylinder: cells lie in their own frame (a plane: x = up x normal, y = up, from the
//     centre of their bounding rectangle; a cylinder: x along the axis from the middle, y =
//     arc length from azimuth 0), a cell's illuminance is its flux over the faces' area in
//     it (cells without faces are undefined), and the resolved spec lists the frame under
//     derived. It changes no photon: the faces' optics stay as they are. Not angular_cells;
//     measure absorbed needs photons (not method path).
//   irradiance_plane, cylinder_surface and surface_receiver may add luminance ({"direction":
//     [x, y, z] or "normal", "half_angle_deg": a in [0.001, 90)}, none): each cell also counts
//     the photons arriving within a of the direction (model space: where a viewer at the
//     detector looks; "normal": the normal each photon is counted against) and reports
//     luminance (cd/m^2): their flux over the cell's etendue for the cone, the integral over
//     its area of the cone's projected solid angle, exact for flat facets (core/detector.h,
//     core/cone_etendue.h); a CSV column luminance_cd_m2, ID_luminance.png, summary.json's
//     luminance. Needs photons (not method path). uniformity_of (string, "illuminance"):
//     "luminance" computes the uniformity metrics on the luminance cells.
//   luminance_meter under method forward: counts the photons crossing its aperture (it needs
//     aperture_radius_mm > 0) within its cone: flux over the etendue pi a^2 pi sin^2(half angle).
//   irradiance_plane, cylinder_surface and surface_receiver may add path_filter (object,
//     none): the detector counts only the photons whose paths pass it, e.g. the light that
//     came via the end mirror: hit (array of names the path met; "!NAME": never met), fate
//     (detected | absorbed | escaped | returned | terminated), min_bounces (integer >= 0), last
//     (a name or an array: what the light met last; "none": nothing), detector ({"id": an
//     earlier detector, "cells": [x0, x1, y0, y1], inclusive cell indices, optional}); names
//     are "GEOMETRY_ID/ROLE" or a geometry id (lightguide/path_filter_spec.h). It changes no
//     photon (an absorbing detector still stops every one). Needs method forward.
//   Both may add angular_cells ([n_theta, n_phi], n_theta in [1, 180], n_phi in [1, 360],
//     none): the photons counted also binned by the direction they arrive from (theta from
//     the front normal in equal-angle bins over [0, 90], phi from local x towards y over
//     [0, 360), core/detector.h); writes ID_angular.csv. Needs photons: not method path.
//   far_field: id (string); center (vec3, mm, [0,0,0]): the photometric centre, recorded only
//     (a far field ignores where photons leave); axis (vec3, [0,0,-1]): gamma = 0; up (vec3,
//     [1,0,0], not parallel to axis): the C = 0 half-plane; cells ([n_C, n_gamma], n_C in
//     [1, 3600], n_gamma in [1, 1800]) over C in [0, 360), gamma in [0, 180]. Bins every
//     photon that escapes the scene by direction (core/far_field.h: C from up towards
//     up x axis); writes ID.csv, ID.ies, ID.ldt. Needs photons: method forward, sppm or auto.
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
#include <functional>

#include "core/receiver_layout.h"
#include "lightguide/path_filter_spec.h"
#include "lightguide/spec_build.h"

namespace lg {

namespace {

constexpr size_t max_id_length = 100;
// Smallest field of view or acceptance angle: below it the solid angles that divide the
// luminance underflow.
constexpr double min_angle_deg = 1e-3;

// Names every run writes beside the detectors' files (analysis/results.cpp, cli/), and the
// compare folder's records, which the output folder checks look for.
constexpr const char* fixed_output_names[] = {"summary.json",    "report.html", "timing.json",
                                              "checkpoint.lgck", "spec.json",   "comparison.csv",
                                              "comparison.csv.json"};

enum class output_kind { irradiance, cylinder, camera, meter, far_field };

// The files an id writes into the results folder, as analysis/results.cpp write_results names
// them (temporaries start with '.', which no id does); a meter writes none (its reading is in
// summary.json). angular: the detector has angular_cells (ID_angular.csv).
std::vector<std::string> output_names(const std::string& id, output_kind kind, bool angular = false,
                                      bool luminance = false) {
  std::vector<std::string> csv;
  if (kind == output_kind::irradiance || kind == output_kind::cylinder)
    csv = {id + ".csv", id + "_profile.csv", id + "_grid.csv"};
  if (angular) csv.push_back(id + "_angular.csv");
  if (kind == output_kind::cylinder) csv.push_back(id + "_axial.csv");
  if (kind == output_kind::camera || kind == output_kind::far_field) csv = {id + ".csv"};
  std::vector<std::string> out;
  for (const std::string& c : csv) {
    out.push_back(c);
    out.push_back(c + ".json");  // the CSV's sidecar
  }
  if (kind == output_kind::far_field) {
    out.push_back(id + ".ies");
    out.push_back(id + ".ldt");
  } else if (kind != output_kind::meter) {
    out.push_back(id + ".exr");
    out.push_back(id + ".png");
  }
  if (luminance) out.push_back(id + "_luminance.png");
  return out;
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
    for (const auto& n : output_names(d.id, d.shape == detector_shape::cylinder ? output_kind::cylinder
                                                                                 : output_kind::irradiance,
                                      d.angular(), d.luminance))
      taken.push_back({folded(n), "detector '" + d.id + "'"});
  for (const auto& f : st.scn.far_fields())
    for (const auto& n : output_names(f.id, output_kind::far_field))
      taken.push_back({folded(n), "far field '" + f.id + "'"});
  for (const auto& c : st.scn.cameras()) {
    const output_kind k = c.kind == camera_kind::meter ? output_kind::meter : output_kind::camera;
    for (const auto& n : output_names(c.id, k)) taken.push_back({folded(n), "camera '" + c.id + "'"});
  }
  const bool grid = kind == output_kind::irradiance || kind == output_kind::cylinder;
  const bool angular = grid && entry.value().contains("angular_cells");
  const bool luminance = grid && entry.value().contains("luminance");
  for (const std::string& n : output_names(id, kind, angular, luminance))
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

// Far-field bins: 0.1 degree is finer than any goniophotometer resolves.
constexpr int max_c_cells = 3600, max_gamma_cells = 1800;

void read_far_field(const spec_node& entry, build_state& st) {
  far_field_detector f;
  f.id = read_output_id(entry, st, output_kind::far_field);
  f.center = entry.point("center", vec3::Zero());
  f.axis = entry.direction("axis", -vec3::UnitZ());
  f.up = entry.direction("up", vec3::UnitX());
  if (std::abs(f.up.dot(f.axis)) > 1.0 - 1e-9)
    entry.fail_key("up", "must not be parallel to axis (it fixes the C = 0 half-plane)");
  const auto cells = entry.int_pair_in("cells", 1, max_c_cells);
  if (cells[1] > max_gamma_cells)
    entry.child("cells").element(1).fail("n_gamma must be in [1, " + std::to_string(max_gamma_cells) +
                                         "] (0.1 degree bins), got " + std::to_string(cells[1]));
  f.n_c = int(cells[0]);
  f.n_gamma = int(cells[1]);
  st.scn.add_far_field(std::move(f));
}

// The names analysis/uniformity.h reports (kept here so the spec library needs no analysis).
constexpr const char* uniformity_metrics[] = {"min_over_max", "min_over_mean", "cv", "nine_point",
                                              "thirteen_point"};

// A point [x, y] of a region of interest: finite numbers within the coordinate range.
std::array<double, 2> roi_point(const spec_node& n) {
  const json& v = n.value();
  if (!v.is_array() || v.size() != 2) n.fail("must be [x, y] in mm, got " + json_type_name(v));
  std::array<double, 2> p;
  for (size_t i = 0; i < 2; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()) ||
        std::abs(v[i].get<double>()) > max_length_mm)
      n.element(i).fail("must be a finite number within +-" + std::to_string(int64_t(max_length_mm)) +
                        " mm");
    p[i] = v[i].get<double>();
  }
  return p;
}

using point2 = std::array<double, 2>;
double cross(const point2& o, const point2& a, const point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}
// Whether closed segments pq and rs share a point (touching and collinear overlap included).
bool segments_meet(const point2& p, const point2& q, const point2& r, const point2& s) {
  const double d1 = cross(r, s, p), d2 = cross(r, s, q), d3 = cross(p, q, r), d4 = cross(p, q, s);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  const auto on = [](const point2& a, const point2& b, const point2& c, double d) {  // c on ab
    return d == 0.0 && std::min(a[0], b[0]) <= c[0] && c[0] <= std::max(a[0], b[0]) &&
           std::min(a[1], b[1]) <= c[1] && c[1] <= std::max(a[1], b[1]);
  };
  return on(r, s, p, d1) || on(r, s, q, d2) || on(p, q, r, d3) || on(p, q, s, d4);
}

// uniformity_roi_mm: a rectangle, circle or simple polygon (analysis/uniformity.h computes the
// cells' shares); inside() tells whether a point of the detector frame lies in it.
void read_roi(const spec_node& r, const irradiance_detector& d) {
  const json& v = r.value();
  std::function<bool(double, double)> inside;
  const char* forms = "must be [x_min, y_min, x_max, y_max], {\"circle\": {\"center\": [x, y], "
                      "\"radius\": r}} or {\"polygon\": [[x, y], ...]} in mm";
  if (v.is_array()) {
    if (v.size() != 4) r.fail(std::string(forms) + ", got an array of " + std::to_string(v.size()));
    std::array<double, 4> b;
    for (size_t i = 0; i < 4; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        r.element(i).fail("must be a finite number");
      b[i] = v[i].get<double>();
    }
    if (!(b[0] < b[2]) || !(b[1] < b[3])) r.fail("needs x_min < x_max and y_min < y_max");
    inside = [b](double x, double y) { return x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3]; };
  } else if (v.is_object()) {
    const bool circle = r.has("circle"), polygon = r.has("polygon");
    if (circle == polygon)
      r.fail(std::string(forms) + (circle ? ": give a circle or a polygon, not both" : ""));
    if (circle) {
      const spec_node c = r.child("circle");
      c.require_object();
      const point2 o = roi_point(c.child("center"));
      const double radius = c.length("radius");
      inside = [o, radius](double x, double y) {
        return (x - o[0]) * (x - o[0]) + (y - o[1]) * (y - o[1]) <= radius * radius;
      };
    } else {
      const spec_node p = r.child("polygon");
      if (!p.is_array() || p.size() < 3)
        p.fail("must be an array of >= 3 vertices [x, y], got " +
               (p.is_array() ? "an array of " + std::to_string(p.size()) : json_type_name(p.value())));
      std::vector<point2> q;
      for (size_t i = 0; i < p.size(); ++i) q.push_back(roi_point(p.element(i)));
      const size_t n = q.size();
      // Edge faults at a vertex first, so the message names the vertex rather than a crossing.
      for (size_t i = 0; i < n; ++i)
        if (q[i] == q[(i + 1) % n]) p.element((i + 1) % n).fail("repeats the vertex before it");
      for (size_t i = 0; i < n; ++i) {
        const point2 &a = q[i], &b = q[(i + 1) % n], &c = q[(i + 2) % n];
        // Neighbouring edges meet only at their shared vertex: not folding back onto each other.
        if (cross(a, b, c) == 0.0 &&
            (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1]) < 0.0)
          p.element((i + 1) % n).fail("folds the polygon back along its edge (not simple)");
      }
      for (size_t i = 0; i < n; ++i) {
        const point2 &a = q[i], &b = q[(i + 1) % n];
        for (size_t j = i + 2; j < n; ++j) {
          if ((j + 1) % n == i) continue;  // the edge before i: neighbours
          if (segments_meet(a, b, q[j], q[(j + 1) % n]))
            p.fail("is not simple: edge " + std::to_string(i) + " (vertices " + std::to_string(i) +
                   ", " + std::to_string((i + 1) % n) + ") meets edge " + std::to_string(j) +
                   " (vertices " + std::to_string(j) + ", " + std::to_string((j + 1) % n) + ")");
        }
      }
      double area = 0.0;
      for (size_t i = 0; i < n; ++i) area += cross({0.0, 0.0}, q[i], q[(i + 1) % n]);
      if (area == 0.0) p.fail("encloses no area");
      inside = [q](double x, double y) {  // even-odd crossings of a ray towards +x
        bool in = false;
        for (size_t i = 0, j = q.size() - 1; i < q.size(); j = i++)
          if ((q[i][1] > y) != (q[j][1] > y) &&
              x < q[j][0] + (y - q[j][1]) * (q[i][0] - q[j][0]) / (q[i][1] - q[j][1]))
            in = !in;
        return in;
      };
    }
  } else {
    r.fail(std::string(forms) + ", got " + json_type_name(v));
  }
  bool any = false;
  for (int iy = 0; iy < d.ny && !any; ++iy)
    for (int ix = 0; ix < d.nx && !any; ++ix) any = inside(d.cell_x(ix), d.cell_y(iy));
  if (!any) r.fail("contains no cell centre of the detector");
}

// Angular cells: 0.5 deg in theta and 1 deg in phi are finer than an exit cone needs, and keep
// the per-thread counters of one detector under 8 MiB.
constexpr int max_theta_cells = 180, max_phi_cells = 360;

std::string solver_method_of(const spec_node& entry) {
  const json& root = entry.context().root;
  const json* solver = root.is_object() && root.contains("solver") ? &root["solver"] : nullptr;
  return solver && solver->is_object() && solver->contains("method") && (*solver)["method"].is_string()
             ? (*solver)["method"].get<std::string>()
             : "auto";
}

void read_angular_cells(const spec_node& entry, irradiance_detector& d) {
  const auto a = entry.int_pair_in("angular_cells", 1, max_phi_cells);
  if (a[0] > max_theta_cells)
    entry.child("angular_cells").element(0).fail("n_theta must be in [1, " + std::to_string(max_theta_cells) +
                                                 "] (0.5 degree bins over 0-90), got " + std::to_string(a[0]));
  // The tallies come from traced photons; method path traces none.
  if (solver_method_of(entry) == "path")
    entry.fail_key("angular_cells", "bins the photons the detector counts by direction, and method 'path' "
                                    "traces none: use method 'forward', 'sppm' or 'auto'");
  d.n_theta = int(a[0]);
  d.n_phi = int(a[1]);
}

// luminance: {"direction": [x, y, z] | "normal", "half_angle_deg": a} (core/detector.h), and
// uniformity_of: illuminance | luminance. Read once the frame and cells are known.
void read_luminance(const spec_node& entry, irradiance_detector& d) {
  if (entry.has("luminance")) {
    const spec_node l = entry.child("luminance");
    l.require_object();
    if (solver_method_of(entry) == "path")
      entry.fail_key("luminance", "counts the photons arriving within its cone, and method 'path' traces none: "
                                  "use method 'forward', 'sppm' or 'auto' (or a luminance_meter)");
    if (l.has("direction") && l.value()["direction"].is_string()) {
      if (l.string("direction") != "normal")
        l.fail_key("direction", "must be a vector [x, y, z] (where a viewer at the detector looks) or \"normal\"");
      d.lum_normal = true;
    } else {
      d.lum_direction = l.direction("direction");
    }
    d.lum_half_angle_deg = l.number_in("half_angle_deg", std::nullopt, min_angle_deg, 90.0, false, true);
    d.luminance = true;
    d.compute_luminance_etendue();
    double total = 0.0;
    for (double e : d.lum_etendue_mm2_sr) total += e;
    if (!(total > 0.0))
      l.fail_key("direction", "the cone around it lies wholly behind the detector's front: no light it counts "
                              "can arrive from there (the direction is where a viewer at the detector looks)");
  }
  const std::string of = entry.string("uniformity_of", "illuminance");
  if (of == "luminance") {
    if (!d.luminance) entry.fail_key("uniformity_of", "'luminance' needs a luminance block on the detector");
    d.uniformity_of_luminance = true;
  } else if (of != "illuminance") {
    entry.fail_key("uniformity_of", "unknown quantity '" + of + "' (valid: illuminance, luminance)");
  }
}

void read_path_filter(const spec_node& entry, irradiance_detector& d, const build_state& st) {
  if (!entry.has("path_filter")) return;
  const spec_node n = entry.child("path_filter");
  n.require_object();
  if (solver_method_of(entry) != "forward")
    entry.fail_key("path_filter", "sorts the photons by their whole paths, which only method 'forward' "
                                  "counts so (its detector counts wait for the photon's end)");
  path_filter f;
  const auto names = [&](const std::string& key, auto&& add) {
    if (!n.has(key)) return;
    const spec_node v = n.child(key);
    const auto one = [&](const spec_node& e) {
      if (!e.is_string()) e.fail("must be a name, got " + json_type_name(e.value()));
      try {
        add(e.value().get<std::string>());
      } catch (const path_filter_error& x) {
        e.fail(x.what());
      }
    };
    if (v.is_array()) {
      if (v.size() == 0) v.fail("must name at least one surface");
      for (size_t i = 0; i < v.size(); ++i) one(v.element(i));
    } else {
      one(v);
    }
  };
  names("hit", [&](const std::string& s) { add_hit(f, st.scn, s); });
  names("last", [&](const std::string& s) { add_last(f, st.scn, s); });
  if (n.has("fate")) {
    try {
      set_fate(f, n.string("fate"));
    } catch (const path_filter_error& x) {
      n.fail_key("fate", x.what());
    }
  }
  f.min_bounces = int(n.integer_in("min_bounces", 0, 0, 100'000'000));
  if (n.has("detector")) {
    const spec_node dn = n.child("detector");
    dn.require_object();
    const std::string id = dn.string("id");
    try {
      set_detector(f, st.scn, id, "");
    } catch (const path_filter_error& x) {
      dn.fail_key("id", std::string(x.what()) + "; it must come before this one in the list");
    }
    if (dn.has("cells")) {
      const spec_node c = dn.child("cells");
      const json& v = c.value();
      if (!v.is_array() || v.size() != 4) c.fail("must be [x0, x1, y0, y1] (inclusive cell indices)");
      int k[4];
      for (size_t i = 0; i < 4; ++i) {
        if (!v[i].is_number_integer()) c.element(i).fail("must be an integer cell index");
        k[i] = v[i].get<int>();
      }
      try {
        set_detector_cells(f, st.scn.detectors()[size_t(f.detector)], k[0], k[1], k[2], k[3]);
      } catch (const path_filter_error& x) {
        c.fail(x.what());
      }
    }
  }
  if (f.empty()) n.fail("keeps every path: give hit, fate, min_bounces, last or detector");
  d.filter = std::make_shared<const path_filter>(std::move(f));
}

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
    read_roi(entry.child("uniformity_roi_mm"), d);
    entry.record("uniformity_roi_mm", entry.value()["uniformity_roi_mm"]);
  }
}

// "GEOMETRY_ID/ROLE" -> (object, role) of the scene, or an error listing what there is.
std::pair<int, int> read_face_ref(const spec_node& n, const build_state& st) {
  if (!n.is_string()) n.fail("must be \"GEOMETRY_ID/ROLE\", got " + json_type_name(n.value()));
  const std::string s = n.value().get<std::string>();
  const size_t slash = s.rfind('/');
  const auto& objects = st.scn.objects();
  if (slash == std::string::npos || slash == 0 || slash + 1 == s.size()) {
    std::string ids;
    for (const auto& o : objects) ids += (ids.empty() ? "" : ", ") + o.id;
    n.fail("must be \"GEOMETRY_ID/ROLE\" (geometry: " + (ids.empty() ? std::string("none") : ids) + "), got '" + s + "'");
  }
  const std::string id = s.substr(0, slash), role = s.substr(slash + 1);
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].id != id) continue;
    const auto& roles = objects[i].mesh.roles;
    for (size_t r = 0; r < roles.size(); ++r)
      if (roles[r] == role) return {int(i), int(r)};
    std::string valid;
    for (const auto& r : roles) valid += (valid.empty() ? "" : ", ") + r;
    n.fail("'" + id + "' has no role '" + role + "' (roles: " + valid + ")");
  }
  std::string ids;
  for (const auto& o : objects) ids += (ids.empty() ? "" : ", ") + o.id;
  n.fail("no geometry '" + id + "' (geometry: " + (ids.empty() ? std::string("none") : ids) + ")");
}

void read_surface_receiver(const spec_node& entry, build_state& st) {
  irradiance_detector d;
  d.receiver = true;
  d.absorbing = false;
  // The faces.
  std::vector<std::pair<int, int>> faces;
  const spec_node on = entry.child("on");
  if (on.is_array()) {
    if (on.size() == 0) on.fail("must name at least one GEOMETRY_ID/ROLE");
    for (size_t i = 0; i < on.size(); ++i) {
      const auto f = read_face_ref(on.element(i), st);
      if (std::find(faces.begin(), faces.end(), f) != faces.end()) on.element(i).fail("is named twice");
      faces.push_back(f);
    }
  } else {
    faces.push_back(read_face_ref(on, st));
  }
  d.faces = faces;
  for (const auto& [o, r] : faces)
    d.face_names.push_back(st.scn.objects()[size_t(o)].id + "/" + st.scn.objects()[size_t(o)].mesh.roles[size_t(r)]);
  const std::string measure = entry.string("measure");
  if (measure == "incident") d.measure = attach_kind::incident;
  else if (measure == "exiting") d.measure = attach_kind::exiting;
  else if (measure == "absorbed") d.measure = attach_kind::absorbed;
  else entry.fail_key("measure", "unknown measure '" + measure + "' (valid: incident, exiting, absorbed)");
  if (d.measure == attach_kind::absorbed && solver_method_of(entry) == "path")
    entry.fail_key("measure", "'absorbed' counts the photons the faces absorb, and method 'path' traces none: "
                              "use method 'forward', 'sppm' or 'auto'");
  // Sides: outside / inside on solids, front / back on sheets.
  int solids = 0;
  for (const auto& [o, r] : faces) solids += st.scn.objects()[size_t(o)].medium >= 0;
  const bool all_solid = solids == int(faces.size()), none_solid = solids == 0;
  d.solid_faces = all_solid;
  const std::string fallback = all_solid ? (d.measure == attach_kind::exiting    ? "outside"
                                            : d.measure == attach_kind::incident ? "inside"
                                                                                 : "both")
                                         : "both";
  const std::string side = entry.string("side", fallback);
  if (side == "both") d.side = 0;
  else if (all_solid && side == "outside") d.side = 1;
  else if (all_solid && side == "inside") d.side = -1;
  else if (none_solid && side == "front") d.side = 1;
  else if (none_solid && side == "back") d.side = -1;
  else if (side == "outside" || side == "inside" || side == "front" || side == "back")
    entry.fail_key("side", "'" + side + "' " +
                               (all_solid ? "is for faces that bound no solid (valid here: outside, inside, both)"
                                : none_solid ? "is for faces of solids (valid here: front, back, both)"
                                             : "needs all faces on solids (outside, inside) or none (front, back); "
                                               "these are mixed: use both, or one receiver for each"));
  else
    entry.fail_key("side", "unknown side '" + side + "' (valid: " +
                               (all_solid ? "outside, inside, both" : none_solid ? "front, back, both" : "both") + ")");
  const auto cells = entry.int_pair_in("cells", 1, 4096);
  d.nx = int(cells[0]);
  d.ny = int(cells[1]);
  std::optional<vec3> up;
  if (entry.has("up")) up = entry.direction("up");
  if (entry.has("angular_cells"))
    entry.fail_key("angular_cells", "is not available on a surface_receiver: put a virtual irradiance_plane "
                                    "with angular_cells on the faces instead");
  // The frame and cells over the faces' triangles.
  std::vector<receiver_face> tris;
  for (const auto& [o, r] : faces) {
    const triangle_mesh& m = st.scn.objects()[size_t(o)].mesh;
    for (size_t f = 0; f < m.triangles.size(); ++f)
      if (m.face_role[f] == r) {
        receiver_face t;
        for (int k = 0; k < 3; ++k) t.v[k] = m.positions[m.triangles[f][size_t(k)]];
        t.geom = st.scn.object_geometry(size_t(o));
        t.prim = unsigned(f);
        tris.push_back(t);
      }
  }
  double extent = 1.0;
  for (const receiver_face& t : tris)
    for (const vec3& v : t.v) extent = std::max(extent, v.cwiseAbs().maxCoeff());
  try {
    layout_receiver(d, tris, up, 64.0 * 1.1920928955078125e-07 * extent);
  } catch (const std::invalid_argument& e) {
    (up && std::string(e.what()).find("up must") == 0 ? entry.fail_key("up", e.what())
                                                       : entry.fail_key("on", e.what()));
  }
  d.id = read_output_id(entry, st, d.shape == detector_shape::cylinder ? output_kind::cylinder
                                                                       : output_kind::irradiance);
  read_uniformity_keys(entry, d);
  read_luminance(entry, d);
  read_path_filter(entry, d, st);
  entry.has("derived");  // output only: the frame below
  json frame = {{"shape", d.shape == detector_shape::cylinder ? "cylinder" : "plane"},
                {"center", {d.center.x(), d.center.y(), d.center.z()}},
                {d.shape == detector_shape::cylinder ? "axis" : "normal", {d.normal.x(), d.normal.y(), d.normal.z()}},
                {"up", {d.up.x(), d.up.y(), d.up.z()}},
                {"size_mm", {d.width, d.height}}};
  if (d.shape == detector_shape::cylinder) frame["radius_mm"] = d.radius;
  double area = 0.0;
  for (double a : d.face_area_mm2) area += a;
  entry.record("derived", {{"frame", frame}, {"area_mm2", area}, {"triangles", tris.size()}});
  if (!entry.has("side")) entry.record("side", side);
  st.scn.add_detector(std::move(d));
}

}  // namespace

void read_detector_entry(const spec_node& entry, build_state& st) {
  entry.require_object();
  const std::string type = entry.string("type");
  if (type == "luminance_camera") return read_camera(entry, st);
  if (type == "luminance_meter") return read_meter(entry, st);
  if (type == "far_field") return read_far_field(entry, st);
  if (type == "surface_receiver") return read_surface_receiver(entry, st);
  if (type != "irradiance_plane" && type != "cylinder_surface")
    entry.fail_key("type", "unknown detector type '" + type +
                               "' (valid: irradiance_plane, cylinder_surface, surface_receiver, "
                               "far_field, luminance_camera, luminance_meter)");
  irradiance_detector d;
  d.id = read_output_id(entry, st, type == "cylinder_surface" ? output_kind::cylinder : output_kind::irradiance);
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
  if (entry.has("angular_cells")) read_angular_cells(entry, d);
  read_uniformity_keys(entry, d);
  read_luminance(entry, d);
  read_path_filter(entry, d, st);
  st.scn.add_detector(std::move(d));
}

}  // namespace lg
