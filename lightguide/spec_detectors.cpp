// Detectors in a spec: "detectors": [{"type": "irradiance_plane", ...}].
//   irradiance_plane: id (string); center (vec3, mm); normal (vec3, front side); up (vec3,
//     [0,1,0], the detector's local +y); size ([w, h], mm); cells ([nx, ny], [1, 4096] each);
//     absorbing (bool, true): true stops photons; false is a virtual plane that counts and
//     lets them pass. Counts photons arriving at its front side. Cells are reported in the
//     detector's own frame: x along up x normal, y along up, origin at the centre.
//   luminance_camera: id (string); position (vec3, mm); look_at (vec3, mm); up (vec3,
//     [0,1,0]); fov_deg (deg, 40, (0, 170)): full vertical field of view; pixels ([w, h],
//     [1, 4096] each). A pinhole camera estimating luminance (cd/m^2) per pixel; needs the
//     sppm or path solver.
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
  st.scn.add_camera(std::move(c));
}

}  // namespace

void read_detector_entry(const spec_node& entry, build_state& st) {
  entry.require_object();
  const std::string type = entry.string("type");
  if (type == "luminance_camera") return read_camera(entry, st);
  if (type != "irradiance_plane")
    entry.fail_key("type", "unknown detector type '" + type +
                               "' (valid: irradiance_plane, luminance_camera)");
  irradiance_plane d;
  d.id = read_unique_id(entry, st);
  d.center = entry.vector3("center");
  d.normal = entry.direction("normal");
  d.up = entry.direction("up", vec3::UnitY());
  if (std::abs(d.up.dot(d.normal)) > 1.0 - 1e-9) entry.fail_key("up", "must not be parallel to normal");
  const auto size = entry.pair_positive("size");
  d.width = size[0];
  d.height = size[1];
  const auto cells = entry.int_pair_in("cells", 1, 4096);
  d.nx = int(cells[0]);
  d.ny = int(cells[1]);
  d.absorbing = entry.boolean("absorbing", true);
  st.scn.add_detector(std::move(d));
}

}  // namespace lg
