#include "core/photon_tracer.h"

#include "core/photon_transport.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <cfloat>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace lg {

uint64_t photon_ledger::absorbed() const {
  return std::accumulate(absorbed_surface.begin(), absorbed_surface.end(), uint64_t(0)) +
         std::accumulate(absorbed_bulk.begin(), absorbed_bulk.end(), uint64_t(0)) +
         absorbed_detector_back;
}

bool photon_ledger::places_close() const {
  const auto sum = [](const std::vector<uint64_t>& v) { return std::accumulate(v.begin(), v.end(), uint64_t(0)); };
  return sum(absorbed_by_surface) == sum(absorbed_surface) && sum(escaped_by) == escaped &&
         sum(returned_by) == returned;
}

void photon_ledger::merge(const photon_ledger& o) {
  emitted += o.emitted;
  detected += o.detected;
  escaped += o.escaped;
  returned += o.returned;
  terminated += o.terminated;
  absorbed_detector_back += o.absorbed_detector_back;
  for (size_t i = 0; i < absorbed_surface.size(); ++i) absorbed_surface[i] += o.absorbed_surface[i];
  for (size_t i = 0; i < absorbed_bulk.size(); ++i) absorbed_bulk[i] += o.absorbed_bulk[i];
  for (size_t i = 0; i < absorbed_by_surface.size(); ++i) absorbed_by_surface[i] += o.absorbed_by_surface[i];
  for (size_t i = 0; i < escaped_by.size(); ++i) escaped_by[i] += o.escaped_by[i];
  for (size_t i = 0; i < returned_by.size(); ++i) returned_by[i] += o.returned_by[i];
}

uint64_t detector_counts::total() const {
  return std::accumulate(counts.begin(), counts.end(), uint64_t(0));
}

uint64_t detector_counts::cell_total(int cell) const {
  uint64_t n = 0;
  for (int b = 0; b < batches; ++b) n += counts[size_t(b) * cells + cell];
  return n;
}

trace_result trace_photons(const scene& s, const trace_settings& st) {
  if (s.sources().empty()) throw std::invalid_argument("the scene has no sources");
  if (st.batches < 2) throw std::invalid_argument("at least two batches are needed");
  const auto start = std::chrono::steady_clock::now();
  const tracer tr(s, st);

  // Fixed-size chunks; which photons a chunk holds depends only on the photon count.
  constexpr uint64_t chunk = 1024;
  const uint64_t chunks = (st.photons + chunk - 1) / chunk;
  tbb::enumerable_thread_specific<tallies> local([&] { return tr.make_tallies(); });
  std::atomic<uint64_t> done{0};
  std::atomic<bool> cancelled{false};

  const int threads = st.threads > 0 ? st.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  std::mutex m;
  std::condition_variable finished_cv;
  bool finished = false;
  std::thread worker([&] {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<uint64_t>(0, chunks, 1), [&](const auto& range) {
        // Embree asks for flush-to-zero and denormals-are-zero on every thread that traces.
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        tallies& t = local.local();
        for (uint64_t c = range.begin(); c != range.end(); ++c) {
          if (st.cancel && st.cancel->load(std::memory_order_relaxed)) {
            cancelled = true;
            return;
          }
          const uint64_t end = std::min(st.photons, (c + 1) * chunk);
          for (uint64_t i = st.first_photon + c * chunk; i < st.first_photon + end; ++i)
            tr.trace(i, int(i % uint64_t(st.batches)), t, [](const ray_hit&, const vec3&, double) {});
          done += end - c * chunk;
        }
      });
    });
    std::lock_guard<std::mutex> lock(m);
    finished = true;
    finished_cv.notify_all();
  });
  // Progress about ten times a second; wake at once when the work is done.
  {
    std::unique_lock<std::mutex> lock(m);
    while (!finished) {
      if (st.progress) st.progress(done.load(), st.photons);
      finished_cv.wait_for(lock, std::chrono::milliseconds(100));
    }
  }
  worker.join();
  if (st.progress) st.progress(done.load(), st.photons);

  trace_result res;
  tallies total = tr.make_tallies();
  for (const tallies& t : local) total.merge(t);
  // Per-photon flux over the photons actually traced, so a cancelled run stays unbiased.
  res.photon_flux_lm = s.total_flux_lm() / double(std::max<uint64_t>(1, total.ledger.emitted));
  res.photons_requested = st.photons;
  res.complete = !cancelled.load() && done.load() == st.photons;
  res.batches = st.batches;
  res.batch_photons = std::move(total.batch_photons);
  res.ledger = std::move(total.ledger);
  res.detectors = std::move(total.detectors);
  res.far_fields = std::move(total.far_fields);
  res.angular = std::move(total.angular);
  res.segments = total.segments;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

trace_result empty_trace_result(const scene& s, int batches) {
  trace_settings st;
  st.batches = batches;
  const tallies t = tracer(s, st).make_tallies();
  trace_result r;
  r.batches = batches;
  r.batch_photons = t.batch_photons;
  r.ledger = t.ledger;
  r.detectors = t.detectors;
  r.far_fields = t.far_fields;
  r.angular = t.angular;
  r.photon_flux_lm = s.total_flux_lm();
  return r;
}

void merge_results(trace_result& into, const trace_result& more, double total_flux_lm) {
  into.ledger.merge(more.ledger);
  for (size_t b = 0; b < into.batch_photons.size(); ++b) into.batch_photons[b] += more.batch_photons[b];
  for (size_t d = 0; d < into.detectors.size(); ++d)
    for (size_t k = 0; k < into.detectors[d].counts.size(); ++k)
      into.detectors[d].counts[k] += more.detectors[d].counts[k];
  for (size_t f = 0; f < into.far_fields.size(); ++f)
    for (size_t k = 0; k < into.far_fields[f].counts.size(); ++k)
      into.far_fields[f].counts[k] += more.far_fields[f].counts[k];
  for (size_t d = 0; d < into.angular.size() && d < more.angular.size(); ++d)
    for (size_t k = 0; k < into.angular[d].counts.size(); ++k)
      into.angular[d].counts[k] += more.angular[d].counts[k];
  into.segments += more.segments;
  into.seconds += more.seconds;
  into.photons_requested += more.photons_requested;
  into.complete = into.complete && more.complete;
  // The same expression as trace_photons, so a run traced in pieces is bit-identical.
  into.photon_flux_lm = total_flux_lm / double(std::max<uint64_t>(1, into.ledger.emitted));
}

}  // namespace lg
