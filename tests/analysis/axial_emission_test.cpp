// Axial emission (lm/m) of a cylinder_surface detector around an on-axis isotropic point
// source: each band gets (Phi / 2) [z / sqrt(R^2 + z^2)] over its ends, z from the source.
#include "analysis/axial_emission.h"

#include <gtest/gtest.h>

#include <random>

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

TEST(axial_emission, cell_errors_add_in_quadrature) {
  // sppm / path: a band's flux is the sum of its cells' flux, its standard error that of
  // independent cells: sqrt(sum (stderr_lux * cell_m2)^2) / band length (README).
  irradiance_detector d;
  d.shape = detector_shape::cylinder;
  d.radius = 10.0;
  d.width = 60.0;
  d.height = 2.0 * pi * d.radius;
  d.nx = 4;
  d.ny = 6;
  std::mt19937_64 rng(test::test_seed());
  std::uniform_real_distribution<double> U(0.5, 2.0);
  std::vector<estimate> cells(size_t(d.nx) * d.ny);
  for (estimate& e : cells) e = {1000.0 * U(rng), 30.0 * U(rng)};
  const axial_emission a = axial_emission_from_cells(d, cells);
  ASSERT_EQ(a.lm_per_m.size(), size_t(d.nx));
  const double cell_m2 = 1e-6 * d.cell_area_mm2(0), band_m = 1e-3 * d.width / d.nx;
  for (int ix = 0; ix < d.nx; ++ix) {
    double f = 0.0, var = 0.0;
    for (int iy = 0; iy < d.ny; ++iy) {
      const estimate& e = cells[size_t(iy) * d.nx + ix];
      f += e.value * cell_m2;
      var += e.stderr_ * cell_m2 * e.stderr_ * cell_m2;
    }
    EXPECT_NEAR(a.lm_per_m[size_t(ix)].value, f / band_m, 1e-12 * f / band_m) << ix;
    EXPECT_NEAR(a.lm_per_m[size_t(ix)].stderr_, std::sqrt(var) / band_m, 1e-12 * std::sqrt(var) / band_m) << ix;
    EXPECT_NEAR(a.x_mm[size_t(ix)], -30.0 + 7.5 + 15.0 * ix, 1e-12);
  }
}

}  // namespace
}  // namespace lg
