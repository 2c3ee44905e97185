// Geometry entries in a spec: "geometry": [{"id": ..., "type": ..., "material": ..., ...}].
// A dielectric material makes the entry a closed solid filled with that medium; other materials
// act at the surface. Keys common to all types:
//   id              string    required  unique among geometry and detectors
//   type            string    required  box | cylinder | rectangle | disc | sphere | mesh
//   material        material  required  name from "materials" or an inline material object
//   role_materials  object    {}        role -> material, overriding "material" for that role
//
//   type       keys (type, default, unit)
//   box        center (vec3, required, mm); size (vec3, required, mm, > 0)
//   cylinder   base (vec3, mm); axis (vec3); radius (mm, > 0); length (mm, > 0);
//              segments (int, 64, [3, 100000]). Roles: side, base_cap, top_cap
//   rectangle  center (vec3, mm); normal (vec3); up (vec3, [0,1,0]); size ([w, h], mm)
//   disc       center (vec3, mm); normal (vec3); radius (mm, > 0); segments (int, 64)
//   sphere     center (vec3, mm); radius (mm, > 0); segments (int, 48, [8, 100000]) around,
//              half as many rings
//   mesh       file (string, relative to the spec); scale (number, 1). With a dielectric the
//              mesh must bound a solid: finite, no zero-area faces, closed, 2-manifold and free
//              of self-intersections (check_solid_mesh); errors name the file and the face.
// Generators (keys at the top of lightguide/generators/*.cpp): hollow_mirror_tube,
// prism_film_pipe, perforated_solid_guide, parabolic_reflector.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "core/shapes.h"
#include "lightguide/generators.h"
#include "lightguide/mesh_cgal.h"
#include "lightguide/mesh_io.h"
#include "lightguide/spec_build.h"

namespace lg {
namespace {

// A mesh file's vertices after "scale": within 1 km of the origin and at least 1 nm across,
// which double precision resolves (and which covers any light guide).
constexpr double max_mesh_coordinate_mm = 1e6;
constexpr double min_mesh_extent_mm = 1e-6;

std::string format_mm(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3g mm", v);
  return b;
}

// Plain shapes return a triangle_mesh (converted to a one-part generated_geometry).
using shape_factory = std::function<generated_geometry(const spec_node&)>;

vec3 read_up(const spec_node& n, const vec3& normal) {
  const vec3 up = n.direction("up", vec3::UnitY());
  if (std::abs(up.dot(normal)) > 1.0 - 1e-9) n.fail_key("up", "must not be parallel to normal");
  return up;
}

const std::vector<std::pair<std::string, shape_factory>>& shape_factories() {
  static const std::vector<std::pair<std::string, shape_factory>> table = {
      {"box",
       [](const spec_node& n) {
         const vec3 c = n.vector3("center");
         const vec3 s = n.vector3("size");
         if (!(s.minCoeff() > 0.0)) n.fail_key("size", "every extent must be > 0");
         return make_box(c, s);
       }},
      {"cylinder",
       [](const spec_node& n) {
         const vec3 base = n.vector3("base");
         const vec3 axis = n.direction("axis");
         const double r = n.number_in("radius", std::nullopt, 0.0, HUGE_VAL, true);
         const double len = n.number_in("length", std::nullopt, 0.0, HUGE_VAL, true);
         const int seg = int(n.integer_in("segments", 64, 3, 100000));
         return make_cylinder(base, axis, r, len, seg);
       }},
      {"rectangle",
       [](const spec_node& n) {
         const vec3 c = n.vector3("center");
         const vec3 normal = n.direction("normal");
         const vec3 up = read_up(n, normal);
         const auto size = n.pair_positive("size");
         return make_rectangle(c, normal, up, size[0], size[1]);
       }},
      {"disc",
       [](const spec_node& n) {
         const vec3 c = n.vector3("center");
         const vec3 normal = n.direction("normal");
         const double r = n.number_in("radius", std::nullopt, 0.0, HUGE_VAL, true);
         const int seg = int(n.integer_in("segments", 64, 3, 100000));
         return make_disc(c, normal, r, seg);
       }},
      {"sphere",
       [](const spec_node& n) {
         const vec3 c = n.vector3("center");
         const double r = n.number_in("radius", std::nullopt, 0.0, HUGE_VAL, true);
         const int seg = int(n.integer_in("segments", 48, 8, 100000));
         // seg around, seg / 2 rings, two triangles each.
         if (double(seg) * seg > max_generated_triangles)
           n.fail_key("segments", "makes " + std::to_string(int64_t(seg) * seg) +
                                      " triangles (at most 2e7): use at most 4472 segments");
         return make_sphere(c, r, seg);
       }},
      {"mesh",
       [](const spec_node& n) {
         const std::string file = n.string("file");
         const double scale = n.number_in("scale", 1.0, 0.0, HUGE_VAL, true);
         std::filesystem::path p(file);
         if (p.is_relative()) p = std::filesystem::path(n.context().base_dir) / p;
         triangle_mesh m;
         try {
           m = read_mesh_file(p.string());
           n.context().inputs.push_back(p.string());
         } catch (const mesh_io_error& e) {
           n.fail_key("file", e.what());
         }
         // Bounded so that scaled coordinates stay finite and faces keep their shape in double
         // precision (1e300 made every face "degenerate"; 1e-300 would collapse them).
         vec3 lo = vec3::Constant(HUGE_VAL), hi = vec3::Constant(-HUGE_VAL);
         for (const vec3& v : m.positions) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
         const double reach = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()) * scale;
         const double extent = (hi - lo).maxCoeff() * scale;
         const std::string blame = n.has("scale") ? "scale" : "file";
         if (!(reach <= max_mesh_coordinate_mm))
           n.fail_key(blame, "puts vertices " + format_mm(reach) + " from the origin (at most " +
                                 format_mm(max_mesh_coordinate_mm) + ")");
         if (!(extent >= min_mesh_extent_mm))
           n.fail_key(blame, "makes the mesh " + format_mm(extent) + " across (at least " +
                                 format_mm(min_mesh_extent_mm) + ")");
         for (vec3& v : m.positions) v *= scale;
         return m;
       }},
      {"hollow_mirror_tube", create_hollow_mirror_tube},
      {"prism_film_pipe", create_prism_film_pipe},
      {"perforated_solid_guide", create_perforated_solid_guide},
      {"parabolic_reflector", create_parabolic_reflector},
  };
  return table;
}

generated_geometry create_shape(const spec_node& n, const std::string& type) {
  std::string valid;
  for (const auto& [name, make] : shape_factories()) {
    if (name == type) return make(n);
    valid += (valid.empty() ? "" : ", ") + name;
  }
  n.fail_key("type", "unknown geometry type '" + type + "' (valid: " + valid + ")");
}

}  // namespace

std::string read_unique_id(const spec_node& entry, build_state& st) {
  const std::string id = entry.string("id");
  if (id.empty() || id.find_first_of("/\\ \t\n") != std::string::npos)
    entry.fail_key("id", "must be a non-empty name without spaces or slashes");
  if (!st.ids.insert(id).second) entry.fail_key("id", "duplicate id '" + id + "'");
  return id;
}

void read_geometry_entry(const spec_node& entry, build_state& st) {
  entry.require_object();
  const std::string id = read_unique_id(entry, st);
  const std::string type = entry.string("type");
  generated_geometry shape = create_shape(entry, type);
  if (!shape.plain) return add_generated_geometry(entry, id, type, std::move(shape), st);
  scene_object obj;
  obj.id = id;
  obj.mesh = std::move(shape.parts.front().mesh);
  const int mat = read_material_ref(entry, "material", st, id + "/material");
  obj.role_material.assign(obj.mesh.roles.size(), mat);
  if (entry.has("role_materials")) {
    const spec_node roles = entry.child("role_materials");
    roles.require_object();
    for (const std::string& role : roles.member_names()) {
      size_t r = 0;
      while (r < obj.mesh.roles.size() && obj.mesh.roles[r] != role) ++r;
      if (r == obj.mesh.roles.size()) {
        std::string valid;
        for (const auto& n : obj.mesh.roles) valid += (valid.empty() ? "" : ", ") + n;
        roles.fail_key(role, "no surface role '" + role + "' on a " + type + " (roles: " + valid + ")");
      }
      obj.role_material[r] = read_material_ref(roles, role, st, id + "/" + role);
    }
  }
  // The solid's medium: the entry's material when it is a dielectric.
  const auto& mats = st.scn.materials();
  if (mats[mat]->is_dielectric()) {
    obj.medium = mat;
  } else {
    for (size_t r = 0; r < obj.role_material.size(); ++r)
      if (mats[obj.role_material[r]]->is_dielectric())
        entry.fail_key("role_materials", "a dielectric role needs the entry's own material to be "
                                         "the dielectric that fills the solid");
  }
  if (obj.medium >= 0 && (type == "rectangle" || type == "disc"))
    entry.fail_key("material", "a dielectric fills a closed solid; a " + type + " is an open surface");
  // A mesh file filling a solid: the full check (self-intersections too) names the face.
  if (obj.medium >= 0 && type == "mesh")
    if (auto err = check_solid_mesh(obj.mesh))
      entry.fail_key("file", entry.value()["file"].get<std::string>() + ": " + *err);
  try {
    st.scn.add_object(std::move(obj));
  } catch (const std::invalid_argument& e) {
    std::string msg = e.what();
    if (type == "mesh") msg = "mesh '" + entry.value().value("file", std::string()) + "': " + msg;
    entry.fail(msg);
  }
}

}  // namespace lg
