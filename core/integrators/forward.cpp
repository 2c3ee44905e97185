// Method "forward": the photon histogram. Photons are traced in rounds; after every round the
// tallies are those of a prefix of the run's photon streams, so they make a valid checkpoint,
// and the integer sums make a run traced in pieces exactly equal to one traced at once.
// Detector estimates are reduced from the histogram by analysis/ (per-batch errors).
#include <cmath>

#include "core/checkpoint.h"
#include "core/integrators/pass_loop.h"
#include "core/replicate_stats.h"

namespace lg {
namespace {

class forward_integrator final : public integrator {
 public:
  forward_integrator(const scene& s, const solver_settings& st)
      : s_(s), st_(st), acc_(empty_trace_result(s, st.batches)) {
    open_ended_ = st.photons == 0;
    round_ = open_ended_ ? 262'144 : std::max<uint64_t>(65'536, (st.photons + 63) / 64);
  }

  void restore(const std::string& state) override {
    byte_reader r(state);
    done_ = r.u64();
    acc_ = read_tallies(r, empty_trace_result(s_, st_.batches));
    if (done_ != acc_.ledger.emitted || (!open_ended_ && done_ > st_.photons) || done_ % round_ != 0)
      throw checkpoint_error("checkpoint: photon count does not fit the run");
  }

  solver_output run(const run_control& c) override {
    const auto start = std::chrono::steady_clock::now();
    trace_settings ts;
    ts.seed = st_.seed;
    ts.threads = st_.threads;
    ts.max_bounces = st_.max_bounces;
    ts.batches = st_.batches;
    ts.cancel = c.cancel;
    bool partial = false;
    const int rounds = open_ended_ ? 0 : int((st_.photons + round_ - 1) / round_);
    // A round cut short by an interrupt is kept apart: the results include it, the
    // checkpoint cannot (it would not be a prefix of the photon streams).
    trace_result partial_round;
    const auto step = [&](int p) {
      if (partial) return;
      ts.first_photon = uint64_t(p) * round_;
      ts.photons = open_ended_ ? round_ : std::min(round_, st_.photons - ts.first_photon);
      trace_result r = trace_photons(s_, ts);
      if (!r.complete) {
        partial = true;
        partial_round = std::move(r);
        return;
      }
      merge_results(acc_, r, s_.total_flux_lm());
      done_ = ts.first_photon + ts.photons;
    };
    const auto snapshot = [&](int) {
      byte_writer w;
      w.u64(done_);
      write_tallies(w, acc_);
      return w.bytes();
    };
    const pass_loop_result loop = run_pass_loop(int(done_ / round_), rounds, 1, st_, c, step,
                                                [&] { return worst_relative_error(); }, snapshot);
    solver_output out;
    out.method = solver_method::forward;
    out.photons = acc_;
    if (partial) merge_results(out.photons, partial_round, s_.total_flux_lm());
    out.photons.photons_requested = open_ended_ ? out.photons.ledger.emitted : st_.photons;
    out.complete = loop.complete && !partial;
    out.stopped_by = partial ? "interrupt" : loop.stopped_by == "passes" ? "photons" : loop.stopped_by;
    out.photons.complete = out.complete;
    out.passes_done = loop.passes_done;
    histogram_estimates(out);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.photons.seconds = out.seconds;
    return out;
  }

 private:
  // The histogram's cells (lux) and flux with errors from the photon batches, so every method
  // returns detector estimates (analysis/ reduces the same counts for the uniformity errors).
  void histogram_estimates(solver_output& out) const {
    const trace_result& t = out.photons;
    const int B = t.batches;
    const auto from_batches = [&](const std::vector<double>& per_batch_counts, double scale) {
      std::vector<double> v, none;
      double total = 0.0, photons = 0.0;
      for (int b = 0; b < B; ++b) {
        total += per_batch_counts[size_t(b)];
        photons += double(t.batch_photons[size_t(b)]);
        if (t.batch_photons[size_t(b)] > 0)
          v.push_back(per_batch_counts[size_t(b)] / double(t.batch_photons[size_t(b)]) * scale);
      }
      none.assign(v.size(), 0.0);
      estimate_summary e = summarize_replicates(v, none, st_.confidence);
      e.value = photons > 0.0 ? total / photons * scale : 0.0;  // pooled over all photons
      return estimate{e.value, e.stderr_, 0.0, e.error};
    };
    for (size_t d = 0; d < t.detectors.size(); ++d) {
      const irradiance_detector& det = s_.detectors()[d];
      const detector_counts& c = t.detectors[d];
      detector_estimate de;
      de.estimator = "histogram";
      de.cells.width = det.nx;
      de.cells.height = det.ny;
      const double flux = s_.total_flux_lm();
      std::vector<double> per_batch(static_cast<size_t>(B), 0.0), in_cell(static_cast<size_t>(B), 0.0);
      for (int k = 0; k < c.cells; ++k) {
        for (int b = 0; b < B; ++b) {
          in_cell[size_t(b)] = double(c.counts[size_t(b) * c.cells + size_t(k)]);
          per_batch[size_t(b)] += in_cell[size_t(b)];
        }
        de.cells.pixels.push_back(from_batches(in_cell, flux * det.lux_per_lm(k)));
      }
      de.flux_lm = from_batches(per_batch, flux);
      double m = 0.0;
      for (const estimate& e : de.cells.pixels) m += e.value;
      de.cells.mean = {m / double(std::max(1, c.cells)), de.flux_lm.stderr_ / (det.area_mm2() * 1e-6),
                       0.0, de.flux_lm.error / (det.area_mm2() * 1e-6)};
      out.detectors.push_back(std::move(de));
    }
  }

  // Largest error bound of a detector flux relative to the flux (per-batch errors).
  double worst_relative_error() const {
    double worst = 0.0;
    const int B = acc_.batches;
    for (const detector_counts& d : acc_.detectors) {
      std::vector<double> x;
      for (int b = 0; b < B; ++b) {
        uint64_t n = 0;
        for (int k = 0; k < d.cells; ++k) n += d.counts[size_t(b) * d.cells + k];
        if (acc_.batch_photons[b] > 0) x.push_back(double(n) / double(acc_.batch_photons[b]));
      }
      if (x.size() < 2) return HUGE_VAL;
      double m = 0.0, ss = 0.0;
      for (double v : x) m += v;
      m /= double(x.size());
      for (double v : x) ss += (v - m) * (v - m);
      if (m <= 0.0) return HUGE_VAL;
      const double se = std::sqrt(ss / (double(x.size()) * double(x.size() - 1)));
      worst = std::max(worst, student_t_quantile(0.5 + 0.5 * st_.confidence, int(x.size()) - 1) * se / m);
    }
    return worst;
  }

  const scene& s_;
  const solver_settings st_;
  trace_result acc_;
  uint64_t done_ = 0, round_ = 0;
  bool open_ended_ = false;
};

}  // namespace

std::unique_ptr<integrator> make_forward_integrator(const scene& s, const solver_settings& st) {
  return std::make_unique<forward_integrator>(s, st);
}

}  // namespace lg
