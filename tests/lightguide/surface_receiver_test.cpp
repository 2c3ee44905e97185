// Surface receivers (spec type surface_receiver, core/face_attachments.h): tallies on a
// geometry's own faces. On a rod's exit face one reads what an irradiance plane 1 mm beyond it
// reads, for every method; light balances exactly at the faces (what enters a solid and never
// leaves it is what its bulk absorbs); an absorbing face's receiver reads the ledger's share;
// cells carry the exact face area (holes excluded); bad placements are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/results.h"
#include "core/integrator.h"
#include "core/photon_tracer.h"
#include "lightguide/design.h"
#include "tests/lightguide/mc_stats.h"

namespace lg {
namespace {

constexpr double rod_length = 100.0, rod_radius = 2.5;

json rod_spec(json detectors, const json& solver) {
  return {{"name", "rod"},
          {"materials",
           {{"pmma", {{"type", "dielectric"}, {"ior", 1.49}, {"absorption_per_mm", 1e-3}}},
            {"black", {{"type", "absorber"}}}}},
          {"geometry",
           {{{"id", "rod"}, {"type", "cylinder"}, {"material", "pmma"}, {"base", {0, 0, 0}},
             {"axis", {0, 0, 1}}, {"radius", rod_radius}, {"length", rod_length}, {"segments", 64}},
            {{"id", "housing"}, {"type", "disc"}, {"material", "black"}, {"center", {0, 0, -1}},
             {"normal", {0, 0, 1}}, {"radius", 10}}}},
          {"sources",
           {{{"type", "lambertian_disc"}, {"flux_lm", 10}, {"center", {0, 0, -0.2}},
             {"normal", {0, 0, 1}}, {"radius", 1.0}}}},
          {"detectors", std::move(detectors)},
          {"solver", solver}};
}

json receiver(const std::string& id, const json& on, const std::string& measure, const json& extra = json::object()) {
  json r = {{"id", id}, {"type", "surface_receiver"}, {"on", on}, {"measure", measure}, {"cells", {4, 4}}};
  r.update(extra);
  return r;
}

json solver_for(const std::string& method, uint64_t seed) {
  json s = {{"method", method}, {"seed", seed >> 1}};
  if (method == "forward") s["photons"] = 200000;
  if (method == "sppm" || method == "auto") s["passes"] = 16, s["photons_per_pass"] = 20000;
  if (method == "path") s["passes"] = 16, s["samples_per_pass"] = 8;
  return s;
}

design load(const json& spec) { return load_design_from_text(spec.dump(), "spec.json", "."); }

TEST(surface_receiver, on_the_exit_face_reads_as_a_plane_beyond_it_for_every_method) {
  const json plane = {{"id", "beyond"}, {"type", "irradiance_plane"}, {"center", {0, 0, rod_length + 1}},
                      {"normal", {0, 0, -1}}, {"size", {30, 30}}, {"cells", {1, 1}}};
  for (const char* m : {"forward", "sppm", "auto", "path"}) {
    const uint64_t seed = test::test_seed() + 17 * uint64_t(m[0]);
    const design a = load(rod_spec({receiver("exit", "rod/top_cap", "exiting")}, solver_for(m, seed)));
    const design b = load(rod_spec({plane}, solver_for(m, seed + 2)));
    const estimate fa = run_solver(*a.scn, a.solver).detectors.at(0).flux_lm;
    const estimate fb = run_solver(*b.scn, b.solver).detectors.at(0).flux_lm;
    const double bound = test::z_bound(4) * std::hypot(fa.stderr_, fb.stderr_) + std::abs(fa.bias) + std::abs(fb.bias);
    EXPECT_LE(std::abs(fa.value - fb.value), bound) << m << ": receiver " << fa.value << " +- " << fa.stderr_
                                                    << ", plane " << fb.value << " +- " << fb.stderr_;
    EXPECT_GT(fa.value, 5.0) << m;  // most of the 10 lm leaves through the exit face
  }
}

trace_result trace(const design& d, uint64_t photons = 100000) {
  trace_settings t;
  t.photons = photons;
  t.seed = d.solver.seed;
  return trace_photons(*d.scn, t);
}

TEST(surface_receiver, light_balances_exactly_at_the_faces_of_a_solid) {
  // Per photon: every arrival at a face from inside leaves it into the inside (reflected) or
  // the outside (refracted out); every departure into the inside came from the inside
  // (reflected) or the outside (refracted in). So departures into the inside less arrivals
  // from the inside = entries less exits = photons that end inside the rod: its bulk absorbs
  // them. The same from the outside. Integer counts, exactly.
  const json all = {"rod/side", "rod/base_cap", "rod/top_cap"};
  // One receiver per role set and side (flat + cylinder frames need separate receivers).
  json dets = json::array();
  for (const char* role : {"rod/side", "rod/base_cap", "rod/top_cap"})
    for (const char* side : {"inside", "outside"})
      for (const char* measure : {"incident", "exiting"})
        dets.push_back(receiver(std::string(role).substr(4) + "_" + side + "_" + measure, role, measure,
                                {{"side", side}}));
  const design d = load(rod_spec(dets, solver_for("forward", 3)));
  const trace_result r = trace(d);
  const auto count = [&](const std::string& side, const std::string& measure) {
    uint64_t n = 0;
    for (const char* role : {"side", "base_cap", "top_cap"})
      for (size_t k = 0; k < d.scn->detectors().size(); ++k)
        if (d.scn->detectors()[k].id == std::string(role) + "_" + side + "_" + measure) n += r.detectors[k].total();
    return int64_t(n);
  };
  const int64_t bulk = int64_t(r.ledger.absorbed_bulk.at(0));
  EXPECT_GT(bulk, 1000);
  EXPECT_EQ(count("inside", "exiting") - count("inside", "incident"), bulk);
  EXPECT_EQ(count("outside", "incident") - count("outside", "exiting"), bulk);
  EXPECT_EQ(r.ledger.terminated, 0u);
  // Receivers change no photon: the ledger is that of the rod without them.
  const design bare = load(rod_spec({receiver("only", "housing/surface", "absorbed")}, solver_for("forward", 3)));
  const trace_result rb = trace(bare);
  EXPECT_EQ(rb.ledger.escaped, r.ledger.escaped);
  EXPECT_EQ(rb.ledger.absorbed_bulk, r.ledger.absorbed_bulk);
  EXPECT_EQ(rb.ledger.absorbed_surface, r.ledger.absorbed_surface);
  // What the black housing absorbs, its receiver counts.
  const int black = bare.scn->find_material("black");
  ASSERT_GE(black, 0);
  EXPECT_EQ(rb.detectors[0].total(), rb.ledger.absorbed_surface[size_t(black)]);
  EXPECT_GT(rb.detectors[0].total(), 100u);
}

TEST(surface_receiver, cells_hold_the_exact_face_area) {
  // A cylinder's side: the 64 flat facets of the tessellated rod.
  const design d = load(rod_spec({receiver("side", "rod/side", "exiting", {{"cells", {5, 8}}})}, solver_for("forward", 1)));
  const irradiance_detector& s = d.scn->detectors()[0];
  EXPECT_EQ(s.shape, detector_shape::cylinder);
  const double facets = 64 * 2.0 * rod_radius * std::sin(pi / 64) * rod_length;
  EXPECT_NEAR(s.area_mm2(), facets, 1e-9 * facets);
  for (int k = 0; k < s.cell_count(); ++k) EXPECT_NEAR(s.cell_area_mm2(k), facets / 40.0, 1e-9 * facets) << k;
  EXPECT_NEAR(s.radius, rod_radius, 1e-9);
  // A bar's front face with holes drilled into it: the holes' 24-gon openings are no face.
  json bar = {{"name", "bar"},
              {"materials", {{"pmma", {{"type", "dielectric"}, {"ior", 1.49}}}}},
              {"geometry",
               {{{"id", "bar"}, {"type", "perforated_solid_guide"}, {"material", "pmma"}, {"width", 10},
                 {"thickness", 4}, {"length", 80},
                 {"holes", {{"face", "front"}, {"diameter", 2}, {"depth", 1.5}, {"count", 6}, {"segments", 24},
                            {"start", 10}, {"end", 70}}}}}},
              {"sources", {{{"type", "lambertian_disc"}, {"flux_lm", 1}, {"center", {0, 0, -0.2}},
                            {"normal", {0, 0, 1}}, {"radius", 1}}}},
              {"detectors", {receiver("front", "bar/front_face", "exiting", {{"cells", {2, 8}}})}},
              {"solver", {{"method", "forward"}, {"photons", 1000}}}};
  const design b = load(bar);
  const irradiance_detector& f = b.scn->detectors()[0];
  EXPECT_EQ(f.shape, detector_shape::plane);
  const double expected = 10.0 * 80.0 - 6 * 0.5 * 24 * std::sin(2 * pi / 24);
  EXPECT_NEAR(f.area_mm2(), expected, 1e-9 * expected);
  // The frame runs along the bar: y along z (its longest extent), x across.
  EXPECT_NEAR(std::abs(f.up.normalized().z()), 1.0, 1e-12);
  EXPECT_NEAR(f.width, 10.0, 1e-9);
  EXPECT_NEAR(f.height, 80.0, 1e-9);
  EXPECT_EQ(b.resolved["detectors"][0]["derived"]["frame"]["shape"], "plane");
}

TEST(surface_receiver, a_round_face_leaves_the_corner_cells_undefined_and_out_of_the_metrics) {
  const design d = load(rod_spec({receiver("exit", "rod/top_cap", "exiting", {{"cells", {8, 8}}})},
                                 solver_for("forward", 5)));
  run_record rec;
  rec.spec_name = "rod";
  rec.detectors = d.scn->detectors();
  rec.emitted_lm = d.scn->total_flux_lm();
  rec.method = "forward";
  rec.resolved_spec = d.resolved;
  rec.material_names = d.scn->material_names();
  for (const auto& m : d.scn->media()) rec.medium_names.push_back(m.name);
  rec.out = run_solver(*d.scn, d.solver);
  const run_report rep = reduce_run(rec);
  const detector_stats& s = rep.detectors.at(0);
  EXPECT_TRUE(std::isnan(s.cell_lux[0].value));  // the corner holds no part of the disc
  EXPECT_TRUE(std::isfinite(s.cell_lux[3 * 8 + 3].value));
  EXPECT_GT(s.min_lux, 0.0);  // over the defined cells only
  const auto& u = rep.summary["detectors"]["exit"]["uniformity"];
  EXPECT_TRUE(u["min_over_max"]["value"].is_number()) << u.dump(1);
  EXPECT_GT(u["min_over_max"]["value"].get<double>(), 0.0);
  EXPECT_EQ(rep.summary["detectors"]["exit"]["receiver"]["measure"], "exiting");
  EXPECT_EQ(rep.summary["detectors"]["exit"]["receiver"]["side"], "outside");
}

std::string load_error(const json& spec) {
  try {
    load(spec);
  } catch (const spec_error& e) {
    return e.what();
  }
  return "";
}

TEST(surface_receiver, bad_placements_are_refused_with_their_pointer) {
  const json s = solver_for("forward", 1);
  EXPECT_NE(load_error(rod_spec({receiver("r", "lens/side", "exiting")}, s))
                .find("/detectors/0/on: no geometry 'lens' (geometry: rod, housing)"),
            std::string::npos);
  EXPECT_NE(load_error(rod_spec({receiver("r", "rod/wall", "exiting")}, s))
                .find("/detectors/0/on: 'rod' has no role 'wall' (roles: side, base_cap, top_cap)"),
            std::string::npos);
  EXPECT_NE(load_error(rod_spec({receiver("r", json::array({"rod/side", "rod/top_cap"}), "exiting")}, s))
                .find("/detectors/0/on: the faces are neither flat nor the side of one cylinder"),
            std::string::npos);
  EXPECT_NE(load_error(rod_spec({receiver("r", "rod/side", "exiting", {{"side", "front"}})}, s))
                .find("/detectors/0/side: 'front' is for faces that bound no solid"),
            std::string::npos);
  EXPECT_NE(load_error(rod_spec({receiver("r", "rod/side", "glowing")}, s)).find("unknown measure 'glowing'"),
            std::string::npos);
  EXPECT_NE(load_error(rod_spec({receiver("r", "rod/side", "absorbed")}, solver_for("path", 1)))
                .find("/detectors/0/measure: 'absorbed' counts the photons"),
            std::string::npos);
  EXPECT_NE(load_error(rod_spec({receiver("r", "rod/side", "exiting", {{"angular_cells", {9, 4}}})}, s))
                .find("/detectors/0/angular_cells"),
            std::string::npos);
  EXPECT_EQ(load_error(rod_spec({receiver("r", "rod/side", "exiting")}, s)), "");
}

}  // namespace
}  // namespace lg
