// Luminance from forward rays (issue 22, item 4): detector cells that also count the photons
// arriving within a cone, and luminance meters read from the photons through their apertures.
// A Lambertian emitter of exitance M reads Le = M / pi in every cell (plane, cylinder; normal
// and oblique cones); light through a lossless PMMA slab leaves its far face with
// Le (1 - R) / (1 + R) about the normal (DESIGN.md); a meter over an emitter reads Le; the
// meters over the bundled edge-lit panel agree with the default method's eye paths. Cells are
// judged together (chi-square against the exact value with their batch errors), not one by one.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "analysis/detector_stats.h"
#include "core/cone_etendue.h"
#include "core/integrator.h"
#include "core/photon_tracer.h"
#include "lightguide/design.h"
#include "tests/lightguide/mc_stats.h"

namespace lg {
namespace {

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

design load(const json& spec) { return load_design_from_text(spec.dump(), "spec.json", "."); }

// Sum over cells of ((L - exact) / stderr)^2 against the chi-square bound for that many cells
// (Wilson-Hilferty), the family false-alarm rate split over `tests`.
void expect_cells_read(const std::vector<estimate>& cells, double exact, const std::string& what, int tests) {
  double chi2 = 0.0;
  int n = 0;
  for (const estimate& e : cells) {
    if (!std::isfinite(e.value)) continue;
    ASSERT_GT(e.stderr_, 0.0) << what;
    chi2 += std::pow((e.value - exact) / e.stderr_, 2);
    ++n;
  }
  ASSERT_GT(n, 0) << what;
  const double z = test::z_bound_one_sided(tests), k = double(n);
  const double bound = k * std::pow(1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k)), 3);
  EXPECT_LE(chi2, bound) << what << ": " << n << " cells, exact " << exact << ", first cell "
                         << cells[0].value << " +- " << cells[0].stderr_;
}

std::vector<estimate> luminance_cells(const design& d, size_t detector, uint64_t photons, uint64_t seed) {
  trace_settings t;
  t.photons = photons;
  t.seed = seed;
  t.batches = 32;
  const trace_result r = trace_photons(*d.scn, t);
  return reduce_luminance(d.scn->detectors()[detector], r.luminance[detector], r.batch_photons,
                          d.scn->total_flux_lm());
}

TEST(forward_luminance, a_lambertian_emitter_reads_its_luminance_in_every_cell) {
  // 100 lm from a 200 x 200 mm Lambertian rectangle: Le = 100 / (pi 0.04 m^2).
  const double le = 100.0 / (pi * 0.04);
  const json plane = {{"id", "p"}, {"type", "irradiance_plane"}, {"center", {0, 0, 1}}, {"normal", {0, 0, -1}},
                      {"size", {40, 40}}, {"cells", {4, 4}}, {"absorbing", false},
                      {"luminance", {{"direction", "normal"}, {"half_angle_deg", 20}}}};
  json oblique = plane;
  oblique["id"] = "q";
  oblique["center"] = {0, 0, 2};
  oblique["luminance"] = {{"direction", {0.5, 0.0, -0.8660254}}, {"half_angle_deg", 10}};
  const json spec = {{"name", "emitter"},
                     {"geometry", json::array()},
                     {"sources", {{{"type", "lambertian_rect"}, {"flux_lm", 100}, {"center", {0, 0, 0}},
                                   {"normal", {0, 0, 1}}, {"size", {200, 200}}}}},
                     {"detectors", {plane, oblique}},
                     {"solver", {{"method", "forward"}, {"photons", 1000}}}};
  const design d = load(spec);
  const uint64_t seed = test::test_seed() >> 1;
  expect_cells_read(luminance_cells(d, 0, 3'000'000, seed), le, "normal cone", 3);
  expect_cells_read(luminance_cells(d, 1, 3'000'000, seed + 1), le, "oblique cone", 3);

  // A cylinder around an emitting cylinder (Lambertian outwards), looking in along its normal.
  const double r0 = 5.0, length = 40.0;
  const double le_cyl = 10.0 / (pi * 2.0 * pi * r0 * length * 1e-6 * std::cos(0.0));
  const json cyl = {{"name", "emitting rod"},
                    {"materials", {{"black", {{"type", "absorber"}}}}},
                    {"geometry", {{{"id", "rod"}, {"type", "cylinder"}, {"material", "black"}, {"base", {0, 0, 0}},
                                   {"axis", {0, 0, 1}}, {"radius", r0}, {"length", length}, {"segments", 256}}}},
                    {"sources", {{{"type", "surface"}, {"geometry", "rod"}, {"role", "side"}, {"flux_lm", 10}}}},
                    {"detectors", {{{"id", "c"}, {"type", "cylinder_surface"}, {"base", {0, 0, 15}}, {"axis", {0, 0, 1}},
                                    {"length", 10}, {"radius", 6}, {"cells", {2, 8}}, {"absorbing", false},
                                    {"luminance", {{"direction", "normal"}, {"half_angle_deg", 15}}}}}},
                    {"solver", {{"method", "forward"}, {"photons", 1000}}}};
  const design dc = load(cyl);
  // The emitting facets (256 flat ones) have a little less area than the smooth side.
  const double facet_area = 256 * 2.0 * r0 * std::sin(pi / 256) * length * 1e-6;
  expect_cells_read(luminance_cells(dc, 0, 3'000'000, seed + 2), 10.0 / (pi * facet_area), "cylinder", 3);
  (void)le_cyl;
}

TEST(forward_luminance, light_leaves_a_lossless_slab_with_the_slab_transmittance) {
  // DESIGN.md: a lossless slab transmits (1 - R) / (1 + R) at normal incidence (incoherent
  // multiple reflections); radiance is conserved through it otherwise, so a receiver on the far
  // face reads Le (1 - R) / (1 + R) within a small cone about the normal.
  const double n = 1.49, R = std::pow((n - 1) / (n + 1), 2), le = 100.0 / (pi * 0.04);
  // A round slab (a PMMA disc 2 mm thick) over the emitter: a receiver on its top face, and a
  // virtual plane on that face too.
  const json spec = {
      {"name", "slab"},
      {"materials", {{"pmma", {{"type", "dielectric"}, {"ior", n}}}}},
      {"geometry", {{{"id", "slab"}, {"type", "cylinder"}, {"material", "pmma"}, {"base", {0, 0, 1}}, {"axis", {0, 0, 1}},
                     {"radius", 20}, {"length", 2}, {"segments", 128}}}},
      {"sources", {{{"type", "lambertian_rect"}, {"flux_lm", 100}, {"center", {0, 0, 0}}, {"normal", {0, 0, 1}},
                    {"size", {200, 200}}}}},
      {"detectors",
       {{{"id", "top"}, {"type", "surface_receiver"}, {"on", "slab/top_cap"}, {"measure", "exiting"},
         {"cells", {3, 3}}, {"luminance", {{"direction", "normal"}, {"half_angle_deg", 10}}}},
        {{"id", "plane"}, {"type", "irradiance_plane"}, {"center", {0, 0, 3}}, {"normal", {0, 0, -1}},
         {"size", {20, 20}}, {"cells", {3, 3}}, {"absorbing", false},
         {"luminance", {{"direction", "normal"}, {"half_angle_deg", 10}}}}}},
      {"solver", {{"method", "forward"}, {"photons", 1000}}}};
  const design d = load(spec);
  // Within 10 degrees of the normal T varies by under 1e-4 of itself (Fresnel): negligible.
  const uint64_t seed = test::test_seed() >> 1;
  expect_cells_read(luminance_cells(d, 0, 4'000'000, seed), le * (1 - R) / (1 + R), "receiver on the slab", 2);
  expect_cells_read(luminance_cells(d, 1, 4'000'000, seed + 1), le * (1 - R) / (1 + R), "plane on the slab", 2);
}

TEST(forward_luminance, a_meter_over_an_emitter_reads_its_luminance) {
  const double le = 100.0 / (pi * 0.04);
  const json spec = {{"name", "meter"},
                     {"geometry", json::array()},
                     {"sources", {{{"type", "lambertian_rect"}, {"flux_lm", 100}, {"center", {0, 0, 0}},
                                   {"normal", {0, 0, 1}}, {"size", {200, 200}}}}},
                     {"detectors", {{{"id", "m"}, {"type", "luminance_meter"}, {"position", {0, 0, 20}},
                                     {"direction", {0.3, 0, -1}}, {"half_angle_deg", 15}, {"aperture_radius_mm", 10}}}},
                     {"solver", {{"method", "forward"}, {"photons", 4'000'000}, {"seed", test::test_seed() >> 1}}}};
  const design d = load(spec);
  const solver_output out = run_solver(*d.scn, d.solver);
  ASSERT_EQ(out.cameras.size(), 1u);
  const estimate& m = out.cameras[0].mean;
  EXPECT_LE(std::abs(m.value - le), test::z_bound() * m.stderr_) << m.value << " +- " << m.stderr_ << " vs " << le;
  EXPECT_LT(m.stderr_, 0.05 * le);
  // Without an aperture the meter is a point: only eye paths see it.
  json point = spec;
  point["detectors"][0].erase("aperture_radius_mm");
  std::string e;
  try {
    load(point);
  } catch (const spec_error& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("/detectors/0/aperture_radius_mm: method 'forward' counts the photons"), std::string::npos) << e;
}

TEST(forward_luminance, panel_meters_agree_with_eye_paths) {
  // The bundled edge-lit panel with three meters along it, read from forward rays and by the
  // default method's eye paths.
  json spec = json::parse(read_text_file(std::string(LIGHTGUIDE_EXAMPLES) + "/led_panel_dots.json"));
  spec["detectors"] = json::array();
  for (int i = 0; i < 3; ++i)
    spec["detectors"].push_back({{"id", "m" + std::to_string(i)}, {"type", "luminance_meter"},
                                 {"position", {0, 20, 30 + 70 * i}}, {"direction", {0, -1, 0}},
                                 {"half_angle_deg", 12}, {"aperture_radius_mm", 6}});
  const uint64_t seed = test::test_seed() >> 1;
  json f = spec;
  f["solver"] = {{"method", "forward"}, {"photons", 3'000'000}, {"seed", seed}};
  json a = spec;
  a["solver"] = {{"method", "auto"}, {"passes", 48}, {"seed", seed + 1}};
  const std::string base = std::string(LIGHTGUIDE_EXAMPLES);
  const design df = load_design_from_text(f.dump(), base + "/f.json", base);
  const design da = load_design_from_text(a.dump(), base + "/a.json", base);
  const solver_output of = run_solver(*df.scn, df.solver), oa = run_solver(*da.scn, da.solver);
  for (int i = 0; i < 3; ++i) {
    const estimate &x = of.cameras[size_t(i)].mean, &y = oa.cameras[size_t(i)].mean;
    const double bound = test::z_bound(3) * std::hypot(x.stderr_, y.stderr_) + std::abs(y.bias);
    EXPECT_LE(std::abs(x.value - y.value), bound) << "meter " << i << ": forward " << x.value << " +- " << x.stderr_
                                                  << ", auto " << y.value << " +- " << y.stderr_;
    EXPECT_GT(x.value, 0.0);
  }
}

}  // namespace
}  // namespace lg
