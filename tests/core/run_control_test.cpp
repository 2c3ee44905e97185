// Run control and the eye-path settings README promises (core/integrators/pass_loop.h,
// core/integrator.h): time_limit_s stops after the pass that crosses it, periodic checkpoints
// of a run that is not stopped come every N passes and resume to the uninterrupted result,
// max_depth bounds the vertices of an eye path, and samples_per_pass draws new samples of the
// same stratified sequence rather than reusing them.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "core/integrator.h"
#include "core/shapes.h"
#include "tests/core/solver_util.h"

namespace lg {
namespace {

luminance_camera camera(int n) {
  luminance_camera c;
  c.id = "cam";
  c.position = vec3::Zero();
  c.look_at = {1, 0.3, 0.2};
  c.up = vec3::UnitZ();
  c.fov_deg = 60.0;
  c.width = c.height = n;
  return c;
}

// A sphere of radius 100 mm emitting `flux` inward, walls of the given material, a camera at
// the centre. Returns the emitted luminance Le (cd/m^2).
double make_furnace(scene& s, std::unique_ptr<material> wall, int pixels, double flux = 100.0) {
  const int m = s.add_material("wall", std::move(wall));
  triangle_mesh sphere = make_sphere(vec3::Zero(), 100.0, 48);
  const double area = surface_area(sphere);
  const int obj = s.add_object({"sphere", sphere, {m}, -1});
  s.add_surface_emitter(obj, -1, false, flux);
  s.add_camera(camera(pixels));
  s.commit();
  return flux / (area * 1e-6) / pi;
}

// Two runs of one scene and settings gave the same result, bit for bit.
void expect_same(const solver_output& a, const solver_output& b, const std::string& what,
                 bool segments = true) {
  EXPECT_EQ(a.passes_done, b.passes_done) << what;
  if (segments) {
    EXPECT_EQ(a.eye_segments, b.eye_segments) << what;
  }
  ASSERT_EQ(a.cameras.size(), b.cameras.size()) << what;
  for (size_t c = 0; c < a.cameras.size(); ++c) {
    ASSERT_EQ(a.cameras[c].pixels.size(), b.cameras[c].pixels.size()) << what;
    for (size_t k = 0; k < a.cameras[c].pixels.size(); ++k) {
      EXPECT_EQ(a.cameras[c].pixels[k].value, b.cameras[c].pixels[k].value) << what << " pixel " << k;
      EXPECT_EQ(a.cameras[c].pixels[k].stderr_, b.cameras[c].pixels[k].stderr_) << what << " pixel " << k;
      EXPECT_EQ(a.cameras[c].pixels[k].bias, b.cameras[c].pixels[k].bias) << what << " pixel " << k;
    }
    EXPECT_EQ(a.cameras[c].mean.value, b.cameras[c].mean.value) << what;
    EXPECT_EQ(a.cameras[c].mean.error, b.cameras[c].mean.error) << what;
  }
}

// --- time_limit_s ---------------------------------------------------------------------------------

// An open-ended run (passes 0), or one with a pass budget it cannot reach, stops at the time
// limit after the first pass that ends past it: the progress of every earlier pass reports a
// fraction t / limit below 1, the last one 1, and the estimates are those of the passes done. A
// watchdog cancels the run after 20x the limit, so a limit that never stops it fails here
// (stopped by "interrupt") instead of hanging.
TEST(run_control, time_limit_stops_an_open_ended_path_run) {
  scene s;
  make_furnace(s, make_lambertian(0.5), 4);
  const double limit = 0.2;
  for (const int passes : {0, 1 << 30}) {
    solver_settings st = test::solver(solver_method::path, passes, 0);
    st.time_limit_s = limit;
    std::atomic<bool> cancel{false};
    std::vector<progress_info> seen;
    const auto start = std::chrono::steady_clock::now();
    run_control c;
    c.cancel = &cancel;
    c.progress = [&](const progress_info& p) {
      seen.push_back(p);
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > 20.0 * limit)
        cancel = true;
    };
    const solver_output r = run_solver(s, st, c);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("  passes %d: %d passes in %.3f s (wall %.3f s), stopped by %s\n", passes, r.passes_done,
                r.seconds, wall, r.stopped_by.c_str());
    ASSERT_EQ(r.stopped_by, "time_limit_s") << "passes " << passes;
    EXPECT_TRUE(r.complete);
    ASSERT_GE(r.passes_done, 1);
    EXPECT_GE(r.seconds, limit);
    ASSERT_EQ(seen.size(), size_t(r.passes_done));
    for (size_t i = 0; i + 1 < seen.size(); ++i) {
      EXPECT_EQ(seen[i].passes_done, int(i) + 1);
      EXPECT_LT(seen[i].fraction, 1.0) << "pass " << i + 1 << " ended past the limit but the run went on";
    }
    EXPECT_EQ(seen.back().fraction, 1.0);
    EXPECT_EQ(seen.back().passes_total, passes);
    EXPECT_LT(wall, 20.0 * limit);
    // The estimates are those of the passes done: a run with that pass budget gives them.
    solver_settings fixed = st;
    fixed.passes = r.passes_done;
    fixed.time_limit_s = 0.0;
    expect_same(run_solver(s, fixed), r, "time-limited run against its passes");
  }
  // A pass budget met first stops the run by passes.
  solver_settings st = test::solver(solver_method::path, 3, 0);
  st.time_limit_s = 100.0;
  const solver_output r = run_solver(s, st);
  EXPECT_EQ(r.stopped_by, "passes");
  EXPECT_EQ(r.passes_done, 3);
}

// --- Periodic checkpoints -----------------------------------------------------------------------

// checkpoint_every = 2 on a 6-pass run that nobody stops: the state after passes 2 and 4 (not
// after the last pass, which ends the run). Either state, restored in a fresh integrator and
// run to the end, gives exactly the uninterrupted result.
TEST(run_control, periodic_checkpoints_of_an_unstopped_run_resume_exactly) {
  scene s;
  make_furnace(s, make_lambertian(0.5), 4);
  for (const solver_method m : {solver_method::path, solver_method::sppm, solver_method::automatic}) {
    solver_settings st = test::solver(m, 6, m == solver_method::path ? 0 : 4000);
    st.replicates = 2;
    const std::string what = method_name(m);
    std::vector<std::pair<int, std::string>> saved;
    run_control c;
    c.checkpoint_every = 2;
    c.checkpoint = [&](const std::string& state, int done) { saved.emplace_back(done, state); };
    const solver_output whole = make_integrator(s, st)->run(c);
    EXPECT_EQ(whole.stopped_by, "passes") << what;
    EXPECT_TRUE(whole.complete) << what;
    ASSERT_EQ(saved.size(), 2u) << what << ": checkpoints after passes 2 and 4 only";
    EXPECT_EQ(saved[0].first, 2) << what;
    EXPECT_EQ(saved[1].first, 4) << what;
    EXPECT_NE(saved[0].second, saved[1].second) << what;
    for (const auto& [done, state] : saved) {
      auto resumed = make_integrator(s, st);
      resumed->restore(state);
      int calls = 0;
      run_control rc;
      rc.checkpoint_every = 2;
      rc.checkpoint = [&](const std::string&, int d) {
        ++calls;
        EXPECT_EQ(d, 4) << what;
      };
      // Eye segments included: a checkpoint carries those traced since its run started.
      expect_same(resumed->run(rc), whole, what + " resumed after pass " + std::to_string(done));
      EXPECT_EQ(calls, done == 2 ? 1 : 0) << what;
    }
  }
}

// --- max_depth ------------------------------------------------------------------------------------

// In a mirror sphere (R = 0.7, no diffuse part) that emits Le inward, an eye path of D vertices
// collects Le (1 + R + ... + R^(D-1)) = Le (1 - R^D) / (1 - R) exactly: every vertex is one
// deterministic specular reflection, and Russian roulette only starts after the fifth. Each
// sample traces exactly D segments.
TEST(run_control, path_max_depth_bounds_the_vertices_of_an_eye_path) {
  scene s;
  const double R = 0.7;
  const int pixels = 4;
  const double le = make_furnace(s, make_mirror(R, 0.0), pixels);
  for (const int D : {1, 2, 3, 5}) {
    solver_settings st = test::solver(solver_method::path, 4, 0);
    st.max_depth = D;
    st.samples_per_pass = 2;
    const solver_output r = run_solver(s, st);
    const double exact = le * (1.0 - std::pow(R, D)) / (1.0 - R);
    for (const estimate& e : r.cameras[0].pixels)
      EXPECT_NEAR(e.value, exact, 1e-12 * exact) << "max_depth " << D;
    EXPECT_EQ(r.eye_segments, uint64_t(pixels * pixels) * 4u * 2u * uint64_t(D)) << "max_depth " << D;
  }
  // The default (1000) converges to Le / (1 - R); past the fifth vertex roulette adds noise.
  solver_settings st = test::solver(solver_method::path, 16, 0);
  const solver_output r = run_solver(s, st);
  const double exact = le / (1.0 - R);
  const estimate& mean = r.cameras[0].mean;
  std::printf("  max_depth 1000: image mean %.4f vs Le / (1 - R) = %.4f (stderr %.2g)\n", mean.value, exact,
              mean.stderr_);
  EXPECT_NEAR(mean.value, exact, test::t_bound(1, st.replicates) * mean.stderr_ + 1e-12 * exact);
}

// --- samples_per_pass -----------------------------------------------------------------------------

// Pass p of replicate r = p mod R draws samples (p div R) x spp + j, j < spp, of the replicate's
// stratified sequence: 16 passes of 4 samples and 64 passes of 1 use the same samples, so every
// pixel, its error and the ray segments traced agree (up to the order of the sums).
TEST(run_control, path_samples_per_pass_draws_new_samples) {
  scene s;
  make_furnace(s, make_lambertian(0.6), 4);
  const auto run = [&](int passes, int spp) {
    solver_settings st = test::solver(solver_method::path, passes, 0);
    st.samples_per_pass = spp;
    return run_solver(s, st);
  };
  const solver_output a = run(16, 4), b = run(64, 1), c = run(32, 2);
  double spread = 0.0;
  for (const auto* o : {&b, &c}) {
    EXPECT_EQ(o->eye_segments, a.eye_segments);
    ASSERT_EQ(o->cameras[0].pixels.size(), a.cameras[0].pixels.size());
    for (size_t k = 0; k < a.cameras[0].pixels.size(); ++k) {
      const estimate &x = a.cameras[0].pixels[k], &y = o->cameras[0].pixels[k];
      // Means of 8 samples summed in another order: rounding is a few 1e-16 of the value; the
      // stderr comes from differences of such means, so its rounding is relative to the value.
      EXPECT_NEAR(y.value, x.value, 1e-12 * x.value) << "pixel " << k;
      EXPECT_NEAR(y.stderr_, x.stderr_, 1e-12 * x.value) << "pixel " << k;
      spread = std::max(spread, x.stderr_ / x.value);
    }
  }
  // The comparison is not vacuous: the pixels are noisy far beyond the 1e-12 compared.
  EXPECT_GT(spread, 1e-6);
}

}  // namespace
}  // namespace lg
