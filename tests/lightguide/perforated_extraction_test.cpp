// Perforated solid guide (an LED bar), built through the spec loader: light from an LED at the
// entrance face is trapped by TIR and scattered out by the holes into a detector over the front
// face, with a white back reflector behind the drilled face. More holes extract more light; a
// steeper density gradient moves the extracted light towards the far end; the ledger closes;
// the holes are where the spec puts them.
#include <gtest/gtest.h>

#include <cmath>

#include "core/photon_tracer.h"
#include "lightguide/design.h"
#include "tests/lightguide/mc_stats.h"

namespace lg {
namespace {

constexpr double length = 200.0;
constexpr uint64_t photons = 40000;

json bar_spec(const json& holes, uint64_t seed) {
  return {{"name", "LED bar"},
          {"materials",
           {{"pmma", {{"type", "dielectric"}, {"ior", 1.49}, {"absorption_per_mm", 3.5e-5}}},
            {"white", {{"type", "lambertian"}, {"reflectance", 0.95}}}}},
          {"geometry",
           {{{"id", "bar"},
             {"type", "perforated_solid_guide"},
             {"material", "pmma"},
             {"width", 10},
             {"thickness", 5},
             {"length", length},
             {"holes", holes},
             {"back_reflector", {{"material", "white"}, {"gap", 0.5}}}}}},
          {"sources",
           {{{"type", "lambertian_disc"},
             {"flux_lm", 10},
             {"center", {0, 0, -0.2}},
             {"normal", {0, 0, 1}},
             {"radius", 1.5}}}},
          {"detectors",
           {{{"id", "front"},
             {"type", "irradiance_plane"},
             {"center", {0, 3.5, length / 2}},
             {"normal", {0, -1, 0}},
             {"up", {0, 0, 1}},
             {"size", {30, length}},
             {"cells", {1, 2}}},
            {{"id", "end"},
             {"type", "irradiance_plane"},
             {"center", {0, 0, length + 1}},
             {"normal", {0, 0, -1}},
             {"size", {30, 30}},
             {"cells", {1, 1}}}}},
          {"solver", {{"method", "forward"}, {"photons", photons}, {"seed", seed >> 1}}}};
}

struct bar_run {
  double n = 0, front = 0, far_half = 0, end = 0;  // counts
  bool closes = false;
  json derived;
};

bar_run run_bar(const json& holes, uint64_t seed) {
  const design d = load_design_from_text(bar_spec(holes, seed).dump(), "bar.json", ".");
  trace_settings t;
  t.photons = d.solver.photons;
  t.seed = d.solver.seed;
  const trace_result r = trace_photons(*d.scn, t);
  bar_run out;
  out.n = double(r.ledger.emitted);
  out.front = double(r.detectors[0].total());
  out.far_half = double(r.detectors[0].cell_total(1));  // cell row y = 1: z > length / 2
  out.end = double(r.detectors[1].total());
  out.closes = r.ledger.closes();
  out.derived = d.resolved["geometry"][0]["derived"];
  return out;
}

json uniform_holes(int count) {
  return {{"diameter", 3}, {"depth", 2}, {"count", count}, {"start", 20}, {"end", length - 10}};
}

TEST(perforated_extraction, more_holes_extract_more_light) {
  const bar_run few = run_bar(uniform_holes(8), test::test_seed());
  const bar_run many = run_bar(uniform_holes(32), hash_combine(test::test_seed(), 1));
  const double p1 = few.front / few.n, p2 = many.front / many.n;
  const double sigma =
      std::hypot(test::binomial_sigma(p1, few.n), test::binomial_sigma(p2, many.n));
  std::printf(
      "  extracted to the front: 8 holes %.4f, 32 holes %.4f (+- %.4f); reaching the end %.4f, "
      "%.4f\n",
      p1, p2, sigma, few.end / few.n, many.end / many.n);
  EXPECT_GT(p2 - p1, test::z_bound_one_sided(2) * sigma);
  // ...and less light is left at the far end.
  const double e1 = few.end / few.n, e2 = many.end / many.n;
  EXPECT_GT(e1 - e2, test::z_bound_one_sided(2) * std::hypot(test::binomial_sigma(e1, few.n),
                                                             test::binomial_sigma(e2, many.n)));
  EXPECT_TRUE(few.closes);
  EXPECT_TRUE(many.closes);
  EXPECT_EQ(few.derived["hole_count"], 8);
  EXPECT_EQ(many.derived["hole_count"], 32);
}

TEST(perforated_extraction, steeper_gradient_moves_output_to_the_far_end) {
  const auto graded = [](double ratio) {
    return json{
        {"diameter", 3},          {"depth", 2},  {"count", 20},      {"distribution", "linear"},
        {"density_ratio", ratio}, {"start", 10}, {"end", length - 5}};
  };
  const bar_run flat = run_bar(graded(1.0), test::test_seed());
  const bar_run steep = run_bar(graded(6.0), hash_combine(test::test_seed(), 1));
  // Share of the extracted light that leaves over the far half (binomial given the extracted
  // count).
  const double q1 = flat.far_half / flat.front, q2 = steep.far_half / steep.front;
  const double sigma =
      std::hypot(test::binomial_sigma(q1, flat.front), test::binomial_sigma(q2, steep.front));
  std::printf(
      "  far-half share of the output: ratio 1 %.4f, ratio 6 %.4f (+- %.4f); extracted %.4f, "
      "%.4f\n",
      q1, q2, sigma, flat.front / flat.n, steep.front / steep.n);
  EXPECT_GT(q2 - q1, test::z_bound_one_sided() * sigma);
  EXPECT_TRUE(flat.closes && steep.closes);
}

TEST(perforated_extraction, explicit_positions_are_used_as_given) {
  const json holes = {
      {"distribution", "list"},
      {"diameter", 2},
      {"depth", 1.5},
      {"positions", {{{"z", 150}}, {{"z", 40}, {"diameter", 4}}, {{"z", 90}, {"depth", 3}}}}};
  const bar_run r = run_bar(holes, test::test_seed());
  const json& h = r.derived["holes"];
  ASSERT_EQ(h.size(), 3u);  // sorted along the guide
  EXPECT_EQ(h[0], json({{"z", 40.0}, {"diameter", 4.0}, {"depth", 1.5}}));
  EXPECT_EQ(h[1], json({{"z", 90.0}, {"diameter", 2.0}, {"depth", 3.0}}));
  EXPECT_EQ(h[2], json({{"z", 150.0}, {"diameter", 2.0}, {"depth", 1.5}}));
  EXPECT_TRUE(r.derived["parts"].contains("bar.back_reflector"));
  EXPECT_TRUE(r.closes);
  EXPECT_GT(r.front, 0.0);
}

}  // namespace
}  // namespace lg
