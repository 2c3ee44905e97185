// Method "path": eye path tracing with next-event estimation (core/path_sampler.h) for every
// camera pixel, meter and detector cell. Pass p belongs to replicate r = p mod R and draws
// samples (p div R) * samples_per_pass + j of replicate r's stratified sequence of the point,
// so the replicate means are independent and give honest errors (core/replicate_stats.h).
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include "core/checkpoint.h"
#include "core/integrators/pass_loop.h"
#include "core/integrators/point_layout.h"
#include "core/path_sampler.h"
#include "core/replicate_stats.h"

namespace lg {
namespace {

class path_integrator final : public integrator {
 public:
  path_integrator(const scene& s, const solver_settings& st)
      : s_(s), st_(st), layout_(s), ps_(s, st.max_depth),
        stats_(layout_.points(), st.replicates), segments_(layout_.points(), 0) {
    if (st.guiding) guide_ = primary_guide(layout_.camera_images());
  }

  void restore(const std::string& state) override {
    byte_reader r(state);
    // Checked before it becomes an int: the pass loop starts from it.
    const uint64_t first = r.u64();
    if (first > (st_.passes > 0 ? uint64_t(st_.passes) : uint64_t(1'000'000'000)))
      throw checkpoint_error("checkpoint: its pass count does not fit the run");
    first_pass_ = int(first);
    try {
      stats_.restore(r.f64s());
    } catch (const std::invalid_argument& e) {
      throw checkpoint_error(std::string("checkpoint does not fit: ") + e.what());
    }
    segments_ = r.u64s();
    epoch_base_ = r.u64();
    try {
      guide_.restore(r.f64s());
    } catch (const std::invalid_argument& e) {
      throw checkpoint_error(std::string("checkpoint does not fit: ") + e.what());
    }
    if (segments_.size() != layout_.points() || !r.at_end())
      throw checkpoint_error("checkpoint does not fit this scene");
  }

  solver_output run(const run_control& c) override {
    const auto start = std::chrono::steady_clock::now();
    const int threads = st_.threads > 0 ? st_.threads : tbb::info::default_concurrency();
    tbb::task_arena arena(threads);
    std::vector<double> pass(layout_.points(), 0.0);
    const int R = st_.replicates;
    const auto step = [&](int p) {
      const int r = p % R;
      const uint64_t seed = hash_combine(st_.seed, uint64_t(r));
      const uint64_t base = uint64_t(p / R) * uint64_t(st_.samples_per_pass);
      // New lens densities (core/primary_guide.h); a guided pixel's samples come from the
      // epoch's scramble, indexed from the epoch's start. Uniform pixels keep their one
      // progressive sequence.
      if (r == 0 && guide_.rebuild_if_due(double(p) * double(st_.samples_per_pass))) epoch_base_ = base;
      const uint64_t guided_seed = guide_.epoch_seed(seed);
      const size_t cameras_from = layout_.detector_points();
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, layout_.points(), 64), [&](const auto& range) {
          _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
          _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
          for (size_t k = range.begin(); k != range.end(); ++k) {
            double v = 0.0;
            const bool guided = k >= cameras_from && guide_.guided(k - cameras_from);
            stream_keys keys(guided ? guided_seed : seed, k);
            const uint64_t first = guided ? base - epoch_base_ : base;
            for (int j = 0; j < st_.samples_per_pass; ++j) {
              sample_stream u(keys, first + uint64_t(j));
              const point_ref ref = layout_.locate(k);
              v += ref.camera ? ps_.camera_sample(ref.index, ref.local, u, segments_[k], &guide_,
                                                  k - cameras_from)
                              : ps_.detector_sample(ref.index, ref.local, u, segments_[k]);
            }
            pass[k] = v / st_.samples_per_pass;
          }
        });
      });
      for (size_t k = 0; k < layout_.points(); ++k) stats_.add(k, r, pass[k]);
      stats_.finish_pass(r);
    };
    const auto snapshot = [&](int passes_done) {
      byte_writer w;
      w.u64(uint64_t(passes_done));
      w.f64s(stats_.state());
      w.u64s(segments_);
      w.u64(epoch_base_);
      w.f64s(guide_.state());
      return w.bytes();
    };
    const pass_loop_result loop =
        run_pass_loop(first_pass_, st_.passes, R, st_, c, step,
                      [&] { return layout_.worst_relative_error(stats_, st_.confidence); }, snapshot);
    solver_output out;
    out.method = solver_method::path;
    out.passes_done = loop.passes_done;
    out.complete = loop.complete;
    out.stopped_by = loop.stopped_by;
    layout_.summarize(stats_, st_.confidence, "path", out);
    for (uint64_t n : segments_) out.eye_segments += n;
    out.photons = empty_trace_result(s_, st_.batches);
    out.photons.complete = out.complete;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.photons.seconds = out.seconds;
    return out;
  }

 private:
  const scene& s_;
  const solver_settings st_;
  point_layout layout_;
  path_sampler ps_;
  replicate_stats stats_;
  std::vector<uint64_t> segments_;
  primary_guide guide_;
  uint64_t epoch_base_ = 0;  // the replicates' sample index at the guide's last rebuild
  int first_pass_ = 0;
};

}  // namespace

std::unique_ptr<integrator> make_path_integrator(const scene& s, const solver_settings& st) {
  return std::make_unique<path_integrator>(s, st);
}

}  // namespace lg
