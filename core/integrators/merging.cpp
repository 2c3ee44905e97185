// Methods "sppm" and "auto": stochastic progressive photon mapping with a specular depth limit
// and cone gathering (DESIGN.md section 1), with bias-aware error bars and adaptive kernels
// (core/kernel_estimate.h), and for "auto" the combination with eye path tracing.
//
// Each pass p (replicate p mod R, see core/replicate_stats.h):
//   1. eye paths: every camera pixel traces one stratified sample to its visible point, the
//      first diffuse vertex or the max_specular_depth-th specular vertex (a cone of
//      directions there). sppm: detectors get s x s jittered visible points per cell.
//   2. photons: traced from the sources; every surface hit is offered to the visible points
//      nearby, counted in the nested kernels of core/kernel_estimate.h.
//   3. update: each point's estimate and bias estimate for this pass, then its next kernel.
//
// auto, cameras: the eye path does not stop at the cone vertex y but goes on through the
// specular chain and adds the emission it finds. A light path ending in a purely specular
// chain from an area emitter to y can then be found twice, by the eye continuing and by a
// photon merged in the cone; both are weighted by multiple importance sampling. In ray space
// a specular chain keeps etendue, so the ratio of their densities is one number per path,
//   X = c * S * Le / n_src^2
// (S: survival of the chain's losses, Le / n_src^2: the photon density the source puts into
// ray space per unit flux, times N / Phi per pass and the kernel measure n_y^2 |K|), and the
// weights are X / (1 + X) for the merge and 1 / (1 + X) for the continuation. With c from the
// balance heuristic (c = N |K| n_y^2 / Phi) a kernel holding a few photons would outweigh an
// eye path that is nearly exact (a deterministic TIR chain with stratified Fresnel choices),
// so after the first round of replicates c is variance-aware (Grittmann et al. 2019): each
// pixel tracks both techniques' unweighted estimates of the shared paths and sets the odds
// c q_ref = w / (1 - w) with w = V_eye / (V_eye + V_merge + passes x bias_merge^2), the weight
// that minimises the combined error when the two are independent.
// auto, detectors: the photon histogram of each cell (unbiased) and path-traced samples with
// next-event estimation (unbiased), combined per cell by their variances from earlier passes;
// path samples stop for a detector once they carry under 2 % of the weight.
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/checkpoint.h"
#include "core/integrators/merging_eye.h"
#include "core/integrators/pass_loop.h"
#include "core/integrators/point_layout.h"
#include "core/path_sampler.h"
#include "core/photon_transport.h"
#include "core/visible_point_grid.h"

namespace lg {
namespace {

constexpr double fixed_one = double(1 << 20);  // counters hold photons in units of 2^-20
constexpr int camera_counters = 20;  // 9 weighted bins, 9 plain, overlap, photon-only count
constexpr int detector_counters = 3;

void set_ftz() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

// Per eye slot and pass: the visible point and what the sample brought besides.
struct slot_record {
  eye_record eye;
  double x = 0.0, y = 0.0;  // detector visible points: local position (mm)
  double extra = 0.0;       // auto cameras: sum of the pass's further path-traced samples
  int guide_cell = 0;       // auto cameras: the merging sample's cell of the lens guide
};

class merging_integrator final : public integrator {
 public:
  merging_integrator(const scene& s, const solver_settings& st)
      : s_(s), st_(st), auto_(st.method == solver_method::automatic), layout_(s),
        ps_(s, st.max_depth) {
    const double area = std::max(s.object_area_mm2(), 1e-6);
    diag_ = std::max(s.bounds().diagonal().norm(), 1e-3);
    adapt_photons_ = auto_ && st.photons_per_pass == 0;
    // Adapted pass sizes start small: the first rounds tell what the estimates need.
    photons_ = adapt_photons_ ? std::max<uint64_t>(4096, layout_.points()) : st.pass_photons(layout_.points());
    pass_photons_ = photons_;
    // sppm detectors: s x s jittered visible points per cell, so that kernels of radius ~r0
    // cover most of the cell, never larger than half a sub-cell (larger ones blur the table).
    r0_ = st.initial_radius_mm > 0.0
              ? st.initial_radius_mm
              : std::min(0.05 * diag_, std::sqrt(32.0 * area / (pi * double(photons_))));
    for (size_t d = 0; d < s.detectors().size(); ++d) {
      const auto& det = s.detectors()[d];
      int surf = -1;
      for (size_t k = 0; k < s.surfaces().size(); ++k)
        if (s.surfaces()[k].detector == int(d)) surf = int(k);
      detector_surface_.push_back(surf);
      frames_.emplace_back(det);
      const double cell = std::min(det.width / det.nx, det.height / det.ny);
      // Surface receivers have no surface of their own to merge on: their photon histogram.
      const int sub = auto_ || det.receiver ? 0 : std::clamp(int(std::ceil(cell / (2.0 * r0_))), 1, 8);
      count_cells_ = count_cells_ || auto_ || det.receiver;
      detector_sub_.push_back(sub);
      detector_slot_.push_back(detector_slots_);
      detector_slots_ += size_t(det.cell_count()) * size_t(sub * sub);
    }
    slots_ = detector_slots_ + (layout_.points() - layout_.detector_points());
    kernels_.assign(slots_, {});
    for (size_t d = 0; d < s.detectors().size() && !auto_; ++d) {
      const auto& det = s.detectors()[d];
      const double sub_cell = std::min(det.width / det.nx, det.height / det.ny) / detector_sub_[d];
      const double r = st.initial_radius_mm > 0.0 ? r0_ : std::min(r0_, 0.5 * sub_cell);
      detector_r2_max_.push_back(0.25 * sub_cell * sub_cell);
      for (size_t k = 0; k < size_t(det.cell_count()) * size_t(detector_sub_[d] * detector_sub_[d]); ++k) {
        kernels_[detector_slot_[d] + k].r2 = r * r;
        kernels_[detector_slot_[d] + k].initialized = 1.0;
      }
    }
    counter_offset_.resize(slots_ + 1);
    for (size_t k = 0; k < slots_; ++k)
      counter_offset_[k + 1] = counter_offset_[k] + (k < detector_slots_ ? detector_counters : camera_counters);
    for (const auto& c : s.cameras()) camera_media_.push_back(s.media_at(c.position));

    const size_t pixels = slots_ - detector_slots_;
    // Two groups: detector cells, camera pixels (their passes carry different weights).
    stats_ = replicate_stats(layout_.points(), st.replicates, {0, layout_.detector_points()});
    technique_ = replicate_stats(2 * pixels, st.replicates);
    odds_.assign(pixels, -1.0);
    eye_index_.assign(size_t(st.replicates), 0.0);
    light_.assign(2 * pixels, 0.0);
    split_ = replicate_stats(2 * pixels, st.replicates);
    sample_weight_.assign(pixels, -1.0);
    if (auto_ && !s.cameras().empty()) eye_samples_ = 2;
    hits_.assign(2 * pixels, 0.0);
    split_hits_.assign(2 * pixels, 0.0);
    init_kernel_.assign(2 * pixels, 0.0);
    const size_t cells = layout_.detector_points();
    cell_hist_ = replicate_stats(auto_ ? cells : 0, st.replicates);
    cell_path_ = replicate_stats(auto_ ? cells : 0, st.replicates);
    cell_weight_.assign(auto_ ? cells : 0, 1.0);
    cell_hits_.assign(auto_ ? cells : 0, 0.0);
    path_on_.assign(s.detectors().size(), auto_ ? 1.0 : 0.0);
    // What faces absorb has no eye-path estimate: the histogram alone.
    for (size_t d = 0; d < s.detectors().size(); ++d)
      if (s.detectors()[d].receiver && s.detectors()[d].measure == attach_kind::absorbed) path_on_[d] = 0.0;

    eye_.max_specular_depth = st.max_specular_depth;
    eye_.cone_gathering = st.cone_gathering;
    eye_.continue_past_merge = auto_;
    eye_.max_depth = st.max_depth;
    eye_.photon_count = double(photons_);
    eye_.total_flux_lm = s.total_flux_lm();
    eye_.q_ref = 0.0;
    for (size_t i = 0; i < s.sources().size(); ++i) {
      const int m = s.source_media(i).top();
      const double n = m >= 0 ? s.media()[size_t(m)].ior : 1.0;
      eye_.q_ref = std::max(eye_.q_ref, s.sources()[i]->luminance_cd_m2() / (n * n));
    }
    if (!(eye_.q_ref > 0.0)) eye_.q_ref = 1.0;
    const bool classic = st.schedule == kernel_schedule::classic;
    eye_.init_radius_mm = st.initial_radius_mm > 0.0 ? st.initial_radius_mm : classic ? r0_ : 0.0;
    eye_.init_cone_deg = st.initial_cone_deg > 0.0 ? st.initial_cone_deg : classic ? 20.0 : 0.0;
    eye_.r_floor_mm = 1e-6 * diag_;
    eye_.r_max_mm = 0.1 * diag_;
    eye_.s_max = 0.25;  // 30 degrees
    camera_limits_.r2_min = eye_.r_floor_mm * eye_.r_floor_mm;
    camera_limits_.r2_max = std::max(eye_.r_max_mm, eye_.init_radius_mm) *
                            std::max(eye_.r_max_mm, eye_.init_radius_mm);
    camera_limits_.s_min = 1e-12;
    camera_limits_.s_max = std::max(0.25, std::pow(std::sin(deg_to_rad(eye_.init_cone_deg)), 2));
    base_ = tracer(s, photon_settings()).make_tallies();
    if (auto_ && st.guiding) guide_ = primary_guide(layout_.camera_images());
    epoch_index_.assign(size_t(st.replicates), 0.0);
  }

  void restore(const std::string& state) override {
    byte_reader r(state);
    // Checked before it becomes an int: the pass loop starts from it.
    const uint64_t first = r.u64();
    if (first > (st_.passes > 0 ? uint64_t(st_.passes) : uint64_t(1'000'000'000)))
      throw checkpoint_error("checkpoint: its pass count does not fit the run");
    first_pass_ = int(first);
    std::vector<double> k = r.f64s();
    if (k.size() != kernels_.size() * kernel_state::size)
      throw checkpoint_error("checkpoint does not fit this scene and solver: " +
                             std::to_string(k.size() / kernel_state::size) + " kernels, expected " +
                             std::to_string(kernels_.size()));
    // Kernel sizes feed the hash grid's cell size and integer cell coordinates: a damaged or
    // crafted state must not reach them.
    for (double x : k)
      if (!std::isfinite(x)) throw checkpoint_error("checkpoint holds a non-finite kernel value");
    for (size_t i = 0; i < kernels_.size(); ++i) {
      const double* ki = &k[i * kernel_state::size];
      if (ki[0] < 0.0 || ki[1] < 0.0 || ki[1] > 1.0 || ki[9] < 0.0 || ki[11] < 0.0 ||
          ki[11] > double(first))  // a kernel's pass count is at most the run's
        throw checkpoint_error("checkpoint holds an impossible kernel (radius, cone or count)");
      kernels_[i].load(ki);
    }
    try {
      stats_.restore(r.f64s());
      technique_.restore(r.f64s());
      cell_hist_.restore(r.f64s());
      cell_path_.restore(r.f64s());
    } catch (const std::invalid_argument& e) {
      throw checkpoint_error(std::string("checkpoint does not fit: ") + e.what());
    }
    try {
      split_.restore(r.f64s());
    } catch (const std::invalid_argument& e) {
      throw checkpoint_error(std::string("checkpoint does not fit: ") + e.what());
    }
    for (std::vector<double>* v : {&odds_, &hits_, &init_kernel_, &cell_weight_, &path_on_,
                                   &light_, &cell_hits_, &split_hits_,
                                   &sample_weight_}) {
      std::vector<double> x = r.f64s();
      if (x.size() != v->size()) throw checkpoint_error("checkpoint does not fit this scene");
      *v = std::move(x);
    }
    eye_segments_ = r.u64();
    pass_photons_ = r.u64();
    eye_samples_ = int(r.u64());
    last_target_ = r.f64();
    eye_index_ = r.f64s();
    if (eye_samples_ < 1 || eye_index_.size() != size_t(st_.replicates))
      throw checkpoint_error("checkpoint does not fit this solver");
    for (double x : eye_index_)  // sample indices, turned into integers
      if (!(x >= 0.0 && x < 9e15)) throw checkpoint_error("checkpoint holds an impossible sample index");
    guide_samples_ = r.f64();
    epoch_index_ = r.f64s();
    if (epoch_index_.size() != eye_index_.size() || !(guide_samples_ >= 0.0 && guide_samples_ < 9e15))
      throw checkpoint_error("checkpoint does not fit this solver");
    for (size_t i = 0; i < epoch_index_.size(); ++i)
      if (!(epoch_index_[i] >= 0.0 && epoch_index_[i] <= eye_index_[i]))
        throw checkpoint_error("checkpoint holds an impossible sample index");
    try {
      guide_.restore(r.f64s());
    } catch (const std::invalid_argument& e) {
      throw checkpoint_error(std::string("checkpoint does not fit: ") + e.what());
    }
    const trace_result t = read_tallies(r, empty_trace_result(s_, st_.batches));
    base_.ledger = t.ledger;
    base_.detectors = t.detectors;
    base_.far_fields = t.far_fields;
    base_.angular = t.angular;
    base_.batch_photons = t.batch_photons;
    base_.segments = t.segments;
    if (!r.at_end()) throw checkpoint_error("checkpoint has trailing bytes");
  }

  solver_output run(const run_control& c) override {
    const auto start = std::chrono::steady_clock::now();
    const int threads = st_.threads > 0 ? st_.threads : tbb::info::default_concurrency();
    tbb::task_arena arena(threads);
    const trace_settings photon_st = photon_settings();  // the tracer keeps a reference
    tracer tr(s_, photon_st);
    tr.mis_max_vertices = st_.max_depth;
    tbb::enumerable_thread_specific<tallies> local([&] { return tr.make_tallies(); });
    std::vector<slot_record> rec(slots_);
    std::vector<vec3> positions(slots_), axes(slots_);
    std::vector<double> radii(slots_), sin_outer(slots_);
    std::vector<std::atomic<uint64_t>> counters(counter_offset_.back());
    std::vector<std::atomic<uint64_t>> cell_counts(count_cells_ ? layout_.detector_points() : 0);
    std::vector<double> cell_path(auto_ ? layout_.detector_points() : 0);
    std::vector<uint64_t> slot_segments(slots_ + cell_path.size(), 0);
    visible_point_grid grid;
    const int R = st_.replicates;
    const surface_regions& regions = s_.regions();

    const auto step = [&](int p) {
      const int r = p % R;
      eye_.photon_count = double(pass_photons_);
      eye_.eye_samples = double(eye_samples_);
      const uint64_t photon_segments_before = photon_segments(local);
      uint64_t eye_before = 0;
      for (uint64_t n : slot_segments) eye_before += n;
      const uint64_t seed = hash_combine(st_.seed, uint64_t(r));
      // Replicate r's stratified sequences continue where its last pass stopped.
      const uint64_t index = uint64_t(eye_index_[size_t(r)]);
      if (r == 0 && guide_.rebuild_if_due(guide_samples_)) epoch_index_ = eye_index_;
      const uint64_t path_seed = guide_.epoch_seed(seed);
      const uint64_t path_index = index - uint64_t(epoch_index_[size_t(r)]);
      eye_index_[size_t(r)] += double(eye_samples_);
      if (guide_.active()) guide_samples_ += double(eye_samples_);
      // Pass weights: camera pixels by their eye samples; detector cells by the photons when
      // their histogram carries most of the weight.
      stats_.set_pass_weight(1, double(eye_samples_));
      stats_.set_pass_weight(0, histogram_weighted() ? double(pass_photons_) / double(photons_) : 1.0);
      arena.execute([&] {
        // 1. Eye paths.
        tbb::parallel_for(tbb::blocked_range<size_t>(0, slots_, 64), [&](const auto& range) {
          set_ftz();
          for (size_t k = range.begin(); k != range.end(); ++k) {
            rec[k] = eye_slot(k, seed, index, eye_);
            slot_segments[k] += rec[k].eye.segments;
            // The merging sample's uniform lens point tells the guide what an eye path found.
            if (k >= detector_slots_ && guide_.active() && rec[k].guide_cell >= 0)
              guide_.record(k - detector_slots_, rec[k].guide_cell, rec[k].eye.direct + rec[k].eye.suffix_u);
            // auto: path-traced samples of the pixel besides its merging sample.
            if (k >= detector_slots_ && eye_samples_ > 1) {
              const size_t q = layout_.detector_points() + (k - detector_slots_);
              const point_ref ref = layout_.locate(q);
              double sum = 0.0;
              const bool guided = guide_.guided(k - detector_slots_);
              stream_keys keys(guided ? path_seed : seed, q);
              for (int j = 1; j < eye_samples_; ++j) {
                sample_stream u(keys, (guided ? path_index : index) + uint64_t(j));
                sum += ps_.camera_sample(ref.index, ref.local, u, slot_segments[k], &guide_,
                                         k - detector_slots_);
              }
              rec[k].extra = sum;
            }
            const visible_point& vp = rec[k].eye.vp;
            positions[k] = vp.p;
            radii[k] = vp.kind == vp_kind::none ? 0.0 : std::sqrt(2.0 * vp.r2);
            axes[k] = vp.kind == vp_kind::cone ? vp.ws : vec3::Zero();
            sin_outer[k] = vp.kind == vp_kind::cone ? std::sqrt(std::min(1.0, 2.0 * vp.s)) : 1.0;
          }
        });
        if (auto_)
          tbb::parallel_for(tbb::blocked_range<size_t>(0, cell_path.size(), 64), [&](const auto& range) {
            set_ftz();
            for (size_t q = range.begin(); q != range.end(); ++q) {
              const point_ref ref = layout_.locate(q);
              if (path_on_[ref.index] == 0.0) continue;
              sample_stream u(hash_combine(seed, 0x7a1ull), q, index);
              cell_path[q] = ps_.detector_sample(ref.index, ref.local, u, slot_segments[slots_ + q]);
            }
          });
        for (auto& n : counters) n.store(0, std::memory_order_relaxed);
        for (auto& n : cell_counts) n.store(0, std::memory_order_relaxed);
        grid.build(positions, radii, axes, sin_outer);

        // 2. Photons.
        const uint64_t chunk = 1024, n = pass_photons_;
        const uint64_t chunks = (n + chunk - 1) / chunk;
        // The run-wide index of the pass's first photon (pass sizes adapt in auto, so not p x
        // n): the photons emitted so far, resumed runs included.
        uint64_t run_first = base_.ledger.emitted;
        for (const tallies& t : local) run_first += t.ledger.emitted;
        tbb::parallel_for(tbb::blocked_range<uint64_t>(0, chunks, 1), [&](const auto& range) {
          set_ftz();
          tallies& t = local.local();
          const auto hook = [&](const ray_hit& h, const vec3& d, double q) {
            if (count_cells_) count_cell(h, d, cell_counts);
            const int region = regions.region(h.geom, h.prim);
            grid.for_each_candidate(h.p, -d, [&](uint32_t k) { merge(k, h, d, q, region, rec, counters); });
          };
          for (uint64_t ch = range.begin(); ch != range.end(); ++ch)
            for (uint64_t i = ch * chunk; i < std::min(n, (ch + 1) * chunk); ++i) {
              const uint64_t global = uint64_t(p) * n + i;
              tr.trace_photon<true>(hash_combine(0x9e0f0a11ull + uint64_t(p), i), run_first + i,
                                    int(global % uint64_t(st_.batches)), t, hook);
            }
        });

        // 3. Estimates and next kernels.
        tbb::parallel_for(tbb::blocked_range<size_t>(0, layout_.points(), 64), [&](const auto& range) {
          for (size_t q = range.begin(); q != range.end(); ++q)
            update_point(q, r, rec, counters, cell_counts, cell_path);
        });
      });
      stats_.finish_pass(r);
      technique_.finish_pass(r);
      split_.finish_pass(r);
      if (auto_) {
        cell_hist_.finish_pass(r);
        cell_path_.finish_pass(r);
        update_weights(p + 1);
      }
      if (adapt_photons_) {
        uint64_t eye_after = 0, merge_eye = 0;
        for (uint64_t n : slot_segments) eye_after += n;
        for (size_t k = detector_slots_; k < slots_; ++k) merge_eye += rec[k].eye.segments;
        const double eye = double(eye_after - eye_before);
        adapt_photon_count(p + 1, double(photon_segments(local) - photon_segments_before),
                           double(merge_eye), std::max(0.0, eye - double(merge_eye)));
      }
      if ((p + 1) % R == 0) update_sample_weights(p + 1);
    };
    const auto snapshot = [&](int passes_done) {
      // This run's eye segments are counted per slot until the end: the checkpoint carries them.
      const uint64_t before = eye_segments_;
      for (uint64_t n : slot_segments) eye_segments_ += n;
      auto snap = state(passes_done, local);
      eye_segments_ = before;
      return snap;
    };
    const pass_loop_result loop =
        run_pass_loop(first_pass_, st_.passes, R, st_, c, step,
                      [&] { return layout_.worst_relative_error(stats_, st_.confidence); }, snapshot);

    solver_output out;
    out.method = st_.method;
    out.passes_done = loop.passes_done;
    out.complete = loop.complete;
    out.stopped_by = loop.stopped_by;
    layout_.summarize(stats_, st_.confidence, auto_ ? "auto" : "sppm", out);
    for (size_t d = 0; d < out.detectors.size(); ++d) {
      if (!auto_) {
        if (s_.detectors()[d].receiver) out.detectors[d].estimator = "histogram";
        continue;
      }
      const size_t first = layout_.detector_offset(d), cells = size_t(s_.detectors()[d].cell_count());
      double share = 0.0;
      for (size_t q = first; q < first + cells; ++q) share += 1.0 - cell_weight_[q];
      out.detectors[d].path_share = share / double(cells);
      out.detectors[d].estimator = share > 0.0 ? "histogram+path" : "histogram";
    }
    kernel_summary(out);
    out.photons = photons_so_far(local);
    out.photons.photon_flux_lm = s_.total_flux_lm() / double(std::max<uint64_t>(1, out.photons.ledger.emitted));
    out.photons.photons_requested = st_.passes > 0 && !adapt_photons_ ? uint64_t(st_.passes) * photons_
                                                                      : out.photons.ledger.emitted;
    out.photons.complete = out.complete;
    out.eye_segments = eye_segments_;
    for (uint64_t n : slot_segments) out.eye_segments += n;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.photons.seconds = out.seconds;
    return out;
  }

 private:
  trace_settings photon_settings() const {
    trace_settings t;
    t.seed = st_.seed;
    t.max_bounces = st_.max_bounces;
    t.batches = st_.batches;
    return t;
  }

  // --- Eye phase -------------------------------------------------------------------------

  slot_record eye_slot(size_t k, uint64_t seed, uint64_t index, const eye_tracer_settings& eye) const {
    slot_record sr;
    if (k < detector_slots_) {
      size_t d = 0;
      while (d + 1 < detector_slot_.size() && k >= detector_slot_[d + 1]) ++d;
      const auto& det = s_.detectors()[d];
      const int sub = detector_sub_[d];
      const size_t local = k - detector_slot_[d];
      const int cell = int(local / size_t(sub * sub)), j = int(local % size_t(sub * sub));
      sample_stream u(hash_combine(seed, 0xd37ull), k, index);
      const auto [jx, jy] = u.get2d();
      const double cw = det.width / det.nx, ch = det.height / det.ny;
      sr.x = -0.5 * det.width + (cell % det.nx + (j % sub + jx) / sub) * cw;
      sr.y = -0.5 * det.height + (cell / det.nx + (j / sub + jy) / sub) * ch;
      visible_point& vp = sr.eye.vp;
      vp.kind = vp_kind::detector;
      vp.p = det.surface_point(sr.x, sr.y);
      vp.n = det.front_normal(sr.x, sr.y);
      vp.weight = 1.0;
      vp.r2 = kernels_[k].r2;
      vp.surface = detector_surface_[d];
      vp.norm_m2 = detector_norm(d, sr.x, sr.y, vp.r2);
      return sr;
    }
    const size_t q = layout_.detector_points() + (k - detector_slots_);
    const point_ref ref = layout_.locate(q);
    const luminance_camera& cam = s_.cameras()[ref.index];
    sample_stream u(seed, q, index);
    const auto [jx, jy, lu, lv] = u.get4d();
    const bool meter = cam.kind == camera_kind::meter;
    sr.guide_cell = cam.aperture_radius_mm > 0.0 ? guide_.cell_of(lu, lv) : -1;
    const double x = meter ? jx : ref.local % cam.width + jx;
    const double y = meter ? jy : ref.local / cam.width + jy;
    sr.eye = trace_camera_sample(s_, eye, ref.index, camera_media_[ref.index], x, y, lu, lv,
                                 kernels_[k], odds_[k - detector_slots_], u);
    return sr;
  }

  // The part of a disc of squared radius r2 around (x, y) that lies on detector d (m^2):
  // photons only land on the detector (a cylinder has no edge around its circumference).
  double detector_norm(size_t d, double x, double y, double r2) const {
    const auto& det = s_.detectors()[d];
    const double y_edge = det.shape == detector_shape::cylinder ? HUGE_VAL : 0.5 * det.height;
    return 1e-6 * disc_rect_overlap(x, y, std::sqrt(r2), -0.5 * det.width, 0.5 * det.width,
                                    -y_edge, y_edge);
  }

  // --- Photon phase ----------------------------------------------------------------------

  void count_cell(const ray_hit& h, const vec3& d, std::vector<std::atomic<uint64_t>>& cells) const {
    const int det = s_.surfaces()[h.surface].detector;
    if (det < 0 || d.dot(h.ng) >= 0.0) return;
    cells[layout_.detector_offset(size_t(det)) + size_t(frames_[size_t(det)].cell(h.p))].fetch_add(
        1, std::memory_order_relaxed);
  }

  void merge(uint32_t k, const ray_hit& h, const vec3& d, double q, int region,
             const std::vector<slot_record>& rec, std::vector<std::atomic<uint64_t>>& counters) const {
    const visible_point& vp = rec[k].eye.vp;
    if (vp.surface != h.surface || d.dot(vp.n) >= 0.0) return;
    if (vp.kind != vp_kind::detector && vp.region != region) return;
    const double d2 = (h.p - vp.p).squaredNorm();
    double sin2 = 0.0, s = 1.0;
    if (vp.kind == vp_kind::cone) {
      const double c = -d.dot(vp.ws);
      if (c <= 0.0) return;
      sin2 = std::max(0.0, 1.0 - c * c);
      s = vp.s;
    }
    int j, l;
    if (!kernel_bin(d2, vp.r2, sin2, s, j, l)) return;
    const size_t off = counter_offset_[k];
    if (vp.kind == vp_kind::detector) {
      counters[off + size_t(j)].fetch_add(uint64_t(fixed_one), std::memory_order_relaxed);
      return;
    }
    double w = 1.0;
    if (vp.mis_a > 0.0 && q > 0.0) {
      const double X = vp.mis_a * q;
      w = X / (1.0 + X);
    }
    const size_t bin = size_t(j * kernel_levels + l);
    counters[off + bin].fetch_add(uint64_t(std::llround(w * fixed_one)), std::memory_order_relaxed);
    counters[off + 9 + bin].fetch_add(uint64_t(fixed_one), std::memory_order_relaxed);
    if (j <= 1 && l <= 1 && q != 0.0)
      counters[off + (q > 0.0 ? 18 : 19)].fetch_add(uint64_t(fixed_one), std::memory_order_relaxed);
  }

  // --- Update ----------------------------------------------------------------------------

  static void read_bins(const std::vector<std::atomic<uint64_t>>& c, size_t off,
                        double bins[kernel_levels][kernel_levels]) {
    for (int j = 0; j < kernel_levels; ++j)
      for (int l = 0; l < kernel_levels; ++l)
        bins[j][l] = double(c[off + size_t(j * kernel_levels + l)].load(std::memory_order_relaxed)) / fixed_one;
  }

  void update_point(size_t q, int r, const std::vector<slot_record>& rec,
                    const std::vector<std::atomic<uint64_t>>& counters,
                    const std::vector<std::atomic<uint64_t>>& cell_counts,
                    const std::vector<double>& cell_path) {
    const double photon_flux = s_.total_flux_lm() / double(pass_photons_);
    if (q < layout_.detector_points()) {
      const point_ref ref = layout_.locate(q);
      const auto& det = s_.detectors()[ref.index];
      if (auto_ || det.receiver) {
        const double lux_per_photon = photon_flux * det.lux_per_lm(ref.local);
        const double H = double(cell_counts[q].load(std::memory_order_relaxed)) * lux_per_photon;
        if (!auto_) {  // sppm, a surface receiver: the histogram
          stats_.add(q, r, H);
          return;
        }
        cell_hist_.add(q, r, H);
        double v = H;
        if (path_on_[ref.index] != 0.0) {
          cell_path_.add(q, r, cell_path[q]);
          cell_hits_[q] += cell_path[q] > 0.0;
          v = cell_weight_[q] * H + (1.0 - cell_weight_[q]) * cell_path[q];
        }
        stats_.add(q, r, v);
        return;
      }
      // sppm: the mean of the cell's visible points.
      const int sub = detector_sub_[ref.index];
      const size_t first = detector_slot_[ref.index] + size_t(ref.local) * size_t(sub * sub);
      double v = 0.0, b = 0.0;
      for (size_t k = first; k < first + size_t(sub * sub); ++k) {
        const visible_point& vp = rec[k].eye.vp;
        const size_t off = counter_offset_[k];
        const double c0 = double(counters[off].load()) / fixed_one;
        const double c1 = c0 + double(counters[off + 1].load()) / fixed_one;
        const double c2 = c1 + double(counters[off + 2].load()) / fixed_one;
        const double n1 = vp.norm_m2, n2 = detector_norm(ref.index, rec[k].x, rec[k].y, 2.0 * vp.r2);
        const double n0 = detector_norm(ref.index, rec[k].x, rec[k].y, 0.5 * vp.r2);
        const double L0 = n0 > 0.0 ? photon_flux * c0 / n0 : 0.0;
        const double L1 = n1 > 0.0 ? photon_flux * c1 / n1 : 0.0;
        const double L2 = n2 > 0.0 ? photon_flux * c2 / n2 : 0.0;
        v += L1;
        b += kernels_[k].bias_factor(0) * (L2 - L1);
        kernels_[k].add_differences(0, L2 - L1, L1 - L0);
        kernel_tally t;
        double bins[kernel_levels][kernel_levels] = {{0, 0, c0}, {0, 0, c1 - c0}, {0, 0, c2 - c1}};
        t.accumulate_bins(bins);
        const double areas[kernel_levels] = {n0, n1, n2};
        t.set_measures(areas, false);
        t.clip = n1 / (1e-6 * pi * vp.r2) * double(pass_photons_) / double(photons_);
        kernel_limits lim;
        lim.r2_min = 1e-12;
        lim.r2_max = detector_r2_max_[ref.index];
        adapt(kernels_[k], t, false, lim);
      }
      const double inv = 1.0 / double(sub * sub);
      stats_.add(q, r, v * inv, b * inv);
      return;
    }
    const size_t pix = q - layout_.detector_points();
    const size_t k = detector_slots_ + pix;
    const eye_record& e = rec[k].eye;
    const visible_point& vp = e.vp;
    double v = e.direct + e.suffix_w, b = 0.0, f_merge = 0.0, merged = 0.0, only = 0.0;
    if (vp.kind == vp_kind::cone || vp.kind == vp_kind::diffuse) {
      const bool cone = vp.kind == vp_kind::cone;
      const size_t off = counter_offset_[k];
      double wb[kernel_levels][kernel_levels], ub[kernel_levels][kernel_levels];
      read_bins(counters, off, wb);
      read_bins(counters, off + 9, ub);
      kernel_tally tw, tu;
      tw.accumulate_bins(wb);
      tu.accumulate_bins(ub);
      tw.set_measures(vp.area_mm2, cone);
      tu.set_measures(vp.area_mm2, cone);
      // Kernel measure on the surface x photons, relative to the first pass's photon count.
      tu.clip = vp.area_mm2[1] / (pi * vp.r2) * double(pass_photons_) / double(photons_);
      const double scale = vp.norm_m2 > 0.0 ? vp.weight * photon_flux / vp.norm_m2 : 0.0;
      const int top = kernel_levels - 1;
      const auto L = [&](int J, int K) { return tw.m[J][K] > 0.0 ? scale * tw.c[J][K] / tw.m[J][K] : 0.0; };
      kernel_state& ks = kernels_[k];
      if (cone) {
        merged = L(1, 1);
        const double ds = L(2, 1) - merged, da = L(1, 2) - merged;
        b = ks.bias_factor(0) * ds + ks.bias_factor(1) * da;
        ks.add_differences(0, ds, merged - L(0, 1));
        ks.add_differences(1, da, merged - L(1, 0));
      } else {
        merged = L(1, top);
        const double ds = L(2, top) - merged;
        b = ks.bias_factor(0) * ds;
        ks.add_differences(0, ds, merged - L(0, top));
      }
      v += merged;
      f_merge = scale * double(counters[off + 18].load()) / fixed_one;
      // Light no eye path can find (point and beam sources through specular chains).
      only = std::min(merged, scale * double(counters[off + 19].load()) / fixed_one);
      if (ks.initialized == 0.0) {
        ks.initialized = 1.0;
        init_kernel_[2 * pix] = std::sqrt(vp.r2);
        init_kernel_[2 * pix + 1] = cone ? std::asin(std::sqrt(vp.s)) : 0.0;
      }
      ks.r2 = vp.r2;
      if (cone) ks.s = vp.s;
      adapt(ks, tu, cone, camera_limits_);
    }
    if (!auto_ || eye_samples_ < 2) {
      stats_.add(q, r, v, b);
      return;
    }
    // auto: the merging sample's light that path tracing could find too (all but `only`) and
    // the pass's path-traced samples estimate the same thing. Where path samples are the
    // efficient side (E > 2) every sample counts the same: their variance estimates from a few
    // dozen passes are not good enough to weight them apart (on the rod of DESIGN.md that
    // cost 2x in MSE). Where merging is (E = 2, one path sample), the two are weighted by
    // their inverse variances from earlier rounds.
    const double rest = v - only, path = rec[k].extra / double(eye_samples_ - 1);
    const double w0 = sample_weight_[pix] >= 0.0 && eye_samples_ == 2 ? sample_weight_[pix]
                                                                      : 1.0 / double(eye_samples_);
    stats_.add(q, r, only + w0 * rest + (1.0 - w0) * path, w0 * b);
    split_.add(2 * pix, r, rest);
    split_.add(2 * pix + 1, r, path);
    technique_.add(2 * pix, r, e.suffix_u);
    technique_.add(2 * pix + 1, r, f_merge);
    hits_[2 * pix] += e.suffix_u > 0.0;
    hits_[2 * pix + 1] += f_merge > 0.0;
    split_hits_[2 * pix] += rest > 0.0;
    split_hits_[2 * pix + 1] += path > 0.0;
    light_[2 * pix] += only + w0 * rest + (1.0 - w0) * path;
    light_[2 * pix + 1] += only;
  }

  void adapt(kernel_state& ks, const kernel_tally& t, bool cone, const kernel_limits& lim) {
    if (st_.schedule == kernel_schedule::classic)
      classic_kernel(ks, t, cone, cone ? st_.alpha_cone : st_.alpha);
    else
      adapt_kernel(ks, t, cone, int(ks.passes), lim);
  }

  // After a pass (auto): the MIS odds of every pixel and the histogram weights of the cells,
  // from the passes so far (never from the pass they will be used in).
  void update_weights(int passes_done) {
    const int R = st_.replicates;
    // After complete rounds only: the variances change slowly, and every replicate is full.
    if (passes_done < R || passes_done % R != 0) return;
    const double n = double(passes_done);
    const size_t pixels = odds_.size();
    for (size_t pix = 0; pix < pixels; ++pix) {
      double v_eye = technique_.effective_variance(2 * pix);
      double v_merge = technique_.effective_variance(2 * pix + 1);
      const double m_eye = technique_.mean(2 * pix), m_merge = technique_.mean(2 * pix + 1);
      if (!(m_eye > 0.0) && !(m_merge > 0.0)) continue;  // no shared paths seen yet
      // Rare successes: a technique that found the paths a few times has a variance its few
      // samples cannot show; take at least the Bernoulli one, mu^2 (1 - p) / p.
      const double mu = std::max(m_eye, m_merge);
      for (int t = 0; t < 2; ++t) {
        const double p = (hits_[2 * pix + size_t(t)] + 0.5) / (n + 1.0);
        double& v = t == 0 ? v_eye : v_merge;
        if (!std::isfinite(v)) v = 0.0;
        if (hits_[2 * pix + size_t(t)] < 16.0) v = std::max(v, mu * mu * (1.0 - p) / p);
      }
      const kernel_state& ks = kernels_[detector_slots_ + pix];
      const kernel_bias_model bm = bias_model(ks, true);
      const double bias = (bm.rho_s * ks.r2 + bm.rho_a * ks.s) * m_merge;
      const double w = v_eye / (v_eye + v_merge + n * bias * bias);
      if (!std::isfinite(w)) continue;
      const double wc = std::clamp(w, 1e-4, 1.0 - 1e-4);
      odds_[pix] = wc / (1.0 - wc);
    }
    for (size_t d = 0; d < s_.detectors().size(); ++d) {
      if (path_on_[d] == 0.0) continue;
      const size_t first = layout_.detector_offset(d), cells = size_t(s_.detectors()[d].cell_count());
      double share = 0.0;
      for (size_t q = first; q < first + cells; ++q) {
        const double lux_per_photon = s_.total_flux_lm() / double(pass_photons_) *
                                      s_.detectors()[d].lux_per_lm(int(q - first));
        // Poisson floor for the histogram: a cell that saw few photons has at least their noise.
        const double mh = cell_hist_.mean(q);
        double vh = cell_hist_.effective_variance(q), vp = cell_path_.effective_variance(q);
        vh = std::max(std::isfinite(vh) ? vh : 0.0, lux_per_photon * (mh + 0.5 * lux_per_photon));
        if (!std::isfinite(vp)) vp = HUGE_VAL;
        // Path samples that rarely find light (a detector lit only through diffuse bounces or
        // beams) show little spread: at least the Bernoulli variance of their hits.
        const double mu = std::max(mh, cell_path_.mean(q));
        const double p = (cell_hits_[q] + 0.5) / (double(passes_done) + 1.0);
        if (cell_hits_[q] < 16.0) vp = std::max(vp, mu * mu * (1.0 - p) / p);
        const double w = vp / (vh + vp);
        cell_weight_[q] = std::isfinite(w) ? w : 1.0;
        share += 1.0 - cell_weight_[q];
      }
      // Path samples that carry almost no weight only cost time.
      if (passes_done >= 2 * R && share / double(cells) < 0.02) {
        path_on_[d] = 0.0;
        for (size_t q = first; q < first + cells; ++q) cell_weight_[q] = 1.0;
      }
    }
  }

  bool histogram_weighted() const {
    if (!adapt_photons_ || cell_weight_.empty()) return false;
    double w = 0.0;
    for (double x : cell_weight_) w += x;
    return w > 0.5 * double(cell_weight_.size());
  }

  // auto, cameras: per pixel the variance of the merging sample (less the light only photons
  // find, plus its squared bias x passes) and of one path-traced sample, from the passes so
  // far, with the Bernoulli floor for rare successes. Their sums over the image (a[0], a[1]).
  void sample_variances(int passes_done, std::vector<double>& v0, std::vector<double>& vp,
                        double a[2]) const {
    const size_t pixels = odds_.size();
    const double n = double(passes_done), paths = double(std::max(1, eye_samples_ - 1));
    v0.assign(pixels, 0.0);
    vp.assign(pixels, 0.0);
    a[0] = a[1] = 0.0;
    for (size_t pix = 0; pix < pixels; ++pix) {
      double x = split_.effective_variance(2 * pix), y = split_.effective_variance(2 * pix + 1);
      if (!std::isfinite(x)) x = 0.0;
      if (!std::isfinite(y)) y = 0.0;
      y *= paths;  // per path-traced sample (the passes held E - 1 of them)
      const double mu = std::max(split_.mean(2 * pix), split_.mean(2 * pix + 1));
      for (int t = 0; t < 2; ++t) {
        const double hits = split_hits_[2 * pix + size_t(t)], p = (hits + 0.5) / (n + 1.0);
        double& v = t == 0 ? x : y;
        if (hits < 16.0) v = std::max(v, mu * mu * (1.0 - p) / p);
      }
      const kernel_state& ks = kernels_[detector_slots_ + pix];
      const kernel_bias_model bm = bias_model(ks, ks.s > 0.0);
      const double bias = (bm.rho_s * ks.r2 + bm.rho_a * ks.s) * split_.mean(2 * pix);
      v0[pix] = x + n * bias * bias;
      vp[pix] = y;
      a[0] += v0[pix];
      a[1] += vp[pix];
    }
  }

  // Weight of each pixel's merging sample against its E - 1 path-traced samples: inverse
  // variances, from earlier passes only.
  void update_sample_weights(int passes_done) {
    if (!auto_ || eye_samples_ < 2 || passes_done < st_.replicates) return;
    std::vector<double> v0, vp;
    double a[2];
    sample_variances(passes_done, v0, vp, a);
    for (size_t pix = 0; pix < v0.size(); ++pix) {
      const double vpath = vp[pix] / double(eye_samples_ - 1);
      const double w = v0[pix] + vpath > 0.0 ? vpath / (v0[pix] + vpath) : 1.0 / double(eye_samples_);
      sample_weight_[pix] = std::clamp(w, 0.0, 1.0);
    }
  }

  // auto without a given pass size: after every round the ray segments of a pass are split
  // between merging (the photons and each pixel's merging sample) and path-traced samples by
  // their measured efficiency, precision per segment: 1 / (sum of pixel variances x segments).
  // The more efficient side gets most of the work, but merging keeps at least the share of the
  // light only photons find (point and beam sources through specular chains, detector
  // histograms). Path samples first (1 to 63 per pixel and pass), then photons (256 to 256
  // times the first pass), at most 4x either way a round (64x in the first round). Segment
  // counts, not seconds: the run stays a function of the seed.
  void adapt_photon_count(int passes_done, double photon_segments, double merge_eye_segments,
                          double path_segments) {
    const int R = st_.replicates;
    // The first two rounds: variance estimates from fewer than 16 passes miss the rare large
    // contributions of starved kernels and make merging look better than it is.
    const bool early = passes_done < 2 * R;
    if (passes_done >= R && passes_done % R != 0) return;
    double light = 0.0, only = 0.0;
    for (size_t i = 0; i + 1 < light_.size(); i += 2) light += light_[i], only += light_[i + 1];
    std::fill(light_.begin(), light_.end(), 0.0);
    double need = light > 0.0 ? std::clamp(only / light, 0.0, 1.0) : 0.0;
    for (size_t d = 0; d < s_.detectors().size(); ++d) {
      const size_t first = layout_.detector_offset(d), cells = size_t(s_.detectors()[d].cell_count());
      double w = 0.0;
      for (size_t q = first; q < first + cells; ++q) w += cell_weight_[q];
      need = std::max(need, w / double(cells));
    }
    const bool cameras = !s_.cameras().empty();
    const double paths = double(std::max(1, eye_samples_ - 1));
    const double merging = photon_segments + merge_eye_segments;
    const double per_path = cameras ? path_segments / paths : 0.0;
    if (!(merging > 0.0)) return;
    if (!cameras) return;  // detectors alone: the pass size stays
    if (!(per_path > 0.0)) return;
    double target = std::max(need, 0.05);
    if (!early) {
      std::vector<double> v0, vp;
      double a[2];
      sample_variances(passes_done, v0, vp, a);
      if (a[0] > 0.0 && a[1] > 0.0) {
        const double rho = (a[1] * per_path) / (a[0] * merging);  // efficiency of merging / paths
        target = std::max(need, std::clamp(rho / (1.0 + rho), 0.02, 0.98));
      }
    }
    // Damped: the geometric mean with the last round's target (early variance estimates are
    // noisy; a wrong turn costs a whole round).
    if (!early && last_target_ > 0.0) target = std::sqrt(target * last_target_);
    target = std::clamp(target, 0.02, 0.98);
    last_target_ = target;
    const double step = early ? 64.0 : 4.0;
    double f = std::clamp((target / (1.0 - target)) / (merging / (paths * per_path)), 1.0 / step, step);
    // Path samples first, then photons; a pass stays under about 4 million segments (a fraction
    // of a second), so time limits and interrupts keep their precision.
    const int most = std::clamp(int(4e6 / per_path), 1, 63);
    const int E = 1 + std::clamp(int(std::lround(paths / f)), 1, most);
    f *= double(E - 1) / paths;
    eye_samples_ = E;
    const double lo = 256.0, hi = 256.0 * double(photons_);
    pass_photons_ = uint64_t(std::clamp(double(pass_photons_) * f, lo, hi));
  }

  // --- Results and state -----------------------------------------------------------------

  void kernel_summary(solver_output& out) const {
    std::vector<double> r0, t0, r1, t1;
    for (size_t pix = 0; pix < odds_.size(); ++pix) {
      const kernel_state& ks = kernels_[detector_slots_ + pix];
      if (ks.initialized == 0.0) continue;
      r0.push_back(init_kernel_[2 * pix]);
      r1.push_back(std::sqrt(ks.r2));
      if (ks.s > 0.0) {
        t0.push_back(rad_to_deg(init_kernel_[2 * pix + 1]));
        t1.push_back(rad_to_deg(std::asin(std::sqrt(std::min(1.0, ks.s)))));
      }
    }
    const auto median = [](std::vector<double> v) {
      if (v.empty()) return 0.0;
      std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    out.initial_radius_mm = r0.empty() ? r0_ : median(r0);
    out.final_radius_mm = r1.empty() ? r0_ : median(r1);
    out.initial_cone_deg = median(t0);
    out.final_cone_deg = median(t1);
    if (auto_) {
      double share = 0.0;
      int n = 0;
      for (double o : odds_)
        if (o >= 0.0) share += 1.0 / (1.0 + o), ++n;
      out.path_share = n ? share / n : 0.0;
    }
  }

  static uint64_t photon_segments(tbb::enumerable_thread_specific<tallies>& local) {
    uint64_t n = 0;
    for (const tallies& t : local) n += t.segments;
    return n;
  }

  trace_result photons_so_far(tbb::enumerable_thread_specific<tallies>& local) const {
    tallies total = base_;
    for (const tallies& t : local) total.merge(t);
    trace_result r;
    r.batches = int(total.batch_photons.size());
    r.batch_photons = std::move(total.batch_photons);
    r.ledger = std::move(total.ledger);
    r.detectors = std::move(total.detectors);
    r.far_fields = std::move(total.far_fields);
    r.angular = std::move(total.angular);
    r.segments = total.segments;
    return r;
  }

  std::string state(int passes_done, tbb::enumerable_thread_specific<tallies>& local) const {
    byte_writer w;
    w.u64(uint64_t(passes_done));
    std::vector<double> k(kernels_.size() * kernel_state::size);
    for (size_t i = 0; i < kernels_.size(); ++i) kernels_[i].save(&k[i * kernel_state::size]);
    w.f64s(k);
    w.f64s(stats_.state());
    w.f64s(technique_.state());
    w.f64s(cell_hist_.state());
    w.f64s(cell_path_.state());
    w.f64s(split_.state());
    for (const std::vector<double>* v : {&odds_, &hits_, &init_kernel_, &cell_weight_, &path_on_,
                                         &light_, &cell_hits_, &split_hits_,
                                         &sample_weight_})
      w.f64s(*v);
    w.u64(eye_segments_);
    w.u64(pass_photons_);
    w.u64(uint64_t(eye_samples_));
    w.f64(last_target_);
    w.f64s(eye_index_);
    w.f64(guide_samples_);
    w.f64s(epoch_index_);
    w.f64s(guide_.state());
    trace_result t = photons_so_far(local);
    t.photons_requested = st_.passes > 0 && !adapt_photons_ ? uint64_t(st_.passes) * photons_ : t.ledger.emitted;
    write_tallies(w, t);
    return w.bytes();
  }

  const scene& s_;
  const solver_settings st_;
  const bool auto_;
  bool count_cells_ = false;  // photon histograms per cell (auto; sppm's surface receivers)
  point_layout layout_;
  path_sampler ps_;
  eye_tracer_settings eye_;
  kernel_limits camera_limits_;
  uint64_t photons_ = 0;       // photons of the first pass
  uint64_t pass_photons_ = 0;  // photons of the coming pass
  bool adapt_photons_ = false;
  int eye_samples_ = 1;            // auto: eye samples per camera pixel and pass
  double last_target_ = 0.0;       // auto: the last round's share of merging work
  std::vector<double> eye_index_;  // per replicate: eye samples of its sequences used so far
  // auto: lens densities of the camera samples (core/primary_guide.h); guided path samples come
  // from the epoch's scramble, indexed from the replicates' index at its start (see path.cpp).
  primary_guide guide_;
  double guide_samples_ = 0.0;       // camera samples per pixel so far
  std::vector<double> epoch_index_;
  std::vector<double> light_;       // auto, per pixel this round: light, and what only photons find
  replicate_stats split_;           // auto, per pixel: the merging sample (less `only`), path samples
  std::vector<double> split_hits_;  // auto, per pixel: passes in which each found light
  std::vector<double> sample_weight_;  // auto, per pixel: weight of the merging sample (< 0: 1/E)
  double diag_ = 1.0, r0_ = 1.0;
  // Eye slots: sppm detector visible points, then camera pixels.
  size_t detector_slots_ = 0, slots_ = 0;
  std::vector<size_t> detector_slot_;
  std::vector<int> detector_sub_, detector_surface_;
  std::vector<double> detector_r2_max_;
  std::vector<detector_locator> frames_;
  std::vector<media_stack> camera_media_;
  std::vector<size_t> counter_offset_;
  std::vector<kernel_state> kernels_;
  // Statistics across passes.
  replicate_stats stats_;      // per point: value, bias
  replicate_stats technique_;  // auto, per pixel: the eye continuation and the merge, unweighted
  std::vector<double> odds_;   // auto, per pixel: MIS odds (< 0: balance heuristic)
  std::vector<double> hits_;   // auto, per pixel: passes in which each technique found light
  std::vector<double> init_kernel_;  // per pixel: first radius (mm) and cone half-angle (rad)
  replicate_stats cell_hist_, cell_path_;  // auto, per cell: histogram and path values
  std::vector<double> cell_weight_;        // auto, per cell: the histogram's weight
  std::vector<double> cell_hits_;          // auto, per cell: passes whose path sample found light
  std::vector<double> path_on_;            // auto, per detector: path samples still taken
  tallies base_;  // photons of the passes before a resume
  uint64_t eye_segments_ = 0;
  int first_pass_ = 0;
};

}  // namespace

std::unique_ptr<integrator> make_merging_integrator(const scene& s, const solver_settings& st) {
  return std::make_unique<merging_integrator>(s, st);
}

}  // namespace lg
