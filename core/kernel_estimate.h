// Density-estimation kernels with their bias: nested kernels, the bias estimate they give, and
// the bandwidth rule (DESIGN.md, "Progressive shrinking"; Kaplanyan & Dachsbacher 2013,
// Hachisuka, Jarosz & Jensen 2010).
//
// Every visible point counts the photons it can use in three nested spatial kernels, of squared
// radius r^2/2, r^2 and 2 r^2, and for cone kernels (4-D: position x direction) also in three
// nested cones of sin^2(half-angle) s/2, s and 2 s around the specular direction. The estimate
// uses the middle kernel (r^2, s). The leading bias of a box kernel is proportional to its
// squared bandwidth in each dimension (b = a r^2 + c s), so the estimate from the next larger
// kernel minus the estimate from the middle one estimates the middle one's bias in that
// dimension, with little extra noise (the outer shell adds photons instead of removing them):
//   bias ~ [L(2r^2, s) - L(r^2, s)] + [L(r^2, 2s) - L(r^2, s)].
//
// Adaptive bandwidths: from the counts of every pass so far, a weighted least-squares fit of
// the relative bias coefficients rho_s (per mm^2) and rho_a (per unit sin^2) (their squares
// without the noise, plus a sixteenth of it), and the photon density D (photons per pass per
// mm^2 per unit s).
// For the P-pass average, relative MSE = (|rho_s| r^2 + |rho_a| s)^2 + 1 / (P D r^2 s); the
// minimiser balances the two bias terms and grows or shrinks each bandwidth on its own, so a
// radiance that is smooth in space but sharp in angle (a small emitter seen via mirrors) gets a
// wide, narrow-angled kernel. Changes per pass are bounded (r^2 and s by 2x either way) and an
// envelope r_max P^(-1/12), s_max P^(-1/6) makes every kernel shrink, so the estimate stays
// consistent. The classic rule (kernel_schedule "classic") is SPPM's: the kernel volume shrinks
// by (N + alpha M) / (N + M), for cones split evenly between r^2 and the angle.
#pragma once

#include <cmath>
#include <cstdint>

namespace lg {

inline constexpr int kernel_levels = 3;

// The nested bin of a photon at squared distance d2 (mm^2) and, for cones, sin^2 of its angle
// to the axis (pass sin2 = 0 for surface kernels), for middle bandwidths r2 and s. Returns
// false outside the outer kernel.
inline bool kernel_bin(double d2, double r2, double sin2, double s, int& j, int& k) {
  if (d2 >= 2.0 * r2 || sin2 >= 2.0 * s) return false;
  j = d2 < 0.5 * r2 ? 0 : d2 < r2 ? 1 : 2;
  k = sin2 < 0.5 * s ? 0 : sin2 < s ? 1 : 2;
  return true;
}
inline double kernel_level_factor(int level) { return level == 0 ? 0.5 : level == 1 ? 1.0 : 2.0; }

// One pass's photons at one visible point, as cumulative sums over the nested kernels:
// c[J][K] = photons with spatial level <= J and angular level <= K, and m[J][K] the measure of
// kernel (J, K) relative to the middle one (2^(J-1) 2^(K-1) unless a disc is clipped by the
// edge of its surface; surface kernels use K = 2 for all photons, m[J][2] their areas).
struct kernel_tally {
  double c[kernel_levels][kernel_levels] = {};
  double m[kernel_levels][kernel_levels] = {};
  double clip = 1.0;  // share of the middle disc that lies on the surface
  // Turns per-bin counts (bin[j][k]) into cumulative sums.
  void accumulate_bins(const double bin[kernel_levels][kernel_levels]);
  // Relative measures from the three disc areas (ascending radii) and, for cones, the cone
  // levels (s/2, s, 2s).
  void set_measures(const double area[kernel_levels], bool cone);
};

// Bandwidth state of one visible point across passes (checkpointed as 20 doubles).
struct kernel_state {
  double r2 = 0.0;  // middle squared radius (mm^2)
  double s = 0.0;   // middle sin^2 of the cone half-angle (cones only)
  double initialized = 0.0;
  // Weighted least-squares sums for rho_s and rho_a, their variances, and the photon density.
  double as = 0.0, bs = 0.0, vs = 0.0, aa = 0.0, ba = 0.0, va = 0.0;
  double counts = 0.0, measure = 0.0;
  double passes = 0.0;
  double classic_n = 0.0;  // classic rule: accumulated photon count N
  // Order of the bias per dimension (0 spatial, 1 angular): sums and squares of the outer
  // (L(2x) - L(x)) and inner (L(x) - L(x/2)) differences of every pass.
  double order[8] = {};

  static constexpr int size = 20;
  void save(double* out) const;
  void load(const double* in);
  void add_differences(int dim, double outer, double inner);
  // kappa in bias = kappa [L(2x) - L(x)]: the leading bias ~ x^q of bandwidth x (x = r^2 or
  // sin^2) gives outer / inner = 2^q and kappa = 1 / (2^q - 1): 1 where the radiance is smooth
  // (q = 1), 2.41 at an edge (q = 1/2) or where the kernel is far wider than the light it
  // gathers (the inner difference larger than the outer; q is kept in [1/2, 3/2]); 1 while
  // the differences are not significant.
  double bias_factor(int dim) const;
};

struct kernel_limits {
  double r2_min = 1e-12, r2_max = 1.0;  // mm^2, before the envelope
  double s_min = 1e-12, s_max = 0.25;   // sin^2 of the half-angle, before the envelope
};

// Relative bias coefficients of the point so far (0 where not significant).
struct kernel_bias_model {
  double rho_s = 0.0, rho_a = 0.0;  // per mm^2, per unit s
  double density = 0.0;             // photons per pass per (mm^2 x unit s), or per mm^2
};
kernel_bias_model bias_model(const kernel_state& k, bool cone);

// After a pass with tally t (unweighted photon counts): update the fit and choose the next
// bandwidths. `cone`: 4-D kernel (else only r2 changes). pass_count: passes done so far.
void adapt_kernel(kernel_state& k, const kernel_tally& t, bool cone, int pass_count,
                  const kernel_limits& lim);
// The classic SPPM rule.
void classic_kernel(kernel_state& k, const kernel_tally& t, bool cone, double alpha);

// Area (mm^2) of the disc of radius r centred at (x, y) inside the rectangle [x0,x1] x [y0,y1].
double disc_rect_overlap(double x, double y, double r, double x0, double x1, double y0, double y1);

}  // namespace lg
