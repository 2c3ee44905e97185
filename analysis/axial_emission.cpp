#include "analysis/axial_emission.h"

#include <cmath>

namespace lg {

axial_emission axial_emission_from_counts(const irradiance_detector& d, const detector_counts& c,
                                          const trace_result& r, double total_flux_lm) {
  axial_emission a;
  const double band_m = 1e-3 * d.width / d.nx;
  std::vector<uint64_t> per_batch(size_t(c.batches));
  for (int ix = 0; ix < d.nx; ++ix) {
    for (int b = 0; b < c.batches; ++b) {
      uint64_t n = 0;
      for (int iy = 0; iy < d.ny; ++iy) n += c.counts[size_t(b) * c.cells + size_t(iy) * d.nx + ix];
      per_batch[size_t(b)] = n;
    }
    a.x_mm.push_back(d.cell_x(ix));
    a.lm_per_m.push_back(batch_estimate(per_batch, r.batch_photons, total_flux_lm, 1.0 / band_m));
  }
  return a;
}

axial_emission axial_emission_from_cells(const irradiance_detector& d,
                                         const std::vector<estimate>& cell_lux) {
  axial_emission a;
  const double band_m = 1e-3 * d.width / d.nx;
  for (int ix = 0; ix < d.nx; ++ix) {
    double f = 0.0, var = 0.0;
    for (int iy = 0; iy < d.ny; ++iy) {
      const int k = iy * d.nx + ix;
      const double cell_m2 = 1e-6 * d.cell_area_mm2(k);
      if (!(cell_m2 > 0.0)) continue;  // a receiver's cell without faces
      const estimate& e = cell_lux[size_t(k)];
      f += e.value * cell_m2;
      var += std::pow(e.stderr_ * cell_m2, 2);
    }
    a.x_mm.push_back(d.cell_x(ix));
    a.lm_per_m.push_back({f / band_m, std::sqrt(var) / band_m});
  }
  return a;
}

nlohmann::json to_json(const axial_emission& a) {
  nlohmann::json v = nlohmann::json::array(), e = nlohmann::json::array();
  for (const estimate& x : a.lm_per_m) {
    v.push_back(x.value);
    e.push_back(x.stderr_);
  }
  return {{"x_mm", a.x_mm}, {"lm_per_m", v}, {"stderr_lm_per_m", e}};
}

}  // namespace lg
