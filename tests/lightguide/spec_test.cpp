// Spec loading: every error names the file and the JSON pointer, valid specs build the scene.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <cmath>

#include "lightguide/design.h"

namespace lg {
namespace {

const char* valid_spec = R"({
  "name": "t",
  "materials": {"silver": {"type": "mirror", "reflectance": 0.95},
                "pmma": {"type": "dielectric", "ior": 1.49}},
  "geometry": [
    {"id": "rod", "type": "box", "material": "pmma", "center": [0,0,50], "size": [10,10,100]},
    {"id": "wall", "type": "rectangle", "material": "silver", "center": [0,20,50],
     "normal": [0,-1,0], "up": [0,0,1], "size": [10, 100]}
  ],
  "sources": [{"type": "point", "flux_lm": 10, "position": [0,0,-5]}],
  "detectors": [{"id": "exit", "type": "irradiance_plane", "center": [0,0,101],
                 "normal": [0,0,-1], "size": [20,20], "cells": [4,4]}],
  "solver": {"photons": 1000, "seed": 3}
})";

json parsed_valid() { return json::parse(valid_spec); }

// Loads a modified copy of the valid spec and returns the error message ("" if none).
std::string error_of(const json& j) {
  try {
    load_design_from_text(j.dump(2), "spec.json", ".");
  } catch (const spec_error& e) {
    return e.what();
  }
  return "";
}

TEST(spec, valid_spec_builds_scene_and_resolves_defaults) {
  const design d = load_design_from_text(valid_spec, "spec.json", ".");
  EXPECT_EQ(d.name, "t");
  EXPECT_EQ(d.scn->objects().size(), 2u);
  EXPECT_EQ(d.scn->media().size(), 1u);
  EXPECT_EQ(d.scn->detectors().size(), 1u);
  // auto (the default) spreads the photons over 32 passes, rounding up.
  EXPECT_EQ(d.solver.passes, 32);
  EXPECT_EQ(d.solver.photons_per_pass, 32u);
  EXPECT_EQ(d.solver.photons, 1024u);
  EXPECT_EQ(d.solver.seed, 3u);
  EXPECT_EQ(d.solver.max_bounces, 10000);
  // Defaults appear in the resolved spec.
  EXPECT_EQ(d.resolved["/solver/max_bounces"_json_pointer], 10000);
  EXPECT_EQ(d.resolved["/detectors/0/absorbing"_json_pointer], true);
  EXPECT_DOUBLE_EQ(d.resolved["/materials/silver/diffuse_fraction"_json_pointer].get<double>(), 0.0);
}

TEST(spec, out_of_range_value_names_file_and_pointer) {
  json j = parsed_valid();
  j["materials"]["silver"]["reflectance"] = 1.2;
  EXPECT_EQ(error_of(j), "spec.json: /materials/silver/reflectance: must be in [0, 1], got 1.2");
}

TEST(spec, unknown_key_is_an_error_listing_valid_keys) {
  json j = parsed_valid();
  j["materials"]["silver"]["reflectivty"] = 0.9;
  const std::string e = error_of(j);
  EXPECT_NE(e.find("spec.json: /materials/silver/reflectivty: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("reflectance"), std::string::npos) << e;

  j = parsed_valid();
  j["solver"]["photonz"] = 5;
  EXPECT_NE(error_of(j).find("/solver/photonz: unknown key"), std::string::npos);
  j = parsed_valid();
  j["extra"] = 1;
  EXPECT_NE(error_of(j).find("spec.json: /extra: unknown key"), std::string::npos);
}

TEST(spec, wrong_types_are_errors) {
  json j = parsed_valid();
  j["geometry"][0]["size"] = "big";
  EXPECT_NE(error_of(j).find("/geometry/0/size: must be an array of 3 numbers"), std::string::npos);
  j = parsed_valid();
  j["geometry"][0]["center"][1] = "x";
  EXPECT_NE(error_of(j).find("/geometry/0/center/1: must be a number"), std::string::npos);
  j = parsed_valid();
  j["solver"]["photons"] = 10.5;
  EXPECT_NE(error_of(j).find("/solver/photons: must be an integer"), std::string::npos);
  j = parsed_valid();
  j["detectors"][0]["absorbing"] = 1;
  EXPECT_NE(error_of(j).find("/detectors/0/absorbing: must be true or false"), std::string::npos);
}

TEST(spec, unknown_type_lists_valid_names) {
  json j = parsed_valid();
  j["materials"]["silver"]["type"] = "chrome";
  const std::string e = error_of(j);
  EXPECT_NE(e.find("/materials/silver/type: unknown material type 'chrome'"), std::string::npos) << e;
  EXPECT_NE(e.find("mirror, dielectric, absorber, lambertian"), std::string::npos) << e;
  j = parsed_valid();
  j["geometry"][0]["type"] = "torus";
  const std::string g = error_of(j);
  for (const char* type : {"valid: box", "cylinder", "rectangle", "disc", "sphere", "mesh"})
    EXPECT_NE(g.find(type), std::string::npos) << g;
  j = parsed_valid();
  j["sources"][0]["type"] = "laser";
  EXPECT_NE(error_of(j).find("/sources/0/type: unknown source type 'laser'"), std::string::npos);
}

TEST(spec, references_and_ids_are_checked) {
  json j = parsed_valid();
  j["geometry"][1]["material"] = "gold";
  EXPECT_NE(error_of(j).find("/geometry/1/material: no material named 'gold'"), std::string::npos);
  j = parsed_valid();
  j["detectors"][0]["id"] = "rod";
  EXPECT_NE(error_of(j).find("/detectors/0/id: duplicate id 'rod'"), std::string::npos);
  j = parsed_valid();
  j["geometry"][1]["material"] = "pmma";
  EXPECT_NE(error_of(j).find("/geometry/1/material: a dielectric fills a closed solid"),
            std::string::npos);
}

TEST(spec, inline_material_and_role_materials) {
  json j = parsed_valid();
  j["geometry"][1]["material"] = {{"type", "lambertian"}, {"reflectance", 0.8}};
  j["geometry"].push_back({{"id", "can"}, {"type", "cylinder"}, {"material", "silver"},
                           {"base", {0, 0, 200}}, {"axis", {0, 0, 1}}, {"radius", 5},
                           {"length", 10}, {"role_materials", {{"top_cap", {{"type", "absorber"}}}}}});
  EXPECT_EQ(error_of(j), "");
  j["geometry"][2]["role_materials"] = {{"lid", "silver"}};
  EXPECT_NE(error_of(j).find("/geometry/2/role_materials/lid: no surface role 'lid'"),
            std::string::npos);
}

TEST(spec, geometry_and_detector_checks) {
  json j = parsed_valid();
  j["geometry"][0]["size"] = {10, 0, 100};
  EXPECT_NE(error_of(j).find("/geometry/0/size: every extent must be > 0"), std::string::npos);
  j = parsed_valid();
  j["detectors"][0]["normal"] = {0, 0, 0};
  EXPECT_NE(error_of(j).find("/detectors/0/normal: must be a non-zero direction"), std::string::npos);
  j = parsed_valid();
  j["detectors"][0]["up"] = {0, 0, 2};
  EXPECT_NE(error_of(j).find("/detectors/0/up: must not be parallel to normal"), std::string::npos);
  j = parsed_valid();
  j["detectors"][0]["cells"] = {0, 4};
  EXPECT_NE(error_of(j).find("/detectors/0/cells/0: must be in [1, 4096], got 0"), std::string::npos);
  j = parsed_valid();
  j["sources"] = json::array();
  EXPECT_NE(error_of(j).find("/sources: must not be empty"), std::string::npos);
  j = parsed_valid();
  j["sources"][0]["flux_lm"] = 0;
  EXPECT_NE(error_of(j).find("/sources/0/flux_lm: must be in [1e-12, 1e+12], got 0"), std::string::npos);
  j = parsed_valid();
  j.erase("name");
  EXPECT_NE(error_of(j).find("spec.json: /name: is required"), std::string::npos);
}

TEST(spec, malformed_json_reports_line_column_and_caret) {
  const std::string text = "{\n  \"name\": \"x\",\n  \"sources\": [1,,]\n}\n";
  try {
    load_design_from_text(text, "bad.json", ".");
    FAIL() << "no error";
  } catch (const spec_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.json:3:"), std::string::npos) << m;
    EXPECT_NE(m.find("malformed JSON"), std::string::npos) << m;
    EXPECT_NE(m.find("\"sources\": [1,,]"), std::string::npos) << m;
    EXPECT_NE(m.find('^'), std::string::npos) << m;
  }
}

TEST(spec, mesh_files_are_read_and_checked) {
  const auto dir = std::filesystem::temp_directory_path() / "lightguide_spec_test";
  std::filesystem::create_directories(dir);
  {  // A closed tetrahedron and an open one (a face removed).
    std::ofstream(dir / "tet.obj") << "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\n"
                                      "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
    std::ofstream(dir / "open.obj") << "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\n"
                                       "f 1 3 2\nf 1 2 4\nf 2 3 4\n";
  }
  json j = parsed_valid();
  j["geometry"][0] = {{"id", "tet"}, {"type", "mesh"}, {"material", "pmma"}, {"file", "tet.obj"}};
  EXPECT_NO_THROW(load_design_from_text(j.dump(), "spec.json", dir.string()));
  j["geometry"][0]["file"] = "open.obj";
  try {
    load_design_from_text(j.dump(), "spec.json", dir.string());
    FAIL() << "open mesh accepted as a solid";
  } catch (const spec_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/geometry/0"), std::string::npos) << m;
    EXPECT_NE(m.find("open.obj"), std::string::npos) << m;
    EXPECT_NE(m.find("face"), std::string::npos) << m;
  }
  j["geometry"][0]["file"] = "missing.stl";
  EXPECT_NE(error_of(j).find("/geometry/0/file:"), std::string::npos);
}

}  // namespace
}  // namespace lg

// Physics through the spec loader: two index-matched PMMA blocks that touch act as one slab, so
// a normal beam sees two interfaces, not four: T = (1-R)/(1+R) with R = ((n-1)/(n+1))^2.
#include "core/photon_tracer.h"

namespace lg {
namespace {

TEST(spec_physics, touching_index_matched_solids_behave_as_one_slab) {
  const char* text = R"({"name": "touching",
   "materials": {"pmma": {"type": "dielectric", "ior": 1.49}},
   "geometry": [
    {"id": "a", "type": "box", "material": "pmma", "center": [0,0,5], "size": [10,10,10]},
    {"id": "b", "type": "box", "material": "pmma", "center": [0,0,15], "size": [10,10,10]}],
   "sources": [{"type": "collimated_disc", "flux_lm": 1, "center": [0,0,-1],
                "direction": [0,0,1], "radius": 2}],
   "detectors": [{"id": "t", "type": "irradiance_plane", "center": [0,0,21],
                  "normal": [0,0,-1], "size": [12,12], "cells": [1,1]}],
   "solver": {"photons": 400000}})";
  const design d = load_design_from_text(text, "touching.json", ".");
  ASSERT_TRUE(d.scn->solids_may_touch());
  trace_settings ts;
  ts.photons = d.solver.photons;
  const trace_result r = trace_photons(*d.scn, ts);
  const double R = std::pow(0.49 / 2.49, 2.0), expected = (1.0 - R) / (1.0 + R);
  const double n = double(r.ledger.emitted);
  const double measured = double(r.detectors[0].total()) / n;
  const double sigma = std::sqrt(expected * (1.0 - expected) / n);
  EXPECT_NEAR(measured, expected, 5.0 * sigma);
  // Four interfaces (the joint seen as air) would give (1-R)/(1+3R): far outside the bound.
  EXPECT_GT(std::abs(measured - (1.0 - R) / (1.0 + 3.0 * R)), 10.0 * sigma);
  EXPECT_TRUE(r.ledger.closes());
}

}  // namespace
}  // namespace lg

namespace lg {
namespace {

TEST(spec, resolved_spec_loads_again_to_the_same_settings) {
  const design d = load_design_from_text(valid_spec, "spec.json", ".");
  const design again = load_design_from_text(d.resolved.dump(), "resolved.json", ".");
  EXPECT_EQ(again.solver.photons, d.solver.photons);
  EXPECT_EQ(again.solver.photons_per_pass, d.solver.photons_per_pass);
  EXPECT_EQ(again.resolved, d.resolved);
  json j = d.resolved;
  j["solver"]["photons"] = 5000;  // disagrees with passes x photons_per_pass
  EXPECT_NE(error_of(j).find("/solver/photons_per_pass: photons must equal passes x photons_per_pass"),
            std::string::npos);
}

}  // namespace
}  // namespace lg

namespace lg {
namespace {

// Issue 11 item 9: detector and camera ids name result files.
TEST(spec, output_ids_are_portable_file_stems_that_never_collide) {
  const auto with_second = [](const std::string& id, const std::string& type = "irradiance_plane") {
    json j = parsed_valid();
    json d = j["detectors"][0];
    d["id"] = id;
    d["absorbing"] = false;
    if (type == "luminance_meter")
      d = {{"id", id}, {"type", type}, {"position", {0, 0, 120}}, {"direction", {0, 0, -1}},
           {"half_angle_deg", 5}};
    j["detectors"].push_back(d);
    j["solver"] = {{"method", "sppm"}, {"passes", 2}, {"photons_per_pass", 100}};
    return j;
  };
  EXPECT_EQ(error_of(with_second(std::string(100, 'a'))), "");
  EXPECT_EQ(error_of(with_second("Exit-2.b_c")), "");
  EXPECT_NE(error_of(with_second(std::string(101, 'a'))).find("/detectors/1/id: must have 1 to 100"),
            std::string::npos);
  EXPECT_NE(error_of(with_second("a\tb")).find("/detectors/1/id: may hold only A-Z a-z 0-9 . _ - (it names "
                                               "result files), got character 0x09"),
            std::string::npos);
  EXPECT_EQ(error_of(with_second("exit_profile")),
            "spec.json: /detectors/1/id: 'exit_profile' would write exit_profile.csv, a file detector "
            "'exit' writes too (letter case ignored): choose another id");
  EXPECT_NE(error_of(with_second("EXIT_GRID")).find("/detectors/1/id: 'EXIT_GRID' would write EXIT_GRID.csv"),
            std::string::npos);
  // A meter writes no file of its own; a camera's PNG and CSV count.
  EXPECT_EQ(error_of(with_second("exit_profile", "luminance_meter")), "");
}

TEST(spec, a_cylinders_axial_table_is_one_of_its_files) {
  const auto error_of_ids = [](const std::string& a, const std::string& b) {
    const json j = {{"name", "t"},
                    {"materials", json::object()},
                    {"geometry", json::array()},
                    {"sources", {{{"type", "point"}, {"flux_lm", 1}, {"position", {0, 0, 50}}}}},
                    {"detectors",
                     {{{"id", a}, {"type", "cylinder_surface"}, {"base", {0, 0, 0}}, {"axis", {0, 0, 1}},
                       {"radius", 20}, {"length", 100}, {"cells", {4, 8}}},
                      {{"id", b}, {"type", "irradiance_plane"}, {"center", {0, 0, 200}},
                       {"normal", {0, 0, -1}}, {"size", {10, 10}}, {"cells", {2, 2}}}}}};
    return error_of(j);
  };
  EXPECT_NE(error_of_ids("pipe", "pipe_axial").find("/detectors/1/id: 'pipe_axial' would write pipe_axial.csv, "
                                                  "a file detector 'pipe' writes too"),
            std::string::npos);
  EXPECT_EQ(error_of_ids("pipe", "pipe_ax"), "");
}

// Issue 11 item 15: every number within what the arithmetic carries, the pointer named.
TEST(spec, numbers_are_bounded_to_what_the_arithmetic_carries) {
  struct edge { const char* pointer; json ok, bad; const char* message; };
  const edge edges[] = {
      {"/detectors/0/size/0", 1e-6, 0.9e-6, "must be in [1e-06, 10000000]"},
      {"/detectors/0/size/1", 1e7, 1.1e7, "must be in [1e-06, 10000000]"},
      {"/detectors/0/center/2", -1e7, -1.1e7, "must be in [-10000000, 10000000] mm"},
      {"/sources/0/flux_lm", 1e12, 1.1e12, "must be in [1e-12, 1e+12]"},
      {"/sources/0/flux_lm", 1e-12, 0.9e-12, "must be in [1e-12, 1e+12]"},
      {"/sources/0/position/0", 1e7, 1e300, "must be in [-10000000, 10000000] mm"},
      {"/materials/pmma/absorption_per_mm", 1e6, 1e300, "must be in [0, 1000000]"},
      {"/solver/confidence", 0.999999, 0.9999999999999999, "must be in [0.5, 0.999999]"},
  };
  for (const edge& e : edges) {
    SCOPED_TRACE(e.pointer);
    json j = parsed_valid();
    j[json::json_pointer(e.pointer)] = e.ok;
    EXPECT_EQ(error_of(j), "");
    j[json::json_pointer(e.pointer)] = e.bad;
    EXPECT_NE(error_of(j).find(std::string("spec.json: ") + e.pointer + ": " + e.message), std::string::npos)
        << error_of(j);
  }
  json j = parsed_valid();
  j["solver"] = {{"method", "sppm"}, {"passes", 2}, {"photons_per_pass", 100}, {"initial_radius_mm", 1e-6}};
  EXPECT_EQ(error_of(j), "");
  for (double r : {1e-300, 1e300, 0.9e-6}) {
    j["solver"]["initial_radius_mm"] = r;
    EXPECT_NE(error_of(j).find("/solver/initial_radius_mm: must be in [1e-06, 10000000]"), std::string::npos);
  }
  j["solver"].erase("initial_radius_mm");
  j["solver"]["initial_cone_deg"] = 1e-300;
  EXPECT_NE(error_of(j).find("/solver/initial_cone_deg: must be in [0.001, 90)"), std::string::npos);

  // A huge direction is still a direction (its norm overflowed to infinity: a zero normal).
  j = parsed_valid();
  j["detectors"][0]["normal"] = {0, 0, -1e300};
  const design d = load_design_from_text(j.dump(), "spec.json", ".");
  EXPECT_NEAR(d.scn->detectors()[0].normal.z(), -1.0, 1e-15);
}

}  // namespace
}  // namespace lg
