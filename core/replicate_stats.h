// Estimates with honest error bars, from R independent replicates.
//
// Stratified eye samples (core/sampler.h) are not independent from pass to pass, so the spread
// of per-pass values overstates their error (4x on the rod of DESIGN.md at 256 samples). Passes
// are therefore grouped into R replicates (pass p belongs to replicate p mod R, and replicate r
// draws its own stratified sequence): the replicate means are independent, and their spread
// gives the error of the mean, for stratified samples and photon passes alike. Any linear
// combination of quantities (an image mean, a detector flux) is summarised from the same
// replicate means, which keeps the correlations between pixels that share photons.
//
// Density estimation adds a bias. Every pass also records its estimated bias b (see
// core/kernel_estimate.h); the summary reports
//   value   the mean of the replicate means
//   stderr  their standard error (noise only)
//   bias    the mean bias estimate
//   error   a bound on |value - truth| at the stated confidence:
//           |bias| + t(R-1, confidence) * standard error of (value - bias)
// (Hachisuka, Jarosz & Jensen 2010): the interval around the bias-corrected value holds the
// truth with that confidence, so the bound covers the uncorrected value's error too.
#pragma once

#include <cstddef>
#include <vector>

namespace lg {

struct estimate_summary {
  double value = 0.0;
  double stderr_ = 0.0;  // noise
  double bias = 0.0;     // estimated bias (0 for unbiased estimators)
  double error = 0.0;    // bound on the absolute error at the confidence asked for
  int replicates = 0;    // replicates that hold data (dof + 1)
};

// Student-t quantile: P(T_dof <= t) = p (dof >= 1).
double student_t_quantile(double p, int dof);
// Standard normal quantile.
double normal_quantile(double p);

// Summary from per-replicate means of a value and of its bias estimate, each replicate
// weighted by the weight of its passes (empty: equal weights). A replicate's mean has a
// variance inversely proportional to its weight, so the mean is the weighted mean and its
// variance sigma^2 / sum(W), with sigma^2 = sum W_r (m_r - m)^2 / (R - 1).
estimate_summary summarize_replicates(const std::vector<double>& value_means,
                                      const std::vector<double>& bias_means, double confidence,
                                      const std::vector<double>& weights = {});
// An unbiased estimate with a standard error from `dof` degrees of freedom.
estimate_summary unbiased_summary(double value, double stderr_, int dof, double confidence);

class replicate_stats {
 public:
  replicate_stats() = default;
  // Quantities [group_starts[g], group_starts[g + 1]) form group g, whose passes may carry
  // their own weights (detector cells and camera pixels of one pass hold different numbers
  // of samples).
  replicate_stats(size_t quantities, int replicates, std::vector<size_t> group_starts = {0});

  int replicates() const { return replicates_; }
  size_t quantities() const { return quantities_; }
  // The weight of the coming pass in its replicate's mean for group g (default 1): a pass
  // that holds E samples per point counts E times. Fixed before the pass, never from its data.
  void set_pass_weight(size_t g, double w) { weight_[g] = w; }
  // One pass of replicate r: value v and bias estimate b of quantity q.
  void add(size_t q, int r, double v, double b = 0.0) {
    const double w = weight_[group_of(q)];
    sums_[(q * size_t(replicates_) + size_t(r)) * 2] += w * v;
    sums_[(q * size_t(replicates_) + size_t(r)) * 2 + 1] += w * b;
  }
  // Called once per pass, after its quantities were added.
  void finish_pass(int r) {
    for (size_t g = 0; g < weight_.size(); ++g) passes_[g * size_t(replicates_) + size_t(r)] += weight_[g];
  }

  // Replicate means of quantity q (value, bias) and their weights; replicates without passes
  // are skipped.
  void replicate_means(size_t q, std::vector<double>& v, std::vector<double>& b,
                       std::vector<double>* w = nullptr) const;
  estimate_summary summary(size_t q, double confidence) const;
  // Mean of quantity q over all passes, and its per-pass variance as the replicates show it
  // (mean passes per replicate x variance of the replicate means): for i.i.d. passes the
  // ordinary per-pass variance, for stratified ones the smaller effective one. NaN with fewer
  // than two replicates holding data.
  double mean(size_t q) const;
  double effective_variance(size_t q) const;
  // The summary of sum_q weight(q) * quantity q over q in [first, last).
  // All of [first, last) must lie in one group.
  template <class weight_fn>
  estimate_summary combination(size_t first, size_t last, weight_fn&& weight,
                               double confidence) const {
    std::vector<double> v, b, w;
    const double* passes = &passes_[group_of(first) * size_t(replicates_)];
    for (int r = 0; r < replicates_; ++r) {
      if (passes[r] == 0) continue;
      w.push_back(passes[r]);
      double sv = 0.0, sb = 0.0;
      for (size_t q = first; q < last; ++q) {
        const double w = weight(q);
        sv += w * sums_[(q * size_t(replicates_) + size_t(r)) * 2];
        sb += w * sums_[(q * size_t(replicates_) + size_t(r)) * 2 + 1];
      }
      v.push_back(sv / passes[r]);
      b.push_back(sb / passes[r]);
    }
    return summarize_replicates(v, b, confidence, w);
  }

  // Flat state for checkpoints: the pass counts, then the sums.
  std::vector<double> state() const;
  void restore(const std::vector<double>& s);  // throws std::invalid_argument if it does not fit

 private:
  size_t group_of(size_t q) const {
    size_t g = 0;
    while (g + 1 < group_starts_.size() && q >= group_starts_[g + 1]) ++g;
    return g;
  }

  size_t quantities_ = 0;
  int replicates_ = 1;
  std::vector<size_t> group_starts_{0};
  std::vector<double> sums_;    // [q][r][value, bias]
  std::vector<double> passes_;  // [group][replicate]: the weights of its passes
  std::vector<double> weight_{1.0};  // per group, for the coming pass
};

}  // namespace lg
