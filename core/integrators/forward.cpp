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
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.photons.seconds = out.seconds;
    return out;
  }

 private:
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
