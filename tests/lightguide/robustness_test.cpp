// Bad input is a clean error naming the file, the JSON pointer and (for meshes) the face:
// meshes used as solids that are open, non-manifold, self-intersecting or degenerate, and spec
// values that are not finite, absurd or would allocate far too much.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "lightguide/design.h"
#include "lightguide/mesh_cgal.h"

namespace lg {
namespace {

namespace fs = std::filesystem;

const char* base_spec = R"({
  "name": "t",
  "materials": {"pmma": {"type": "dielectric", "ior": 1.49},
                "silver": {"type": "mirror", "reflectance": 0.95}},
  "geometry": [{"id": "part", "type": "mesh", "material": "pmma", "file": "part.obj"}],
  "sources": [{"type": "point", "flux_lm": 10, "position": [0, 0, -5]}],
  "detectors": [{"id": "exit", "type": "irradiance_plane", "center": [0, 0, 101],
                 "normal": [0, 0, -1], "size": [20, 20], "cells": [4, 4]}],
  "solver": {"method": "forward", "photons": 1000}
})";

fs::path scratch_dir() {
  const fs::path dir = fs::temp_directory_path() / "lightguide_robustness_test";
  fs::create_directories(dir);
  return dir;
}

// Loads the spec (with its mesh entry pointing at the file) and returns the error ("" if none).
std::string error_of(const json& j) {
  try {
    load_design_from_text(j.dump(), "spec.json", scratch_dir().string());
  } catch (const spec_error& e) {
    return e.what();
  }
  return "";
}

// The error of loading `obj` as the solid of the base spec.
std::string solid_error(const std::string& name, const std::string& obj) {
  std::ofstream(scratch_dir() / name) << obj;
  json j = json::parse(base_spec);
  j["geometry"][0]["file"] = name;
  return error_of(j);
}

// A closed tetrahedron (outward), its vertices shifted by (dx, dy, dz), OBJ indices from `base`.
std::string tet(double dx, double dy, double dz, int base = 1) {
  std::string s;
  const double p[4][3] = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
  for (const auto& v : p)
    s += "v " + std::to_string(v[0] + dx) + " " + std::to_string(v[1] + dy) + " " +
         std::to_string(v[2] + dz) + "\n";
  const int f[4][3] = {{1, 3, 2}, {1, 2, 4}, {2, 3, 4}, {3, 1, 4}};
  for (const auto& t : f)
    s += "f " + std::to_string(t[0] + base - 1) + " " + std::to_string(t[1] + base - 1) + " " +
         std::to_string(t[2] + base - 1) + "\n";
  return s;
}

TEST(bad_mesh_solid, closed_tetrahedron_is_accepted) {
  EXPECT_EQ(solid_error("good.obj", tet(0, 0, 0)), "");
}

TEST(bad_mesh_solid, open_mesh_names_file_and_face) {
  const std::string e = solid_error("open.obj",
                                    "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\n"
                                    "f 1 3 2\nf 1 2 4\nf 2 3 4\n");
  EXPECT_NE(e.find("spec.json: /geometry/0/file: open.obj: face "), std::string::npos) << e;
  EXPECT_NE(e.find("boundary edge"), std::string::npos) << e;
}

TEST(bad_mesh_solid, non_manifold_edge_names_the_faces) {
  // Two tetrahedra sharing the edge (0,0,0)-(0,0,10): four faces meet there.
  // The second is the first turned 180 degrees about z (vertices 1, 5, 6, 4), also outward.
  const std::string two =
      tet(0, 0, 0) + "v -10 0 0\nv 0 -10 0\nf 1 6 5\nf 1 5 4\nf 5 6 4\nf 6 1 4\n";
  const std::string e = solid_error("edge.obj", two);
  EXPECT_NE(e.find("/geometry/0/file: edge.obj: face "), std::string::npos) << e;
  EXPECT_NE(e.find("non-manifold"), std::string::npos) << e;
}

TEST(bad_mesh_solid, non_manifold_vertex_names_the_face) {
  // Two closed tetrahedra touching at the single vertex (10, 0, 0): edge-manifold, pinched.
  const std::string e = solid_error("pinch.obj", tet(0, 0, 0) + tet(10, 0, 0, 5));
  EXPECT_NE(e.find("/geometry/0/file: pinch.obj: face "), std::string::npos) << e;
  EXPECT_NE(e.find("non-manifold vertex"), std::string::npos) << e;
}

TEST(bad_mesh_solid, self_intersection_names_both_faces) {
  // Two closed tetrahedra that interpenetrate, in one file.
  const std::string e = solid_error("overlap.obj", tet(0, 0, 0) + tet(2, 2, 2, 5));
  EXPECT_NE(e.find("/geometry/0/file: overlap.obj: face "), std::string::npos) << e;
  EXPECT_NE(e.find(": self-intersects face "), std::string::npos) << e;
  // Faces 0-3 are the first tetrahedron's, 4-7 the second's: the pair is one of each.
  size_t a = 0, b = 0;
  ASSERT_EQ(std::sscanf(e.c_str() + e.find("overlap.obj: face "),
                        "overlap.obj: face %zu: "
                        "self-intersects face %zu",
                        &a, &b),
            2)
      << e;
  EXPECT_LT(a, 4u) << e;
  EXPECT_GE(b, 4u) << e;
  EXPECT_LT(b, 8u) << e;
}

TEST(bad_mesh_solid, zero_area_face_names_the_face) {
  // The tetrahedron with edge A-B split at its midpoint M on one side only, closed by the
  // collinear (zero-area) face A, B, M.
  const std::string mesh =
      "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nv 5 0 0\n"
      "f 1 3 5\nf 3 2 5\nf 1 2 4\nf 2 3 4\nf 3 1 4\nf 1 5 2\n";
  const std::string e = solid_error("sliver.obj", mesh);
  EXPECT_NE(e.find("/geometry/0/file: sliver.obj: face "), std::string::npos) << e;
  EXPECT_NE(e.find("degenerate"), std::string::npos) << e;
}

TEST(bad_mesh_solid, nan_coordinate_names_the_vertex) {
  // Binary STL: a tetrahedron with one coordinate NaN (OBJ text cannot carry NaN).
  std::string stl(80, ' ');
  const uint32_t n = 4;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  const float p[4][3] = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, std::nanf("")}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  for (const auto& t : f) {
    const float normal[3] = {0, 0, 0};
    stl.append(reinterpret_cast<const char*>(normal), sizeof normal);
    for (int k : t) stl.append(reinterpret_cast<const char*>(p[k]), sizeof p[k]);
    stl.append(2, '\0');
  }
  std::ofstream(scratch_dir() / "nan.stl", std::ios::binary) << stl;
  json j = json::parse(base_spec);
  j["geometry"][0]["file"] = "nan.stl";
  const std::string e = error_of(j);
  EXPECT_NE(e.find("/geometry/0/file: "), std::string::npos) << e;
  EXPECT_NE(e.find("nan.stl: vertex "), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
}

TEST(bad_mesh_solid, open_mesh_is_fine_as_a_mirror_surface) {
  std::ofstream(scratch_dir() / "sheet.obj") << "v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\n";
  json j = json::parse(base_spec);
  j["geometry"][0]["file"] = "sheet.obj";
  j["geometry"][0]["material"] = "silver";
  EXPECT_EQ(error_of(j), "");
}

TEST(bad_mesh_solid, check_solid_mesh_without_a_spec) {
  triangle_mesh m;
  for (const vec3& p : {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)})
    m.add_vertex(p);
  m.add_triangle(0, 2, 1);
  m.add_triangle(0, 1, 3);
  m.add_triangle(1, 2, 3);
  m.add_triangle(2, 0, 3);
  EXPECT_EQ(check_solid_mesh(m), std::nullopt);
  m.positions[3].z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_solid_mesh(m).value_or(""), "vertex 3: not finite");
}

// ---- Spec values -------------------------------------------------------------------------------

const char* value_spec = R"({
  "name": "t",
  "materials": {"pmma": {"type": "dielectric", "ior": 1.49}},
  "geometry": [{"id": "rod", "type": "box", "material": "pmma", "center": [0,0,50], "size": [10,10,100]}],
  "sources": [{"type": "point", "flux_lm": 10, "position": [0,0,-5]}],
  "detectors": [{"id": "exit", "type": "irradiance_plane", "center": [0,0,101],
                 "normal": [0,0,-1], "size": [20,20], "cells": [4,4]}],
  "solver": {"method": "forward", "photons": 1000}
})";

// The error of the spec text with `from` replaced by `to` (text, so that 1e400 stays literal).
std::string text_error(const std::string& from, const std::string& to) {
  std::string text = value_spec;
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return "";
  text.replace(at, from.size(), to);
  try {
    load_design_from_text(text, "spec.json", ".");
  } catch (const spec_error& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_ERROR_STARTS(error, prefix) \
  EXPECT_EQ((error).substr(0, std::strlen(prefix)), prefix) << (error)

TEST(spec_values, valid_base_loads) {
  EXPECT_EQ(text_error("\"t\"", "\"t\""), "");
}

TEST(spec_values, overflowing_numbers_are_not_finite) {
  // JSON has no NaN or Inf literal; nlohmann refuses numbers beyond the double range (1e400)
  // while parsing, with an out_of_range error that carries no position: the loader finds the
  // number in the text and reports it like a syntax error (line:column, the line, a caret).
  const std::string e = text_error("\"ior\": 1.49", "\"ior\": 1e400");
  EXPECT_ERROR_STARTS(e, "spec.json:3:55: number out of range: 1e400");
  EXPECT_NE(e.find("\n  "), std::string::npos) << e;
  EXPECT_NE(e.find("^"), std::string::npos) << e;
  EXPECT_ERROR_STARTS(text_error("[0,0,-5]", "[0,-1e400,-5]"),
                      "spec.json:5:63: number out of range: -1e400");
  EXPECT_ERROR_STARTS(text_error("\"photons\": 1000", "\"photons\": 1E+999"),
                      "spec.json:8:46: number out of range: 1E+999");
  // Integers beyond 64 bits parse as doubles and are range-checked as such.
  EXPECT_ERROR_STARTS(
      text_error("\"photons\": 1000", "\"photons\": 123456789012345678901234567890"),
      "spec.json: /solver/photons: must be in [1, 1000000000000], got 1.2345678901234568e+29");
}

TEST(spec_values, absurd_values_name_the_pointer) {
  EXPECT_ERROR_STARTS(text_error("\"size\": [10,10,100]", "\"size\": [10,-10,100]"),
                      "spec.json: /geometry/0/size: every extent must be > 0");
  EXPECT_ERROR_STARTS(text_error("\"cells\": [4,4]", "\"cells\": [0,4]"),
                      "spec.json: /detectors/0/cells/0: must be in [1, 4096], got 0");
  EXPECT_ERROR_STARTS(text_error("\"size\": [20,20]", "\"size\": [0,20]"),
                      "spec.json: /detectors/0/size/0: must be in [1e-06, 10000000], got 0");
  EXPECT_ERROR_STARTS(text_error("\"ior\": 1.49", "\"ior\": 0.5"),
                      "spec.json: /materials/pmma/ior: must be in [1, 5], got 0.5");
  EXPECT_ERROR_STARTS(text_error("\"photons\": 1000", "\"photons\": 0"),
                      "spec.json: /solver/photons: must be in [1, 1000000000000], got 0");
  EXPECT_ERROR_STARTS(text_error("\"photons\": 1000", "\"photons\": 1e30"),
                      "spec.json: /solver/photons: must be in [1, 1000000000000], got 1e+30");
  EXPECT_ERROR_STARTS(text_error("\"photons\": 1000", "\"photons\": 100000000000000000000"),
                      "spec.json: /solver/photons: must be in [1, 1000000000000], got 1e+20");
  EXPECT_ERROR_STARTS(text_error("\"flux_lm\": 10", "\"flux_lm\": -10"),
                      "spec.json: /sources/0/flux_lm: must be in [1e-12, 1e+12], got -10");
}

TEST(spec_values, sweep_grid_size_is_checked_before_it_overflows) {
  // 4096^6 = 2^72 variants wrapped to 0 in a size_t product: no variants and no error.
  json j = json::parse(value_spec);
  for (int i = 0; i < 6; ++i)
    j["sweep"].push_back(
        {{"pointer", "/materials/pmma/ior"}, {"from", 1.1}, {"to", 1.5}, {"steps", 4096}});
  std::string e;
  try {
    load_design_from_text(j.dump(), "spec.json", ".");
  } catch (const spec_error& err) {
    e = err.what();
  }
  EXPECT_EQ(e, "spec.json: /sweep: makes more than 10000 variants");
}

TEST(spec_values, detector_memory_is_capped) {
  // 4096 x 4096 cells x 16 batches of 8-byte counters: 2 GiB per thread, 10 GiB with the
  // merged copies on a single thread: beyond the budget for all threads together.
  EXPECT_ERROR_STARTS(text_error("\"cells\": [4,4]", "\"cells\": [4096,4096]"),
                      "spec.json: /detectors/0/cells: 16777216 detector cells x 16 batches need "
                      "2 GiB of counters per thread and 10 GiB on one thread with the merged copies, "
                      "beyond lightguide's memory budget of 4 GiB (all threads together)");
  // With 4 batches it fits.
  EXPECT_EQ(text_error("\"photons\": 1000", "\"photons\": 1000, \"batches\": 4"), "");
  // Big cameras with the small detector: the first camera already exceeds 4096 x 4096 in all.
  std::string many;
  for (int i = 0; i < 2; ++i)
    many += R"(, {"id": "c)" + std::to_string(i) + R"(", "type": "luminance_camera",
               "position": [0,0,-50], "look_at": [0,0,0], "pixels": [4096, 4096]})";
  std::string text = value_spec;
  text.replace(text.find("\"cells\": [4,4]}"), 15, "\"cells\": [4,4]}" + many);
  const std::string forward = "\"method\": \"forward\", \"photons\": 1000";
  text.replace(text.find(forward), forward.size(), "\"method\": \"path\"");
  try {
    load_design_from_text(text, "spec.json", ".");
    ADD_FAILURE() << "4096 x 4096 cameras accepted next to a detector";
  } catch (const spec_error& e) {
    EXPECT_ERROR_STARTS(std::string(e.what()),
                        "spec.json: /detectors/1/pixels: the detectors and "
                        "cameras hold 16777232 cells and pixels");
  }
}

TEST(spec_values, huge_generated_meshes_are_refused_before_building) {
  // Each would allocate tens of gigabytes or more (the test finishing quickly shows none is built).
  const std::pair<const char*, const char*> cases[] = {
      {R"("type": "sphere", "material": "pmma", "center": [0,0,0], "radius": 5, "segments": 100000)",
       "spec.json: /geometry/0/segments: makes 10000000000 triangles"},
      {R"("type": "parabolic_reflector", "material": "pmma", "focal_length": 5,
          "aperture_radius": 40, "segments": 100000, "rings": 100000)",
       "spec.json: /geometry/0/rings: would make about 2e+10 triangles"},
      {R"("type": "hollow_mirror_tube", "material": "pmma", "radius": 10, "bend_step_deg": 1e-300,
          "path": [{"bend": {"radius": 50, "angle_deg": 90}}])",
       "spec.json: /geometry/0/bend_step_deg: would make about 4.61e+304 triangles"},
      {R"("type": "prism_film_pipe", "material": "pmma", "radius": 10, "length": 100,
          "pitch": 1e-300)",
       "spec.json: /geometry/0/pitch: would make about 6e+09 triangles"},
  };
  for (const auto& [entry, prefix] : cases) {
    std::string text = value_spec;
    const std::string box =
        R"("type": "box", "material": "pmma", "center": [0,0,50], "size": [10,10,100])";
    text.replace(text.find(box), box.size(), entry);
    std::string e;
    try {
      load_design_from_text(text, "spec.json", ".");
    } catch (const spec_error& err) {
      e = err.what();
    }
    EXPECT_ERROR_STARTS(e, prefix);
  }
}

}  // namespace
}  // namespace lg
