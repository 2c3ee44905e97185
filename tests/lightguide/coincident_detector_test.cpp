// Detectors lying on faces (core/face_attachments.h): a detector on a rod's exit face, on a
// bar's front face and a cylinder on a rod's side must read what the same detector reads a
// little off the face in the air, for every method, and a virtual one must change no photon.
// Placements that cannot be traced are refused with the detector's pointer.
#include <gtest/gtest.h>

#include <cmath>

#include "core/integrator.h"
#include "core/photon_tracer.h"
#include "lightguide/design.h"
#include "tests/lightguide/mc_stats.h"

namespace lg {
namespace {

constexpr double rod_length = 100.0, rod_radius = 2.5;

// An LED at the entrance face; or (inside) a disc inside the rod facing its side, so that
// much of its light leaves through the side.
json led_source() {
  return {{"type", "lambertian_disc"}, {"flux_lm", 10}, {"center", {0, 0, -0.2}}, {"normal", {0, 0, 1}},
          {"radius", 1.0}};
}
json inner_source() {
  return {{"type", "lambertian_disc"}, {"flux_lm", 10}, {"center", {0, 0, 0.5 * rod_length}},
          {"normal", {1, 0, 0}}, {"radius", 1.0}};
}

json rod_spec(const json& detector, const json& solver, const json& source = led_source()) {
  return {{"name", "rod"},
          {"materials",
           {{"pmma", {{"type", "dielectric"}, {"ior", 1.49}, {"absorption_per_mm", 3.5e-4}}},
            {"black", {{"type", "absorber"}}}}},
          {"geometry",
           {{{"id", "rod"}, {"type", "cylinder"}, {"material", "pmma"}, {"base", {0, 0, 0}},
             {"axis", {0, 0, 1}}, {"radius", rod_radius}, {"length", rod_length}, {"segments", 64}},
            {{"id", "housing"}, {"type", "disc"}, {"material", "black"}, {"center", {0, 0, -1}},
             {"normal", {0, 0, 1}}, {"radius", 10}}}},
          {"sources", json::array({source})},
          {"detectors", json::array({detector})},
          {"solver", solver}};
}

json exit_plane(double z, bool absorbing) {
  return {{"id", "exit"}, {"type", "irradiance_plane"}, {"center", {0, 0, z}}, {"normal", {0, 0, -1}},
          {"size", {8, 8}}, {"cells", {4, 4}}, {"absorbing", absorbing}};
}

json side_cylinder(double radius) {
  return {{"id", "side"}, {"type", "cylinder_surface"}, {"base", {0, 0, 0}}, {"axis", {0, 0, 1}},
          {"length", rod_length}, {"radius", radius}, {"cells", {5, 4}}, {"absorbing", false}};
}

json solver_for(const std::string& method, uint64_t seed) {
  json s = {{"method", method}, {"seed", seed >> 1}};
  if (method == "forward") s["photons"] = 200000;
  if (method == "sppm" || method == "auto") s["passes"] = 16, s["photons_per_pass"] = 20000;
  if (method == "path") s["passes"] = 16, s["samples_per_pass"] = 4;
  return s;
}

design load(const json& spec) { return load_design_from_text(spec.dump(), "spec.json", "."); }

estimate flux_of(const json& spec) {
  const design d = load(spec);
  const solver_output out = run_solver(*d.scn, d.solver);
  return out.detectors.at(0).flux_lm;
}

// The same detector on the face and a little off it (in the air) read the same flux: a z-test
// on independent runs, plus both runs' estimated biases (density estimation).
void expect_same_flux(const json& on_face, const json& off_face, const std::string& what, int tests) {
  const estimate a = flux_of(on_face), b = flux_of(off_face);
  const double bound =
      test::z_bound(tests) * std::hypot(a.stderr_, b.stderr_) + std::abs(a.bias) + std::abs(b.bias);
  EXPECT_LE(std::abs(a.value - b.value), bound)
      << what << ": on the face " << a.value << " +- " << a.stderr_ << " (bias " << a.bias
      << "), off it " << b.value << " +- " << b.stderr_ << " (bias " << b.bias << ")";
  EXPECT_GT(a.value, 0.0) << what;
}

const char* const methods[] = {"forward", "sppm", "auto", "path"};

TEST(coincident_detector, rod_exit_face_reads_as_just_beyond_it_for_every_method) {
  for (const char* m : methods) {
    const uint64_t seed = test::test_seed() + 7 * uint64_t(m[0]);
    expect_same_flux(rod_spec(exit_plane(rod_length, true), solver_for(m, seed)),
                     rod_spec(exit_plane(rod_length + 0.05, true), solver_for(m, seed + 1)),
                     std::string("exit face, ") + m, 8);
  }
}

TEST(coincident_detector, cylinder_on_a_rod_side_reads_as_just_outside_it_for_every_method) {
  for (const char* m : methods) {
    const uint64_t seed = test::test_seed() + 11 * uint64_t(m[0]);
    expect_same_flux(rod_spec(side_cylinder(rod_radius), solver_for(m, seed), inner_source()),
                     rod_spec(side_cylinder(rod_radius + 0.05), solver_for(m, seed + 1), inner_source()),
                     std::string("side, ") + m, 8);
  }
}

trace_result trace(const json& spec) {
  const design d = load(spec);
  trace_settings t;
  t.photons = 100000;
  t.seed = d.solver.seed;
  return trace_photons(*d.scn, t);
}

void expect_same_ledger(const photon_ledger& a, const photon_ledger& b, const std::string& what) {
  EXPECT_EQ(a.emitted, b.emitted) << what;
  EXPECT_EQ(a.escaped, b.escaped) << what;
  EXPECT_EQ(a.detected, b.detected) << what;
  EXPECT_EQ(a.absorbed_surface, b.absorbed_surface) << what;
  EXPECT_EQ(a.absorbed_bulk, b.absorbed_bulk) << what;
  EXPECT_EQ(a.terminated, b.terminated) << what;
}

TEST(coincident_detector, a_virtual_detector_on_a_face_changes_no_photon) {
  const json solver = solver_for("forward", 3);
  const json far_away = {{"id", "far"}, {"type", "irradiance_plane"}, {"center", {0, 0, 5000}},
                         {"normal", {0, 0, -1}}, {"size", {1, 1}}, {"cells", {1, 1}}, {"absorbing", false}};
  const trace_result none = trace(rod_spec(far_away, solver));
  const trace_result exit = trace(rod_spec(exit_plane(rod_length, false), solver));
  const trace_result side = trace(rod_spec(side_cylinder(rod_radius), solver, inner_source()));
  const trace_result none_inner = trace(rod_spec(far_away, solver, inner_source()));
  expect_same_ledger(exit.ledger, none.ledger, "virtual exit plane");
  expect_same_ledger(side.ledger, none_inner.ledger, "virtual side cylinder");
  EXPECT_GT(side.detectors[0].total(), 10000u);
  EXPECT_TRUE(exit.ledger.closes());
  // Everything that leaves through the exit face is counted: nothing beyond it turns light back.
  EXPECT_GT(exit.detectors[0].total(), 0u);
  EXPECT_LE(exit.detectors[0].total(), none.ledger.escaped);
}

TEST(coincident_detector, an_absorbing_detector_on_the_exit_face_takes_exactly_what_leaves_through_it) {
  // Same photon streams: every photon that would leave through the exit face (and escape, as
  // nothing lies beyond) is detected instead; every other history is unchanged.
  const json solver = solver_for("forward", 5);
  const json far_away = {{"id", "far"}, {"type", "irradiance_plane"}, {"center", {0, 0, 5000}},
                         {"normal", {0, 0, -1}}, {"size", {1, 1}}, {"cells", {1, 1}}, {"absorbing", false}};
  const trace_result none = trace(rod_spec(far_away, solver));
  const trace_result on = trace(rod_spec(exit_plane(rod_length, true), solver));
  EXPECT_EQ(on.ledger.detected + on.ledger.escaped, none.ledger.escaped);
  EXPECT_EQ(on.ledger.absorbed_surface, none.ledger.absorbed_surface);
  EXPECT_EQ(on.ledger.absorbed_bulk, none.ledger.absorbed_bulk);
  EXPECT_EQ(on.detectors[0].total(), on.ledger.detected);
  EXPECT_GT(double(on.ledger.detected), 0.5 * double(on.ledger.emitted));
}

json bar_spec(const json& detector, const json& solver) {
  return {{"name", "bar"},
          {"materials",
           {{"pmma", {{"type", "dielectric"}, {"ior", 1.49}, {"absorption_per_mm", 3.5e-5}}},
            {"white", {{"type", "lambertian"}, {"reflectance", 0.95}}}}},
          {"geometry",
           {{{"id", "bar"}, {"type", "perforated_solid_guide"}, {"material", "pmma"}, {"width", 10},
             {"thickness", 4}, {"length", 80},
             {"holes", {{"face", "back"}, {"diameter", 2}, {"depth", 1.5}, {"count", 8}, {"start", 10}, {"end", 70}}},
             {"back_reflector", {{"material", "white"}, {"gap", 0.5}}}}}},
          {"sources",
           {{{"type", "lambertian_disc"}, {"flux_lm", 10}, {"center", {0, 0, -0.2}},
             {"normal", {0, 0, 1}}, {"radius", 1.0}}}},
          {"detectors", json::array({detector})},
          {"solver", solver}};
}

json front_plane(double y, bool absorbing) {
  return {{"id", "front"}, {"type", "irradiance_plane"}, {"center", {0, y, 40}}, {"normal", {0, -1, 0}},
          {"up", {0, 0, 1}}, {"size", {14, 80}}, {"cells", {1, 4}}, {"absorbing", absorbing}};
}

TEST(coincident_detector, bar_front_face_reads_as_just_above_it_for_every_method) {
  // The case: a virtual front detector on the front face read three times the light
  // and the bar's bulk absorbed twenty times as much.
  const trace_result none = trace(bar_spec(front_plane(50.0, false), solver_for("forward", 9)));
  const trace_result on = trace(bar_spec(front_plane(2.0, false), solver_for("forward", 9)));
  expect_same_ledger(on.ledger, none.ledger, "virtual front plane");
  // Not method path: its eye paths find this light only through a diffuse bounce (holes, back
  // reflector) followed by glass, which its light samples cannot pass.
  for (const char* m : {"forward", "sppm", "auto"}) {
    const uint64_t seed = test::test_seed() + 13 * uint64_t(m[0]);
    expect_same_flux(bar_spec(front_plane(2.0, true), solver_for(m, seed)),
                     bar_spec(front_plane(2.05, true), solver_for(m, seed + 1)),
                     std::string("front face, ") + m, 3);
  }
}

std::string load_error(const json& spec) {
  try {
    load(spec);
  } catch (const spec_error& e) {
    return e.what();
  }
  return "";
}

TEST(coincident_detector, refuses_a_cylinder_through_the_vertices_of_a_coarse_rod) {
  json spec = rod_spec(side_cylinder(rod_radius), solver_for("forward", 1));
  spec["geometry"][0]["segments"] = 12;
  const std::string e = load_error(spec);
  EXPECT_NE(e.find("spec.json: /detectors/0:"), std::string::npos) << e;
  EXPECT_NE(e.find("rod/side"), std::string::npos) << e;
  EXPECT_NE(e.find("surface_receiver"), std::string::npos) << e;
  // A radius clear of the facets is fine.
  spec["detectors"][0]["radius"] = rod_radius + 0.1;
  EXPECT_EQ(load_error(spec), "");
}

TEST(coincident_detector, two_detectors_in_one_surface_both_count) {
  // An absorbing and a virtual detector in one plane (in the air, and on the exit face): every
  // photon reaching the absorbing one's front passes the virtual one's front there first, so
  // over the virtual one's smaller area both count the same photons, cell by cell.
  for (const double z : {rod_length + 1.0, rod_length}) {
    json spec = rod_spec(exit_plane(z, true), solver_for("forward", 1));
    json second = exit_plane(z, false);
    second["id"] = "exit2";
    second["size"] = {4, 4};
    second["cells"] = {2, 2};
    spec["detectors"].push_back(second);
    spec["detectors"][0]["size"] = {4, 4};
    spec["detectors"][0]["cells"] = {2, 2};
    const trace_result r = trace(spec);
    EXPECT_GT(r.detectors[0].total(), 1000u);
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(r.detectors[1].cell_total(c), r.detectors[0].cell_total(c)) << "z " << z << " cell " << c;
    EXPECT_EQ(r.detectors[0].total(), r.ledger.detected);
  }
}

TEST(coincident_detector, refuses_two_absorbing_detectors_in_one_surface) {
  json spec = rod_spec(exit_plane(rod_length + 1, true), solver_for("forward", 1));
  json second = exit_plane(rod_length + 1, true);
  second["id"] = "exit2";
  second["size"] = {4, 4};
  second["center"] = {1, 1, rod_length + 1};
  spec["detectors"].push_back(second);
  const std::string e = load_error(spec);
  EXPECT_NE(e.find("/detectors/1:"), std::string::npos) << e;
  EXPECT_NE(e.find("'exit2'"), std::string::npos) << e;
  EXPECT_NE(e.find("'exit'"), std::string::npos) << e;
  // Apart, they may share a plane.
  spec["detectors"][1]["center"] = {20, 20, rod_length + 1};
  EXPECT_EQ(load_error(spec), "");
}

TEST(coincident_detector, refuses_a_detector_where_two_solids_touch) {
  json spec = rod_spec(exit_plane(rod_length, true), solver_for("forward", 1));
  spec["geometry"].push_back({{"id", "cap"}, {"type", "cylinder"}, {"material", "pmma"},
                              {"base", {0, 0, rod_length}}, {"axis", {0, 0, 1}}, {"radius", rod_radius},
                              {"length", 5}, {"segments", 64}});
  const std::string e = load_error(spec);
  EXPECT_NE(e.find("/detectors/0:"), std::string::npos) << e;
  EXPECT_NE(e.find("touch"), std::string::npos) << e;
}

}  // namespace
}  // namespace lg
