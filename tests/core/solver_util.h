// Helpers for tests of the integrators (core/integrator.h): settings, and per-pixel bounds.
#pragma once

#include <vector>

#include "core/integrator.h"
#include "core/replicate_stats.h"
#include "tests/core/stats.h"

namespace lg::test {

inline solver_settings solver(solver_method m, int passes, uint64_t photons_per_pass) {
  solver_settings st;
  st.method = m;
  st.passes = passes;
  st.photons_per_pass = photons_per_pass;
  st.photons = uint64_t(passes) * photons_per_pass;
  st.seed = test_seed();
  st.threads = 2;
  return st;
}

// Bonferroni bound for m comparisons of a value against its error estimated from
// `replicates` replicate means (Student t with replicates - 1 degrees of freedom).
inline double t_bound(int m, int replicates) {
  return student_t_quantile(1.0 - false_alarm / (2.0 * m), std::max(1, replicates - 1));
}

inline std::vector<double> values(const image_estimate& img) {
  std::vector<double> v;
  for (const estimate& e : img.pixels) v.push_back(e.value);
  return v;
}
inline std::vector<double> errors(const image_estimate& img) {
  std::vector<double> v;
  for (const estimate& e : img.pixels) v.push_back(e.stderr_);
  return v;
}

}  // namespace lg::test
