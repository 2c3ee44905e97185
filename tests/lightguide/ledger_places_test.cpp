// The ledger by place (issue 22, item 3): absorbed per object and role, escaped per the last
// surface met, returned per entrance port. The places add up to their channels exactly for
// every method that traces photons, and surfaces that share a material stay apart.
#include <gtest/gtest.h>

#include "analysis/uniformity.h"
#include "core/checkpoint.h"
#include "core/integrator.h"
#include "lightguide/design.h"
#include "tests/lightguide/mc_stats.h"

namespace lg {
namespace {

// A PMMA rod with two silver mirrors of one material: a plate beside it (the LED's light that
// misses the rod meets it) and a disc beyond its end, smaller than the rod; a black housing
// behind the LED.
json spec(const std::string& method) {
  json solver = {{"method", method}, {"seed", 4}};
  if (method == "forward") solver["photons"] = 100000;
  else solver["passes"] = 4, solver["photons_per_pass"] = 20000;
  return {{"name", "places"},
          {"materials",
           {{"pmma", {{"type", "dielectric"}, {"ior", 1.49}, {"absorption_per_mm", 2e-3}}},
            {"silver", {{"type", "mirror"}, {"reflectance", 0.9}}},
            {"black", {{"type", "absorber"}}}}},
          {"geometry",
           {{{"id", "rod"}, {"type", "cylinder"}, {"material", "pmma"}, {"base", {0, 0, 0}}, {"axis", {0, 0, 1}},
             {"radius", 2.5}, {"length", 60}, {"segments", 48}},
            {{"id", "side_mirror"}, {"type", "rectangle"}, {"material", "silver"}, {"center", {6, 0, 28}},
             {"normal", {-1, 0, 0}}, {"up", {0, 0, 1}}, {"size", {20, 60}}},
            {{"id", "end_mirror"}, {"type", "disc"}, {"material", "silver"}, {"center", {0, 0, 61}},
             {"normal", {0, 0, -1}}, {"radius", 2}},
            {{"id", "housing"}, {"type", "disc"}, {"material", "black"}, {"center", {0, 0, -1}},
             {"normal", {0, 0, 1}}, {"radius", 3.9}}}},
          {"sources",
           {{{"type", "lambertian_disc"}, {"flux_lm", 10}, {"center", {0, 0, -0.2}}, {"normal", {0, 0, 1}},
             {"radius", 1.0}}}},
          {"solver", solver}};
}

TEST(ledger_places, places_add_up_to_their_channels_for_every_photon_method) {
  for (const char* m : {"forward", "sppm", "auto"}) {
    const design d = load_design_from_text(spec(m).dump(), "spec.json", ".");
    const solver_output out = run_solver(*d.scn, d.solver);
    const photon_ledger& L = out.photons.ledger;
    ASSERT_TRUE(L.closes()) << m;
    EXPECT_TRUE(L.places_close()) << m;
    std::vector<std::string> surfaces, media;
    for (const auto& s : d.scn->surfaces()) surfaces.push_back(s.name);
    for (const auto& x : d.scn->media()) media.push_back(x.name);
    const ledger_places p = ledger_by_place(L, surfaces, media, {});
    double absorbed = 0, escaped = 0;
    for (const ledger_place& e : p.entries) (e.channel == "absorbed" ? absorbed : escaped) += e.photons;
    EXPECT_EQ(absorbed, double(L.absorbed())) << m;
    EXPECT_EQ(escaped, double(L.escaped)) << m;
    for (size_t i = 1; i < p.entries.size(); ++i) EXPECT_GE(p.entries[i - 1].photons, p.entries[i].photons);
  }
}

TEST(ledger_places, surfaces_of_one_material_stay_apart) {
  const design d = load_design_from_text(spec("forward").dump(), "spec.json", ".");
  trace_settings t;
  t.photons = 100000;
  t.seed = test::test_seed() >> 1;
  const trace_result r = trace_photons(*d.scn, t);
  const auto& sf = d.scn->surfaces();
  const auto count = [&](const std::string& name) {
    for (size_t i = 0; i < sf.size(); ++i)
      if (sf[i].name == name) return r.ledger.absorbed_by_surface[i];
    ADD_FAILURE() << "no surface " << name;
    return uint64_t(0);
  };
  const uint64_t plate = count("side_mirror/surface"), end = count("end_mirror/surface");
  EXPECT_GT(plate, 100u);
  EXPECT_GT(end, 100u);
  // Between them they hold exactly what the one material absorbed.
  EXPECT_EQ(plate + end, r.ledger.absorbed_surface[size_t(d.scn->find_material("silver"))]);
  EXPECT_EQ(count("housing/surface"), r.ledger.absorbed_surface[size_t(d.scn->find_material("black"))]);
  // Light leaving through the exit face around the end mirror is booked there; the LED's light
  // that meets nothing is "none".
  uint64_t top = 0, plate_escaped = 0;
  for (size_t i = 0; i < sf.size(); ++i) {
    if (sf[i].name == "rod/top_cap") top = r.ledger.escaped_by[i + 1];
    if (sf[i].name == "side_mirror/surface") plate_escaped = r.ledger.escaped_by[i + 1];
  }
  EXPECT_GT(top, 1000u);
  EXPECT_GT(plate_escaped, 100u);
  EXPECT_GT(r.ledger.escaped_by[0], 10u);
}

TEST(ledger_places, the_places_survive_a_checkpoint) {
  const design d = load_design_from_text(spec("forward").dump(), "spec.json", ".");
  trace_settings t;
  t.photons = 20000;
  const trace_result r = trace_photons(*d.scn, t);
  byte_writer w;
  write_tallies(w, r);
  byte_reader in(w.bytes());
  const trace_result back = read_tallies(in, empty_trace_result(*d.scn, t.batches));
  EXPECT_EQ(back.ledger.absorbed_by_surface, r.ledger.absorbed_by_surface);
  EXPECT_EQ(back.ledger.escaped_by, r.ledger.escaped_by);
  EXPECT_EQ(back.ledger.returned_by, r.ledger.returned_by);
  EXPECT_TRUE(in.at_end());
}

}  // namespace
}  // namespace lg
