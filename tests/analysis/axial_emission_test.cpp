// Axial emission (lm/m) of a cylinder_surface detector around an on-axis isotropic point
// source: each band gets (Phi / 2) [z / sqrt(R^2 + z^2)] over its ends, z from the source.
#include "analysis/axial_emission.h"

#include <gtest/gtest.h>

#include "core/scene.h"
#include "tests/core/stats.h"

namespace lg {
namespace {

TEST(axial_emission, point_source_bands_follow_the_closed_form) {
  irradiance_detector d;
  d.id = "tube";
  d.shape = detector_shape::cylinder;
  d.normal = vec3::UnitZ();
  d.radius = 8.0;
  d.width = 80.0;
  d.height = 2.0 * pi * d.radius;
  d.nx = 8;
  d.ny = 6;
  const double flux = 40.0, zs = 10.0;
  scene s;
  s.add_detector(d);
  s.add_source(make_point_source(flux, zs * vec3::UnitZ()));
  s.commit();
  trace_settings st;
  st.photons = 300'000;
  st.seed = test::test_seed();
  st.threads = 2;
  const trace_result r = trace_photons(s, st);
  const axial_emission a = axial_emission_from_counts(d, r.detectors[0], r, flux);
  ASSERT_EQ(a.x_mm.size(), 8u);
  const double band_m = 1e-3 * d.width / d.nx, z = test::z_bound(d.nx);
  double total = 0.0;
  for (int ix = 0; ix < d.nx; ++ix) {
    const auto g = [&](double x) { return (x - zs) / std::hypot(d.radius, x - zs); };
    const double x0 = -0.5 * d.width + ix * d.width / d.nx, x1 = x0 + d.width / d.nx;
    const double exact = 0.5 * flux * (g(x1) - g(x0)) / band_m;
    const estimate& e = a.lm_per_m[size_t(ix)];
    EXPECT_NEAR(a.x_mm[size_t(ix)], 0.5 * (x0 + x1), 1e-12);
    EXPECT_LE(std::abs(e.value - exact), z * e.stderr_)
        << "band " << ix << ": " << e.value << " +- " << e.stderr_ << " lm/m, exact " << exact;
    total += e.value * band_m;
  }
  // The bands add up to the detector's flux.
  EXPECT_NEAR(total, double(r.detectors[0].total()) * r.photon_flux_lm, 1e-9 * flux);

  // From the cell estimates the values agree (the errors differ: cells taken as independent).
  const detector_stats cells = reduce_detector(d, r.detectors[0], r, flux);
  const axial_emission b = axial_emission_from_cells(d, cells.cell_lux);
  for (int ix = 0; ix < d.nx; ++ix)
    EXPECT_NEAR(b.lm_per_m[size_t(ix)].value, a.lm_per_m[size_t(ix)].value,
                1e-9 * a.lm_per_m[size_t(ix)].value);
}

}  // namespace
}  // namespace lg
