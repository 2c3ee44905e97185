// The estimation points of a scene in one index space: detector cells first (detector by
// detector, row-major), then camera and meter pixels. Integrators keep one replicate_stats
// quantity per point; this turns them into the result grids, image means and detector fluxes.
// Internal to core/integrators.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/integrator.h"
#include "core/primary_guide.h"
#include "core/replicate_stats.h"

namespace lg {

struct point_ref {
  bool camera = false;
  size_t index = 0;  // detector or camera index
  int local = 0;     // cell or pixel
};

class point_layout {
 public:
  explicit point_layout(const scene& s) : s_(s) {
    for (const auto& d : s.detectors()) {
      offsets_.push_back(points_);
      points_ += size_t(d.cell_count());
    }
    detector_points_ = points_;
    for (const auto& c : s.cameras()) {
      offsets_.push_back(points_);
      points_ += size_t(c.pixel_count());
    }
    offsets_.push_back(points_);
  }

  size_t points() const { return points_; }
  // The camera pixels (after the detector cells) as images, for core/primary_guide.h; none
  // when no camera has a lens (only lens samples are guided).
  std::vector<primary_guide::image> camera_images() const {
    std::vector<primary_guide::image> out;
    bool lens = false;
    for (const auto& c : s_.cameras()) {
      out.push_back({c.width, c.height});
      lens = lens || c.aperture_radius_mm > 0.0;
    }
    return lens ? out : std::vector<primary_guide::image>{};
  }
  size_t detector_points() const { return detector_points_; }
  size_t detector_offset(size_t d) const { return offsets_[d]; }
  size_t camera_offset(size_t c) const { return offsets_[s_.detectors().size() + c]; }

  point_ref locate(size_t k) const {
    const size_t nd = s_.detectors().size();
    size_t g = 0;
    while (g + 1 < offsets_.size() && k >= offsets_[g + 1]) ++g;
    return g < nd ? point_ref{false, g, int(k - offsets_[g])}
                  : point_ref{true, g - nd, int(k - offsets_[g])};
  }

  // Detector flux (lm) from cells in lux.
  estimate flux(const replicate_stats& st, size_t d, double confidence) const {
    const irradiance_detector& det = s_.detectors()[d];
    return to_estimate(st.combination(offsets_[d], offsets_[d + 1],
                                      [&](size_t k) { return det.cell_area_mm2(int(k - offsets_[d])) * 1e-6; },
                                      confidence));
  }
  estimate mean(const replicate_stats& st, size_t group, double confidence) const {
    const double n = double(offsets_[group + 1] - offsets_[group]);
    return to_estimate(st.combination(offsets_[group], offsets_[group + 1],
                                      [&](size_t) { return 1.0 / n; }, confidence));
  }

  image_estimate image(const replicate_stats& st, size_t group, int w, int h, double confidence) const {
    image_estimate img;
    img.width = w;
    img.height = h;
    for (size_t k = offsets_[group]; k < offsets_[group + 1]; ++k)
      img.pixels.push_back(to_estimate(st.summary(k, confidence)));
    img.mean = mean(st, group, confidence);
    return img;
  }

  // Fills out.detectors and out.cameras from per-point statistics.
  void summarize(const replicate_stats& st, double confidence, const std::string& estimator,
                 solver_output& out) const {
    const size_t nd = s_.detectors().size();
    for (size_t d = 0; d < nd; ++d) {
      const auto& det = s_.detectors()[d];
      detector_estimate e;
      e.estimator = estimator;
      e.cells = image(st, d, det.nx, det.ny, confidence);
      e.flux_lm = flux(st, d, confidence);
      out.detectors.push_back(std::move(e));
    }
    for (size_t c = 0; c < s_.cameras().size(); ++c) {
      const auto& cam = s_.cameras()[c];
      out.cameras.push_back(image(st, nd + c, cam.width, cam.height, confidence));
    }
  }

  // The largest error bound relative to its value over every camera mean and detector flux
  // (what target_error must bring down); infinite while some value is zero or undefined.
  double worst_relative_error(const replicate_stats& st, double confidence) const {
    double worst = 0.0;
    const size_t nd = s_.detectors().size();
    for (size_t g = 0; g + 1 < offsets_.size(); ++g) {
      const estimate e = g < nd ? flux(st, g, confidence) : mean(st, g, confidence);
      if (!(std::abs(e.value) > 0.0) || !std::isfinite(e.error)) return HUGE_VAL;
      worst = std::max(worst, e.error / std::abs(e.value));
    }
    return worst;
  }

  static estimate to_estimate(const estimate_summary& s) { return {s.value, s.stderr_, s.bias, s.error}; }

 private:
  const scene& s_;
  size_t points_ = 0, detector_points_ = 0;
  std::vector<size_t> offsets_;  // per detector, then per camera, then the end
};

}  // namespace lg
