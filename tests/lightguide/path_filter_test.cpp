// A detector's path_filter (core/path_filter.h): it counts only the photons whose whole paths
// pass, and changes none of them. On the bundled LED bar, the front detector's counts of the
// light that met the end mirror and of the light that did not add up, cell by cell, to its
// unfiltered counts (same photons); so do "ended detected" and the rest for a virtual one.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/photon_tracer.h"
#include "lightguide/design.h"
#include "tests/lightguide/mc_stats.h"

namespace lg {
namespace {

json bar_spec() {
  std::ifstream in(std::string(LIGHTGUIDE_EXAMPLES) + "/led_bar_graded_holes.json");
  std::stringstream s;
  s << in.rdbuf();
  return json::parse(s.str());
}

trace_result trace(const json& spec) {
  const design d = load_design_from_text(spec.dump(), std::string(LIGHTGUIDE_EXAMPLES) + "/f.json", LIGHTGUIDE_EXAMPLES);
  trace_settings t;
  t.photons = 40000;
  t.seed = 3;
  return trace_photons(*d.scn, t);
}

std::vector<uint64_t> cells(const detector_counts& c) {
  std::vector<uint64_t> v;
  for (int k = 0; k < c.cells; ++k) v.push_back(c.cell_total(k));
  return v;
}

TEST(path_filter, parts_of_the_light_add_up_to_all_of_it) {
  const json base = bar_spec();
  for (const bool absorbing : {true, false}) {
    json all = base;
    all["detectors"][0]["absorbing"] = absorbing;
    json via = all, not_via = all;
    via["detectors"][0]["path_filter"] = {{"hit", {"bar.end_mirror"}}};
    not_via["detectors"][0]["path_filter"] = {{"hit", {"!bar.end_mirror"}}};
    const trace_result a = trace(all), v = trace(via), n = trace(not_via);
    // The filter changes no photon.
    EXPECT_EQ(v.ledger.escaped, a.ledger.escaped);
    EXPECT_EQ(n.ledger.absorbed_bulk, a.ledger.absorbed_bulk);
    const auto ca = cells(a.detectors[0]), cv = cells(v.detectors[0]), cn = cells(n.detectors[0]);
    EXPECT_GT(v.detectors[0].total(), 100u);
    EXPECT_GT(n.detectors[0].total(), 100u);
    for (size_t k = 0; k < ca.size(); ++k) EXPECT_EQ(cv[k] + cn[k], ca[k]) << "cell " << k;
    // Batches too: the filtered counts keep their batches.
    for (size_t k = 0; k < a.detectors[0].counts.size(); ++k)
      EXPECT_EQ(v.detectors[0].counts[k] + n.detectors[0].counts[k], a.detectors[0].counts[k]);
  }
  // A virtual detector sorted by fate: the light it saw that went on to be detected and the rest.
  json virt = base;
  virt["detectors"].push_back({{"id", "mid"}, {"type", "irradiance_plane"}, {"center", {0, 3.5, 150}},
                               {"normal", {0, -1, 0}}, {"up", {0, 0, 1}}, {"size", {24, 300}},
                               {"cells", {1, 10}}, {"absorbing", false}});
  json det = virt, met = virt, never = virt;
  det["detectors"][1]["path_filter"] = {{"fate", "detected"}};
  met["detectors"][1]["path_filter"] = {{"hit", {"bar"}}};
  never["detectors"][1]["path_filter"] = {{"hit", {"!bar"}}};
  const trace_result a = trace(virt), d = trace(det), m = trace(met), nv = trace(never);
  EXPECT_GT(d.detectors[1].total(), 100u);
  EXPECT_LT(d.detectors[1].total(), a.detectors[1].total());
  EXPECT_EQ(m.detectors[1].total() + nv.detectors[1].total(), a.detectors[1].total());
  // Nearly all the light over the front face left the bar; a little of the LED's passes it by.
  EXPECT_GT(m.detectors[1].total(), 20 * nv.detectors[1].total());
}

std::string load_error(const json& spec) {
  try {
    load_design_from_text(spec.dump(), "spec.json", LIGHTGUIDE_EXAMPLES);
  } catch (const spec_error& e) {
    return e.what();
  }
  return "";
}

TEST(path_filter, names_and_methods_are_checked) {
  json s = bar_spec();
  s["detectors"][0]["path_filter"] = {{"hit", {"bar/roof"}}};
  EXPECT_NE(load_error(s).find("/detectors/0/path_filter/hit/0: no surface 'bar/roof'"), std::string::npos)
      << load_error(s);
  s["detectors"][0]["path_filter"] = {{"fate", "lost"}};
  EXPECT_NE(load_error(s).find("/detectors/0/path_filter/fate: unknown fate 'lost'"), std::string::npos);
  s["detectors"][0]["path_filter"] = json::object();
  EXPECT_NE(load_error(s).find("keeps every path"), std::string::npos);
  s["detectors"][0]["path_filter"] = {{"last", "bar/end_face"}};
  EXPECT_EQ(load_error(s), "");
  s["solver"] = {{"method", "auto"}, {"passes", 2}};
  EXPECT_NE(load_error(s).find("/detectors/0/path_filter: sorts the photons by their whole paths"),
            std::string::npos);
}

}  // namespace
}  // namespace lg
