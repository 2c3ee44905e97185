// The pass loop every integrator shares: passes until the pass budget, the time limit or the
// target error is reached or the run is cancelled, with progress and checkpoints.
// Internal to core/integrators.
#pragma once

#include <chrono>
#include <cmath>
#include <string>

#include "core/integrator.h"

namespace lg {

struct pass_loop_result {
  int passes_done = 0;
  bool complete = true;
  std::string stopped_by;
};

// step(p) runs pass p; worst() is the largest relative error bound over every mean the run
// reports (NaN while undefined); snapshot(passes_done) the state for a checkpoint. The target
// error is checked after complete rounds of `round` passes (every replicate equally full).
template <class step_fn, class worst_fn, class snapshot_fn>
pass_loop_result run_pass_loop(int first_pass, int max_passes, int round, const solver_settings& st,
                               const run_control& c, step_fn&& step, worst_fn&& worst,
                               snapshot_fn&& snapshot) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  pass_loop_result r;
  int p = first_pass;
  const auto cancelled = [&] { return c.cancel && c.cancel->load(); };
  const auto checkpoint = [&](int done) {
    if (c.checkpoint) c.checkpoint(snapshot(done), done);
  };
  r.stopped_by = "passes";
  for (;;) {
    if (max_passes > 0 && p >= max_passes) break;
    if (cancelled()) {
      checkpoint(p);
      r.complete = false;
      r.stopped_by = "interrupt";
      break;
    }
    step(p);
    ++p;
    const double t = elapsed();
    double fraction = max_passes > 0 ? double(p) / max_passes : 0.0;
    bool done = false;
    if (st.time_limit_s > 0.0) {
      fraction = std::max(fraction, t / st.time_limit_s);
      if (t >= st.time_limit_s) done = true, r.stopped_by = "time_limit_s";
    }
    if (st.target_error > 0.0 && p % round == 0 && p >= 2 * round) {
      const double w = worst();
      if (std::isfinite(w)) {
        fraction = std::max(fraction, std::min(1.0, (st.target_error / w) * (st.target_error / w)));
        if (w <= st.target_error) done = true, r.stopped_by = "target_error";
      }
    }
    if (c.progress) c.progress({p, max_passes, std::min(1.0, fraction)});
    if (done) break;
    if (c.checkpoint_every > 0 && p % c.checkpoint_every == 0 && (max_passes == 0 || p < max_passes))
      checkpoint(p);
  }
  r.passes_done = p;
  return r;
}

}  // namespace lg
