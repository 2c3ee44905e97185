#include "core/photon_tracer.h"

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
#include <thread>

namespace lg {

uint64_t photon_ledger::absorbed() const {
  return std::accumulate(absorbed_surface.begin(), absorbed_surface.end(), uint64_t(0)) +
         std::accumulate(absorbed_bulk.begin(), absorbed_bulk.end(), uint64_t(0)) +
         absorbed_detector_back;
}

void photon_ledger::merge(const photon_ledger& o) {
  emitted += o.emitted;
  detected += o.detected;
  escaped += o.escaped;
  terminated += o.terminated;
  absorbed_detector_back += o.absorbed_detector_back;
  for (size_t i = 0; i < absorbed_surface.size(); ++i) absorbed_surface[i] += o.absorbed_surface[i];
  for (size_t i = 0; i < absorbed_bulk.size(); ++i) absorbed_bulk[i] += o.absorbed_bulk[i];
}

uint64_t detector_counts::total() const {
  return std::accumulate(counts.begin(), counts.end(), uint64_t(0));
}

uint64_t detector_counts::cell_total(int cell) const {
  uint64_t n = 0;
  for (int b = 0; b < batches; ++b) n += counts[size_t(b) * cells + cell];
  return n;
}

namespace {

// Per-thread accumulators, merged once at the end.
struct tallies {
  photon_ledger ledger;
  std::vector<detector_counts> detectors;
  std::vector<uint64_t> batch_photons;
  uint64_t segments = 0;
};

// Detector frames resolved once, so the hot loop does no frame construction.
struct detector_frame {
  vec3 center, right, up;
  double half_w, half_h, inv_cell_w, inv_cell_h;
  int nx, ny;
  bool absorbing;
};

class tracer {
 public:
  tracer(const scene& s, const trace_settings& st) : s_(s), st_(st) {
    for (const auto& d : s.detectors())
      frames_.push_back({d.center, d.right_axis(), d.up_axis(), 0.5 * d.width, 0.5 * d.height,
                         d.nx / d.width, d.ny / d.height, d.nx, d.ny, d.absorbing});
    double acc = 0.0;
    for (const auto& src : s.sources()) cumulative_.push_back(acc += src->flux_lm());
  }

  tallies make_tallies() const {
    tallies t;
    t.ledger.absorbed_surface.assign(s_.materials().size(), 0);
    t.ledger.absorbed_bulk.assign(s_.media().size(), 0);
    for (const auto& d : s_.detectors())
      t.detectors.push_back({d.cell_count(), st_.batches,
                             std::vector<uint64_t>(size_t(d.cell_count()) * st_.batches, 0)});
    t.batch_photons.assign(st_.batches, 0);
    return t;
  }

  void trace(uint64_t index, tallies& t) const {
    pcg32 rng(st_.seed, index);
    const int batch = int(index % uint64_t(st_.batches));
    ++t.batch_photons[batch];
    ++t.ledger.emitted;

    // Pick a source in proportion to its flux; every photon carries total_flux / N.
    const double u = rng.uniform() * cumulative_.back();
    size_t si = 0;
    while (si + 1 < cumulative_.size() && u >= cumulative_[si]) ++si;
    const emission e = s_.sources()[si]->sample(rng);
    media_stack media = s_.source_media(si);
    vec3 o = e.position, d = e.direction;
    const auto& surfaces = s_.surfaces();
    const auto& mediums = s_.media();
    const auto& materials = s_.materials();

    for (int bounces = 0;;) {
      ray_hit h;
      const bool hit = s_.intersect(o, d, h);
      ++t.segments;

      // Bulk absorption: sample a free path in the current medium (Beer-Lambert).
      const int cur = media.top();
      if (cur >= 0 && mediums[cur].absorption_per_mm > 0.0) {
        const double free_path = -std::log1p(-rng.uniform()) / mediums[cur].absorption_per_mm;
        if (!hit || free_path < h.t) {
          ++t.ledger.absorbed_bulk[cur];
          return;
        }
      }
      if (!hit) {
        ++t.ledger.escaped;
        return;
      }

      const surface& sf = surfaces[h.surface];
      const double cos_d = d.dot(h.ng);  // < 0: arriving on the side the normal points to

      if (sf.detector >= 0) {
        const detector_frame& df = frames_[sf.detector];
        const bool front = cos_d < 0.0;
        if (front) tally(df, t.detectors[sf.detector], batch, h.p);
        if (df.absorbing) {
          if (front)
            ++t.ledger.detected;
          else
            ++t.ledger.absorbed_detector_back;
          return;
        }
        o = scene::offset_origin(h.p, h.ng, d);  // a virtual plane: pass through
        continue;
      }

      if (bounces >= st_.max_bounces) {
        ++t.ledger.terminated;
        return;
      }
      ++bounces;

      interaction it{d, cos_d < 0.0 ? h.ng : vec3(-h.ng), 1.0, 1.0};
      int mat = sf.material;
      media_stack after = media;  // the media beyond the surface, if the photon crosses it
      if (sf.solid >= 0) {
        // Outward normals: arriving against the normal means entering the solid.
        const bool entering = cos_d < 0.0;
        const int here = entering || cur == sf.solid ? cur : sf.solid;
        cross(after, sf.solid, entering);
        // Touching solids: a coincident face of another solid changes the medium beyond.
        if (s_.solids_may_touch()) {
          const double tol = coincidence_tolerance(h.p, cos_d);
          ray_hit h2;
          if (s_.intersect_excluding(o, d, h.geom, h.t - tol, h.t + tol, h2)) {
            const surface& s2 = surfaces[h2.surface];
            if (s2.solid >= 0 && s2.solid != sf.solid) {
              cross(after, s2.solid, d.dot(h2.ng) < 0.0);
              if (!materials[s2.material]->is_dielectric()) mat = s2.material;  // opaque wins
            }
          }
        }
        it.n1 = here >= 0 ? mediums[here].ior : 1.0;
        it.n2 = after.top() >= 0 ? mediums[after.top()].ior : 1.0;
      }

      const scatter_result r = materials[mat]->sample(it, rng);
      if (r.kind == scatter_kind::absorbed) {
        ++t.ledger.absorbed_surface[mat];
        return;
      }
      if (r.kind == scatter_kind::transmitted) media = after;
      d = r.dir;
      o = scene::offset_origin(h.p, h.ng, d);
    }
  }

 private:
  static void cross(media_stack& m, int solid, bool entering) {
    if (entering)
      m.push(solid);
    else
      m.remove(solid);
  }

  // How far apart (along the ray) two faces may be and still count as one interface.
  static double coincidence_tolerance(const vec3& p, double cos_d) {
    const double scale = std::max(1.0, p.cwiseAbs().maxCoeff());
    return 8.0 * double(FLT_EPSILON) * scale / std::max(std::abs(cos_d), 1e-3);
  }

  static void tally(const detector_frame& df, detector_counts& dc, int batch, const vec3& p) {
    const vec3 q = p - df.center;
    const int ix = std::clamp(int((q.dot(df.right) + df.half_w) * df.inv_cell_w), 0, df.nx - 1);
    const int iy = std::clamp(int((q.dot(df.up) + df.half_h) * df.inv_cell_h), 0, df.ny - 1);
    ++dc.counts[size_t(batch) * dc.cells + size_t(iy) * df.nx + ix];
  }

  const scene& s_;
  const trace_settings& st_;
  std::vector<detector_frame> frames_;
  std::vector<double> cumulative_;
};

}  // namespace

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
          for (uint64_t i = c * chunk; i < end; ++i) tr.trace(i, t);
          done += end - c * chunk;
        }
      });
    });
  });
  while (done.load() < st.photons && !cancelled.load()) {
    if (st.progress) st.progress(done.load(), st.photons);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (st.cancel && st.cancel->load()) break;
  }
  worker.join();
  if (st.progress) st.progress(done.load(), st.photons);

  trace_result res;
  tallies total = tr.make_tallies();
  for (const tallies& t : local) {
    total.ledger.merge(t.ledger);
    total.segments += t.segments;
    for (size_t b = 0; b < total.batch_photons.size(); ++b) total.batch_photons[b] += t.batch_photons[b];
    for (size_t d = 0; d < total.detectors.size(); ++d)
      for (size_t k = 0; k < total.detectors[d].counts.size(); ++k)
        total.detectors[d].counts[k] += t.detectors[d].counts[k];
  }
  // Per-photon flux over the photons actually traced, so a cancelled run stays unbiased.
  res.photon_flux_lm = s.total_flux_lm() / double(std::max<uint64_t>(1, total.ledger.emitted));
  res.photons_requested = st.photons;
  res.complete = !cancelled.load() && done.load() == st.photons;
  res.batches = st.batches;
  res.batch_photons = std::move(total.batch_photons);
  res.ledger = std::move(total.ledger);
  res.detectors = std::move(total.detectors);
  res.segments = total.segments;
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace lg
