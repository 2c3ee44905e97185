// An intensity distribution I(C, gamma) (cd) from a photometric table, interpolated bilinearly
// in angle between the tabulated planes and gamma angles (linear in degrees, what users of
// IES/EULUMDAT files expect), with directions sampled exactly from it. Outside the table's
// gamma range (before its first or after its last angle) the intensity is 0; symmetries are
// expanded first (core/photometric_file.h expand_symmetry), so C runs over 0 ... 360.
//
// Sampling: a table of the cells between neighbouring planes and gamma angles, each with its
// exact flux (the bilinear intensity times sin(gamma) integrated over the cell: linear in C,
// 8-point Gauss-Legendre in gamma, exact to ~1e-14 for cells up to 180 deg), picked by its
// flux; inside a cell C uniform and cos(gamma) uniform (the cell's solid-angle measure), kept
// with probability I / (the cell's largest corner), so kept samples have density I sin(gamma).
// Every intensity must be finite after scaling (else the constructor throws), and a sample
// takes at most max_sample_attempts tries, so sampling always ends.
#pragma once

#include <cstdint>
#include <vector>

#include "core/photometric_file.h"
#include "core/rng.h"

namespace lg {

class photometric_distribution {
 public:
  // The table's intensities times scale.
  explicit photometric_distribution(const photometric_table& t, double scale = 1.0);

  double intensity_cd(double c_deg, double gamma_deg) const;  // C taken modulo 360
  double flux_lm() const { return flux_; }
  // Flux (lm) into C in [c0, c1] (degrees, any c0 <= c1 with c1 - c0 <= 360; wraps modulo 360)
  // and gamma in [g0, g1]: exact for the interpolated distribution (the tests' bin means).
  double flux_in(double c0_deg, double c1_deg, double g0_deg, double g1_deg) const;
  struct angles {
    double c_rad, gamma_rad;
  };
  angles sample(pcg32& rng) const;
  // The full table sampled (symmetry none, C-planes 0 ... 360, candela scaled).
  const photometric_table& table() const { return t_; }
  // Bytes a distribution of table t holds at most (its symmetries expanded), for the memory
  // budget before it is built.
  static uint64_t memory_bytes(const photometric_table& t);
  // Rejection tries per sample before the cell's brightest corner is taken (never reached
  // for a finite table; core/photometric_distribution.cpp).
  static constexpr int max_sample_attempts = 1000;

 private:
  double cell_flux(size_t i, size_t j, double ca, double cb, double ga, double gb) const;
  photometric_table t_;
  std::vector<double> cdf_;  // over cells i * (n_gamma - 1) + j
  double flux_ = 0.0;
};

}  // namespace lg
