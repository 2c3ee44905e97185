// Results are a pure function of (scene, photons, seed): identical for any thread count and
// any run, and different for different seeds.
#include <gtest/gtest.h>

#include "core/photon_tracer.h"
#include "core/scene.h"
#include "core/shapes.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

// A scene that uses every random decision: Lambertian and partly diffuse walls, a dielectric
// with bulk absorption, two sources, an absorbing and a virtual detector.
void build(scene& s) {
  const int white = s.add_material("white", make_lambertian(0.8));
  const int dusty = s.add_material("dusty", make_mirror(0.9, 0.3));
  const int glass = s.add_material("glass", make_dielectric(1.49, 0.01));
  triangle_mesh box = make_box(vec3::Zero(), vec3(60.0, 60.0, 60.0));
  box.face_role.assign(box.triangles.size(), 0);
  for (size_t f = 0; f < 4; ++f) box.face_role[f] = box.role_index("floor");  // z faces
  box.triangles.resize(10);  // drop the +x face so that some light escapes
  box.face_role.resize(10);
  s.add_object({"room", box, {white, dusty}, -1});
  s.add_object({"block", make_box(vec3(5.0, -3.0, 0.0), vec3(20.0, 10.0, 15.0)), {glass}, glass});
  irradiance_detector d;
  d.id = "sensor";
  d.center = vec3(0.0, 0.0, -25.0);
  d.width = d.height = 40.0;
  d.nx = d.ny = 10;
  s.add_detector(d);
  d.id = "virtual";
  d.center = vec3(0.0, 0.0, 20.0);
  d.normal = -vec3::UnitZ();
  d.absorbing = false;
  s.add_detector(d);
  s.add_source(make_point_source(3.0, vec3(-10.0, 10.0, 10.0)));
  s.add_source(make_lambertian_disc(1.0, vec3(5.0, -3.0, 0.0), vec3(1.0, 1.0, 0.0), 2.0));
  s.commit();
}

trace_result run(const scene& s, int threads, uint64_t seed) {
  trace_settings st;
  st.photons = 200'003;  // not a multiple of the 1024-photon chunks or the batch count
  st.seed = seed;
  st.threads = threads;
  st.batches = 16;
  return trace_photons(s, st);
}

void expect_identical(const trace_result& a, const trace_result& b) {
  EXPECT_EQ(a.ledger.emitted, b.ledger.emitted);
  EXPECT_EQ(a.ledger.detected, b.ledger.detected);
  EXPECT_EQ(a.ledger.escaped, b.ledger.escaped);
  EXPECT_EQ(a.ledger.terminated, b.ledger.terminated);
  EXPECT_EQ(a.ledger.absorbed_surface, b.ledger.absorbed_surface);
  EXPECT_EQ(a.ledger.absorbed_bulk, b.ledger.absorbed_bulk);
  EXPECT_EQ(a.ledger.absorbed_detector_back, b.ledger.absorbed_detector_back);
  EXPECT_EQ(a.batch_photons, b.batch_photons);
  EXPECT_EQ(a.segments, b.segments);
  ASSERT_EQ(a.detectors.size(), b.detectors.size());
  for (size_t d = 0; d < a.detectors.size(); ++d)
    EXPECT_EQ(a.detectors[d].counts, b.detectors[d].counts);
  EXPECT_EQ(a.photon_flux_lm, b.photon_flux_lm);
}

TEST(determinism, thread_count_and_repetition_do_not_change_results) {
  scene s;
  build(s);
  const uint64_t seed = test::test_seed();
  const trace_result one = run(s, 1, seed), two = run(s, 2, seed), again = run(s, 2, seed);
  // Thread counts that do not divide the batches or the work evenly.
  const trace_result three = run(s, 3, seed), seven = run(s, 7, seed);
  EXPECT_TRUE(one.ledger.closes());
  // Every channel is used, so the comparison is not vacuous.
  EXPECT_GT(one.ledger.detected, 0u);
  EXPECT_GT(one.ledger.escaped, 0u);
  EXPECT_GT(one.ledger.absorbed_bulk[0], 0u);
  EXPECT_GT(one.detectors[1].total(), 0u);
  expect_identical(one, two);
  expect_identical(two, again);
  expect_identical(one, three);
  expect_identical(one, seven);
  // Photon i goes to batch i % batches.
  for (int b = 0; b < 16; ++b) EXPECT_EQ(one.batch_photons[b], 200'003u / 16 + (b < 200'003 % 16));
}

TEST(determinism, different_seeds_give_different_counts) {
  scene s;
  build(s);
  const uint64_t seed = test::test_seed();
  const trace_result a = run(s, 2, seed), b = run(s, 2, seed + 1);
  EXPECT_TRUE(b.ledger.closes());
  EXPECT_NE(a.detectors[0].counts, b.detectors[0].counts);
  EXPECT_NE(a.ledger.detected, b.ledger.detected);
  // ... but statistically compatible: detected fraction within a two-sample binomial bound.
  const double n = double(a.ledger.emitted);
  const double p = 0.5 * (a.ledger.detected + b.ledger.detected) / n;
  EXPECT_LE(std::abs(double(a.ledger.detected) - double(b.ledger.detected)) / n,
            test::z_bound(1) * std::sqrt(2.0 * p * (1 - p) / n));
}

TEST(determinism, cancellation_stops_early_and_still_closes) {
  scene s;
  build(s);
  // Cancelled mid-run (at the first progress report, after some photons are done), not before the
  // first photon: a ledger of 0 = 0 would close trivially.
  std::atomic<bool> cancel{false};
  trace_settings st;
  st.photons = 200'000'000;
  st.threads = 2;
  st.cancel = &cancel;
  uint64_t seen = 0;
  st.progress = [&](uint64_t done, uint64_t) {
    if (done > 0 && !cancel) seen = done, cancel = true;
  };
  const trace_result r = trace_photons(s, st);
  EXPECT_FALSE(r.complete);
  ASSERT_GT(seen, 0u) << "no progress report before the end";
  EXPECT_GE(r.ledger.emitted, seen);
  EXPECT_LT(r.ledger.emitted, st.photons / 10) << "did not stop promptly";
  EXPECT_TRUE(r.ledger.closes());
  EXPECT_GT(r.ledger.detected, 0u);
  EXPECT_GT(r.ledger.escaped, 0u);
  uint64_t in_detectors = 0;
  for (const auto& d : r.detectors) in_detectors += d.total();
  EXPECT_GT(in_detectors, 0u);
  // The flux per photon refers to the photons actually traced, so a partial run is unbiased.
  EXPECT_DOUBLE_EQ(r.photon_flux_lm, s.total_flux_lm() / double(r.ledger.emitted));
  uint64_t in_batches = 0;
  for (uint64_t b : r.batch_photons) in_batches += b;
  EXPECT_EQ(in_batches, r.ledger.emitted);
}

}  // namespace
}  // namespace lg
