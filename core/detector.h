// Irradiance detectors: a surface divided into nx x ny cells that counts the photons arriving
// at its front side. Absorbing detectors stop photons (and absorb those arriving from the
// back); virtual ones count and let every photon pass.
//
// Shapes and their local frame (cells are reported in local coordinates x, y, in mm):
//   plane     a width x height rectangle; front = the side `normal` points to; x along
//             up x normal, y along up, origin at `center`.
//   cylinder  the lateral surface of a cylinder of `radius` and length `width` around the
//             axis `normal` through `center` (the axis midpoint); front = the inside, so it
//             counts light leaving the region it encloses (a guide's emission). x along the
//             axis; y = arc length radius * phi, phi in [-180, 180) deg measured from `up`
//             (projected normal to the axis) towards axis x up; height = 2 pi radius.
//             Tessellated into facets() flat facets whose edges lie on cell boundaries; cell
//             areas are those of the facets (within 1.004e-4 of the smooth cylinder's).
//
// Angular cells (optional, n_theta x n_phi): every photon a detector counts is binned by the
// direction it arrives from, w = -(travel direction), in the local frame at the hit: theta
// from the front normal, [0, 90] deg in n_theta equal-angle bins (equal-angle rather than
// equal-solid-angle, so the bins read as angles; their solid angles are exact per bin); phi
// around it, [0, 360) in n_phi bins [j dphi, (j + 1) dphi), from local x towards local y.
// Plane: normal, x = right_axis, y = up_axis. Cylinder: the smooth inward normal at the hit,
// x along the axis, y along increasing azimuth (the cells' x and y); a facet's normal differs
// from the smooth one by at most pi / facets(), so a grazing photon is put in the last
// theta bin. Cells are indexed i_theta * n_phi + i_phi.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/face_attachments.h"
#include "core/math.h"
#include "core/mesh.h"

namespace lg {

enum class detector_shape { plane, cylinder };
struct receiver_pieces;  // core/receiver_layout.h
struct path_filter;      // core/path_filter.h

struct irradiance_detector {
  std::string id;
  detector_shape shape = detector_shape::plane;
  vec3 center = vec3::Zero();
  vec3 normal = vec3::UnitZ();  // plane: front normal; cylinder: axis
  vec3 up = vec3::UnitY();
  double width = 1.0, height = 1.0;  // mm; cylinder: length, circumference
  double radius = 0.0;               // mm, cylinder only
  int nx = 1, ny = 1;                // cylinder: axial x azimuthal cells
  bool absorbing = true;
  int n_theta = 0, n_phi = 0;        // angular cells; 0: none

  // Surface receivers (spec type surface_receiver, core/face_attachments.h): no surface of
  // their own, they count at faces of objects; the frame above (a plane or a cylinder) only
  // lays the cells out over those faces, and a cell's area is the area of the faces in it.
  bool receiver = false;
  attach_kind measure = attach_kind::incident;  // incident, exiting or absorbed
  int8_t side = 0;  // of the faces' winding normals: +1, -1, 0 both (core/face_attachments.h)
  bool solid_faces = false;  // the faces bound solids (sides outside / inside, else front / back)
  std::vector<std::pair<int, int>> faces;  // (object, role) pairs it counts at
  std::vector<std::string> face_names;     // the same as "object/role"
  std::vector<double> face_area_mm2;       // per cell: the faces' area inside it
  std::shared_ptr<const receiver_pieces> pieces;  // the faces' parts in each cell

  // Luminance cells (spec "luminance"): the photons a cell counts that arrive from within
  // lum_half_angle_deg of the viewing direction are also counted apart. The direction is
  // lum_direction (model space: where a viewer at the detector looks, so the light travels
  // against it), or with lum_normal the normal each photon is counted against (a plane's front
  // normal, a cylinder's inward one, a receiver's on the side the light comes from). A cell's
  // luminance is their flux over its etendue for that cone: the integral over its area of the
  // cone's projected solid angle (core/cone_etendue.h), exact for flat facets.
  bool luminance = false, lum_normal = false;
  vec3 lum_direction = vec3::UnitZ();
  double lum_half_angle_deg = 0.0;
  std::vector<double> lum_etendue_mm2_sr;  // per cell
  bool uniformity_of_luminance = false;     // the uniformity metrics are the luminance cells'
  // Counts only the photons whose paths pass this filter (spec path_filter; forward only).
  std::shared_ptr<const path_filter> filter;
  // Fills lum_etendue_mm2_sr for the cells' area and normals (after the frame and cells).
  void compute_luminance_etendue();
  int luminance_cell_count() const { return luminance ? cell_count() : 0; }

  bool angular() const { return n_theta > 0 && n_phi > 0; }
  int angular_cell_count() const { return angular() ? n_theta * n_phi : 0; }
  double theta_step_deg() const { return 90.0 / n_theta; }
  double phi_step_deg() const { return 360.0 / n_phi; }
  double theta_deg(int i) const { return (i + 0.5) * theta_step_deg(); }  // bin centre
  double phi_deg(int j) const { return (j + 0.5) * phi_step_deg(); }      // bin centre
  // Of any bin in theta row i: the solid angle dphi (cos t0 - cos t1) and the projected one
  // dphi (sin^2 t1 - sin^2 t0) / 2 (sr), which turns flux per area into luminance exactly.
  double angular_solid_angle_sr(int i) const;
  double angular_projected_sr(int i) const;

  // Plane: x along "right" (up x normal), y along up. Cylinder: the azimuth-zero direction
  // (up) and the quarter-turn direction (axis x up).
  vec3 right_axis() const { return frame(normal.normalized(), up).s; }
  vec3 up_axis() const { return frame(normal.normalized(), up).t; }
  vec3 side_axis() const { return normal.normalized().cross(up_axis()); }
  int facets() const;  // cylinder tessellation: a multiple of ny, at least 128
  // A plane's or cylinder's cells all have one area; a receiver's are the faces' area in each.
  double cell_area_mm2(int cell) const;
  double area_mm2() const;
  // Illuminance (lux) of one lumen spread over cell `cell`; 0 for a receiver's cell that holds
  // no face (no area, no light).
  double lux_per_lm(int cell) const {
    const double a = cell_area_mm2(cell);
    return a > 0.0 ? 1e6 / a : 0.0;
  }
  int cell_count() const { return nx * ny; }
  // Cell centre in the detector's own frame (mm).
  double cell_x(int ix) const { return -0.5 * width + (ix + 0.5) * width / nx; }
  double cell_y(int iy) const { return -0.5 * height + (iy + 0.5) * height / ny; }
  // The point of the (tessellated) surface at local (x, y), and its unit normal on the front.
  vec3 surface_point(double x, double y) const;
  vec3 front_normal(double x, double y) const;
  // The surface as triangles with normals on the front side (a receiver: its faces' parts).
  triangle_mesh mesh() const;
  std::string to_string() const;

 private:
  double facet_mid_azimuth(double y) const;  // cylinder: centre azimuth of the facet at arc y
};

// A surface receiver's measure and side as the spec names them ("incident", "outside", ...).
const char* receiver_measure_name(const irradiance_detector& d);
std::string receiver_side_name(const irradiance_detector& d);

// A detector's frame resolved once, so the photon loop finds a hit's cell without building
// frames or calling virtual functions.
struct detector_locator {
  vec3 center, axis, right, up, side;
  double half_w, half_h, inv_cell_w, inv_cell_h, cells_per_radian;
  double radius;
  int nx, ny;
  bool cylinder, absorbing;

  explicit detector_locator(const irradiance_detector& d);
  // The detector's 2-D coordinates of p (core/coincident_mask.h): a plane's frame x, y; a
  // cylinder's distance along the axis from the middle and radius x azimuth.
  Eigen::Vector2d local(const vec3& p) const;
  // Whether p lies within the detector's extent (a plane's rectangle, a cylinder's length).
  bool covers(const vec3& p) const;
  // The unit normal on the front side at p (a cylinder's smooth inward normal).
  vec3 front_normal(const vec3& p) const;
  int n_theta, n_phi;
  double theta_bins_per_rad, phi_bins_per_rad;
  bool luminance, lum_normal;
  vec3 lum_direction;
  double lum_cos;  // cos of the luminance cone's half-angle
  // Whether a photon arriving from w (against its travel), counted against normal n, lies in
  // the luminance cone.
  bool in_luminance_cone(const vec3& w, const vec3& n) const {
    return (lum_normal ? w.dot(n) : w.dot(lum_direction)) >= lum_cos;
  }
  // Row-major cell index (row 0 at the -y edge) of a point on the detector.
  int cell(const vec3& p) const;
  // Angular cell (i_theta * n_phi + i_phi) of a photon travelling along unit d that hits p
  // from the front; only for a detector with angular cells.
  int angular_cell(const vec3& p, const vec3& d) const;
};

}  // namespace lg
