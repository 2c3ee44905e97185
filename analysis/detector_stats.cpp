#include "analysis/detector_stats.h"

#include <algorithm>
#include <cmath>

#include "core/replicate_stats.h"

namespace lg {

estimate batch_estimate(const std::vector<uint64_t>& counts, const std::vector<uint64_t>& photons,
                        double total_flux, double scale, double confidence) {
  uint64_t n_total = 0, c_total = 0;
  std::vector<double> x;
  for (size_t b = 0; b < counts.size(); ++b) {
    n_total += photons[b];
    c_total += counts[b];
    if (photons[b] > 0) x.push_back(double(counts[b]) * total_flux / double(photons[b]) * scale);
  }
  estimate e;
  if (n_total == 0) return e;
  e.value = double(c_total) * total_flux / double(n_total) * scale;
  if (x.size() >= 2) {
    double mean = 0.0;
    for (double v : x) mean += v;
    mean /= double(x.size());
    double ss = 0.0;
    for (double v : x) ss += (v - mean) * (v - mean);
    e.stderr_ = std::sqrt(ss / (double(x.size()) * double(x.size() - 1)));
    e.error = student_t_quantile(0.5 + 0.5 * confidence, int(x.size()) - 1) * e.stderr_;
  }
  return e;
}

detector_stats reduce_detector(const irradiance_detector& d, const detector_counts& c,
                               const trace_result& r, double total_flux_lm, double confidence) {
  detector_stats s;
  s.id = d.id;
  const int B = c.batches;
  std::vector<uint64_t> per_batch(B, 0);
  for (int b = 0; b < B; ++b)
    for (int k = 0; k < c.cells; ++k) per_batch[b] += c.counts[size_t(b) * c.cells + k];
  s.flux_lm = batch_estimate(per_batch, r.batch_photons, total_flux_lm, 1.0, confidence);
  s.efficiency = {s.flux_lm.value / total_flux_lm, s.flux_lm.stderr_ / total_flux_lm, 0.0,
                  s.flux_lm.error / total_flux_lm};

  s.cell_lux.resize(c.cells);
  std::vector<uint64_t> cell_batches(B);
  double sum = 0.0;
  s.min_lux = HUGE_VAL;
  s.max_lux = -HUGE_VAL;
  int defined = 0;
  for (int k = 0; k < c.cells; ++k) {
    if (!(d.cell_area_mm2(k) > 0.0)) {  // a receiver's cell without faces: no illuminance
      s.cell_lux[k] = undefined_cell();
      continue;
    }
    for (int b = 0; b < B; ++b) cell_batches[b] = c.counts[size_t(b) * c.cells + k];
    s.cell_lux[k] = batch_estimate(cell_batches, r.batch_photons, total_flux_lm, d.lux_per_lm(k), confidence);
    sum += s.cell_lux[k].value;
    s.min_lux = std::min(s.min_lux, s.cell_lux[k].value);
    s.max_lux = std::max(s.max_lux, s.cell_lux[k].value);
    ++defined;
  }
  s.mean_lux = defined ? sum / defined : 0.0;
  if (!defined) s.min_lux = s.max_lux = 0.0;
  return s;
}

detector_stats detector_from_cells(const std::string& id, std::vector<estimate> cells,
                                   estimate flux, double total_flux_lm, const irradiance_detector* d) {
  detector_stats s;
  s.id = id;
  s.flux_lm = flux;
  s.efficiency = {flux.value / total_flux_lm, flux.stderr_ / total_flux_lm, flux.bias / total_flux_lm,
                  flux.error / total_flux_lm};
  s.cell_lux = std::move(cells);
  if (s.cell_lux.empty()) return s;
  s.min_lux = HUGE_VAL;
  s.max_lux = -HUGE_VAL;
  double sum = 0.0;
  size_t defined = 0;
  for (size_t k = 0; k < s.cell_lux.size(); ++k) {
    const estimate& e = s.cell_lux[k];
    if (d && !(d->cell_area_mm2(int(k)) > 0.0)) {  // a receiver's cell without faces
      s.cell_lux[k] = undefined_cell();
      continue;
    }
    sum += e.value;
    s.min_lux = std::min(s.min_lux, e.value);
    s.max_lux = std::max(s.max_lux, e.value);
    ++defined;
  }
  s.mean_lux = defined ? sum / double(defined) : 0.0;
  if (!defined) s.min_lux = s.max_lux = 0.0;
  return s;
}

}  // namespace lg
