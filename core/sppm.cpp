#include "core/sppm.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <chrono>
#include <stdexcept>

#include "core/interface.h"
#include "core/photon_transport.h"
#include "core/visible_point_grid.h"

namespace lg {

double disc_rect_overlap(double x, double y, double r, double x0, double x1, double y0, double y1) {
  if (x - r >= x0 && x + r <= x1 && y - r >= y0 && y + r <= y1) return pi * r * r;
  // Integrate the clipped chord over u with x' = x + r sin u: the substitution removes the
  // square-root end singularities, so composite Simpson converges fast.
  const double ua = std::asin(std::clamp((x0 - x) / r, -1.0, 1.0));
  const double ub = std::asin(std::clamp((x1 - x) / r, -1.0, 1.0));
  if (ub <= ua) return 0.0;
  const int n = 512;
  const double h = (ub - ua) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double u = ua + i * h;
    const double c = std::cos(u);
    const double half = r * c;
    const double chord = std::max(0.0, std::min(y1, y + half) - std::max(y0, y - half));
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * chord * r * c;
  }
  return sum * h / 3.0;
}

namespace {

enum class vp_kind : uint8_t { none, detector, diffuse, cone };

// One visible point of the current pass.
struct visible_point {
  vec3 p = vec3::Zero();
  vec3 n = vec3::UnitZ();   // normal on the side photons must arrive from
  vec3 ws = vec3::UnitZ();  // cone axis: the truncated specular direction (towards the light)
  double weight = 0.0;      // eye throughput times BSDF value (diffuse) or specular weight (cone)
  double r2 = 0.0;          // kernel radius^2 this pass (mm^2)
  double cos_theta = -1.0;  // cone half-angle cosine this pass
  double norm_m2 = 1.0;     // kernel normalisation this pass: m^2, times sr for cones
  int surface = -1;
  vp_kind kind = vp_kind::none;
};

// Progressive statistics of one detector cell or camera pixel, kept across passes.
struct point_stats {
  double r2 = 0.0, n = 0.0;                    // surface / detector kernel
  double cone_r2 = 0.0, cone_omc = 0.0, cone_n = 0.0;  // cone kernel: r^2, 1 - cos(theta)
  double sum = 0.0, sum2 = 0.0;                // per-pass estimates
};

struct eye_result {
  visible_point vp;
  double direct = 0.0;  // emission seen along the specular chain, cd/m^2
};

class sppm_solver {
 public:
  sppm_solver(const scene& s, const sppm_settings& st) : s_(s), st_(st) {
    if (st.passes < 1 || st.photons_per_pass < 1) throw std::invalid_argument("sppm: no work");
    if (st.max_specular_depth < 1) throw std::invalid_argument("sppm: max_specular_depth >= 1");
    // Initial kernels. Surfaces: a disc expected to hold ~32 photon hits if one pass's photons
    // spread evenly over all object and detector area (hits are usually denser: many bounces).
    const double area = std::max(s.object_area_mm2(), 1e-6);
    const double diag = std::max(s.bounds().diagonal().norm(), 1e-3);
    r0_ = st.initial_radius_mm > 0.0
              ? st.initial_radius_mm
              : std::min(0.05 * diag, std::sqrt(32.0 * area / (pi * double(st.photons_per_pass))));
    theta0_ = st.initial_cone_deg > 0.0 ? st.initial_cone_deg : 20.0;

    // Detectors: s x s visible points per cell, each jittered in its sub-cell, so that kernels
    // of radius ~r0 cover most of the cell (one small kernel per cell would waste photons)
    // and never exceed half a sub-cell (larger ones blur the table).
    for (size_t d = 0; d < s.detectors().size(); ++d) {
      const auto& det = s.detectors()[d];
      int surf = -1;
      for (size_t k = 0; k < s.surfaces().size(); ++k)
        if (s.surfaces()[k].detector == int(d)) surf = int(k);
      const double cell = std::min(det.width / det.nx, det.height / det.ny);
      const int sub = std::clamp(int(std::ceil(cell / (2.0 * r0_))), 1, 8);
      detector_surface_.push_back(surf);
      cell_m2_.push_back(det.cell_area_mm2() * 1e-6);
      detector_sub_.push_back(sub);
      detector_offset_.push_back(points_);
      cell_offset_.push_back(cells_);
      points_ += size_t(det.cell_count()) * size_t(sub * sub);
      cells_ += size_t(det.cell_count());
    }
    detector_points_ = points_;
    for (const auto& c : s.cameras()) {
      camera_offset_.push_back(points_);
      points_ += size_t(c.pixel_count());
      camera_media_.push_back(s.media_at(c.position));
    }
    stats_.assign(points_, {});
    cell_stats_.assign(cells_, {});
    flux_stats_.assign(s.detectors().size(), {});
    for (size_t d = 0; d < s.detectors().size(); ++d) {
      const auto& det = s.detectors()[d];
      const int sub = detector_sub_[d];
      const double sub_cell = std::min(det.width / det.nx, det.height / det.ny) / sub;
      const double r = st.initial_radius_mm > 0.0 ? r0_ : std::min(r0_, 0.5 * sub_cell);
      for (size_t k = 0; k < size_t(det.cell_count()) * size_t(sub * sub); ++k)
        stats_[detector_offset_[d] + k].r2 = r * r;
    }
    for (size_t c = 0; c < s.cameras().size(); ++c)
      for (int k = 0; k < s.cameras()[c].pixel_count(); ++k) {
        point_stats& ps = stats_[camera_offset_[c] + k];
        ps.r2 = r0_ * r0_;
        ps.cone_r2 = r0_ * r0_;
        ps.cone_omc = 1.0 - std::cos(deg_to_rad(theta0_));
      }
    photon_settings_.seed = st.seed;
    photon_settings_.max_bounces = st.max_bounces;
    photon_settings_.batches = st.batches;
  }

  sppm_result run() {
    const auto start = std::chrono::steady_clock::now();
    const int threads = st_.threads > 0 ? st_.threads : tbb::info::default_concurrency();
    tbb::task_arena arena(threads);
    const tracer tr(s_, photon_settings_);
    tbb::enumerable_thread_specific<tallies> local([&] { return tr.make_tallies(); });
    std::vector<visible_point> vps(points_);
    std::vector<double> direct(points_);
    std::vector<vec3> positions(points_);
    std::vector<double> radii(points_);
    std::vector<std::atomic<uint32_t>> counts(points_);
    visible_point_grid grid;

    sppm_result res;
    tallies base = tr.make_tallies();  // photons of the passes before a resume
    int pass = st_.resume ? restore(*st_.resume, base) : 0;
    for (; pass < st_.passes; ++pass) {
      if (st_.cancel && st_.cancel->load()) {
        if (st_.checkpoint) st_.checkpoint(snapshot(pass, base, local));
        break;
      }
      arena.execute([&] {
        // Eye and detector paths: one visible point per cell and pixel.
        tbb::parallel_for(tbb::blocked_range<size_t>(0, points_, 256), [&](const auto& range) {
          set_ftz();
          for (size_t k = range.begin(); k != range.end(); ++k) {
            const eye_result e = make_visible_point(pass, k);
            vps[k] = e.vp;
            direct[k] = e.direct;
            positions[k] = e.vp.p;
            radii[k] = e.vp.kind == vp_kind::none ? 0.0 : std::sqrt(e.vp.r2);
            counts[k].store(0, std::memory_order_relaxed);
          }
        });
        grid.build(positions, radii);

        // Photons: every surface and detector hit is offered to the nearby visible points.
        const uint64_t chunk = 1024, n = st_.photons_per_pass;
        const uint64_t chunks = (n + chunk - 1) / chunk;
        tbb::parallel_for(tbb::blocked_range<uint64_t>(0, chunks, 1), [&](const auto& range) {
          set_ftz();
          tallies& t = local.local();
          const auto on_hit = [&](const ray_hit& h, const vec3& d) {
            grid.for_each_candidate(h.p, [&](uint32_t k) {
              const visible_point& vp = vps[k];
              if (vp.surface != h.surface || d.dot(vp.n) >= 0.0) return;
              if ((h.p - vp.p).squaredNorm() >= vp.r2) return;
              if (vp.kind == vp_kind::cone && -d.dot(vp.ws) <= vp.cos_theta) return;
              counts[k].fetch_add(1, std::memory_order_relaxed);
            });
          };
          for (uint64_t c = range.begin(); c != range.end(); ++c)
            for (uint64_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) {
              const uint64_t global = uint64_t(pass) * n + i;
              tr.trace(hash_combine(0x9e0f0a11ull + uint64_t(pass), i),
                       int(global % uint64_t(st_.batches)), t, on_hit);
            }
        });
      });
      update_statistics(vps, direct, counts);
      if (st_.progress) st_.progress(pass + 1, st_.passes);
      if (st_.checkpoint && st_.checkpoint_every > 0 && (pass + 1) % st_.checkpoint_every == 0 &&
          pass + 1 < st_.passes)
        st_.checkpoint(snapshot(pass + 1, base, local));
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (st_.time_limit_s > 0.0 && elapsed >= st_.time_limit_s) {
        ++pass;
        break;
      }
    }
    res.passes_done = pass;
    // A time limit is a requested end; only an interruption leaves the run incomplete.
    res.complete = pass == st_.passes || (st_.time_limit_s > 0.0 && !(st_.cancel && st_.cancel->load()));
    finish(res, local, base);
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  }

 private:
  static void set_ftz() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }

  // Visible point k of this pass: a jittered point on a detector cell, or a camera pixel's eye
  // path followed through specular surfaces.
  eye_result make_visible_point(int pass, size_t k) const {
    pcg32 rng(st_.seed, hash_combine(0xe7e0000ull + uint64_t(pass), k));
    eye_result e;
    if (k < detector_points_) {
      const size_t d = detector_of(k);
      const auto& det = s_.detectors()[d];
      const int sub = detector_sub_[d];
      const size_t local = k - detector_offset_[d];
      const int cell = int(local / size_t(sub * sub)), j = int(local % size_t(sub * sub));
      const int ix = cell % det.nx, iy = cell / det.nx;
      const double cw = det.width / det.nx, ch = det.height / det.ny;
      const double x = -0.5 * det.width + (ix + (j % sub + rng.uniform()) / sub) * cw;
      const double y = -0.5 * det.height + (iy + (j / sub + rng.uniform()) / sub) * ch;
      const double r2 = stats_[k].r2, r = std::sqrt(r2);
      e.vp.kind = vp_kind::detector;
      e.vp.p = det.surface_point(x, y);
      e.vp.n = det.front_normal(x, y);
      e.vp.weight = 1.0;
      e.vp.r2 = r2;
      e.vp.surface = detector_surface_[d];
      // Photons only land on the detector: normalise by the part of the disc that lies on it
      // (a cylinder has no edge around its circumference).
      const double y_edge = det.shape == detector_shape::cylinder ? HUGE_VAL : 0.5 * det.height;
      e.vp.norm_m2 =
          1e-6 * disc_rect_overlap(x, y, r, -0.5 * det.width, 0.5 * det.width, -y_edge, y_edge);
      return e;
    }
    for (size_t c = 0; c < camera_offset_.size(); ++c) {
      const auto& cam = s_.cameras()[c];
      if (k < camera_offset_[c] || k >= camera_offset_[c] + size_t(cam.pixel_count())) continue;
      const int pixel = int(k - camera_offset_[c]);
      sample_stream u(st_.seed, k, uint64_t(pass));
      const auto [jx, jy] = u.get2d();
      const auto [lu, lv] = u.get2d();
      const bool meter = cam.kind == camera_kind::meter;
      const camera_ray ray = cam.generate_ray(meter ? jx : pixel % cam.width + jx,
                                              meter ? jy : pixel / cam.width + jy, lu, lv);
      trace_eye(ray.o, ray.d, camera_media_[c], stats_[k], u, e);
      return e;
    }
    return e;
  }

  void trace_eye(vec3 o, vec3 d, media_stack media, const point_stats& ps, sample_stream& rng,
                 eye_result& e) const {
    double beta = 1.0;
    int depth = 0;  // specular vertices so far
    const auto& surfaces = s_.surfaces();
    for (int guard = 0; guard < 100000; ++guard) {
      ray_hit h;
      const bool hit = s_.intersect(o, d, h);
      const double t_hit = hit ? h.t : std::numeric_limits<double>::infinity();
      // Area sources that are not scene geometry are seen directly.
      double t_emit = t_hit;
      const int src = s_.nearest_area_source(o, d, t_emit);
      const int cur = media.top();
      if (cur >= 0 && s_.media()[cur].absorption_per_mm > 0.0)
        beta *= std::exp(-s_.media()[cur].absorption_per_mm * std::min(t_emit, 1e300));
      if (src >= 0) {
        e.direct += beta * s_.sources()[size_t(src)]->luminance_cd_m2();
        return;  // emitters are opaque to the eye
      }
      if (!hit) return;
      const surface& sf = surfaces[h.surface];
      const double cos_d = d.dot(h.ng);
      if (sf.detector >= 0) {
        if (s_.detectors()[size_t(sf.detector)].absorbing) return;  // black to the eye
        o = scene::offset_origin(h.p, h.ng, d);
        continue;
      }
      if (sf.emitter >= 0 && (cos_d < 0.0) == sf.emit_front)
        e.direct += beta * s_.sources()[size_t(sf.emitter)]->luminance_cd_m2();

      const surface_crossing c = resolve_crossing(s_, h, o, d, media);
      const eye_scatter es = s_.materials()[size_t(c.material)]->sample_eye(c.it, rng);
      if (es.kind == eye_scatter::absorbed) return;
      if (es.kind == eye_scatter::diffuse) {
        e.vp.kind = vp_kind::diffuse;
        e.vp.p = h.p;
        e.vp.n = c.it.n;
        e.vp.weight = beta * es.weight;
        e.vp.r2 = ps.r2;
        e.vp.surface = h.surface;
        e.vp.norm_m2 = 1e-6 * pi * ps.r2;
        return;
      }
      ++depth;
      if (depth >= st_.max_specular_depth) {
        if (!st_.cone_gathering) return;  // pbrt-v4 behaviour: the path's light is lost
        const vec3 side = es.dir.dot(h.ng) > 0.0 ? h.ng : vec3(-h.ng);
        const double cos_s = std::abs(es.dir.dot(h.ng));
        // Keep the cone above the horizon, where its projected solid angle is exact:
        // integral of |n.w| over a cap of half-angle theta around w_s = pi sin^2(theta) cos(theta_s).
        // (DESIGN.md's 2 pi (1 - cos theta) |n.w_s| is the same to first order in theta^2.)
        const double theta_s = std::acos(std::min(1.0, cos_s));
        const double theta = std::min(std::acos(1.0 - ps.cone_omc), 0.5 * pi - theta_s);
        if (!(theta > 1e-6)) return;
        const double sin_t = std::sin(theta);
        e.vp.kind = vp_kind::cone;
        e.vp.p = h.p;
        e.vp.n = side;
        e.vp.ws = es.dir;
        e.vp.cos_theta = std::cos(theta);
        e.vp.weight = beta * es.weight;
        e.vp.r2 = ps.cone_r2;
        e.vp.surface = h.surface;
        e.vp.norm_m2 = 1e-6 * pi * ps.cone_r2 * pi * sin_t * sin_t * cos_s;
        return;
      }
      beta *= es.weight;
      if (es.transmitted) media = c.after;
      d = es.dir;
      o = scene::offset_origin(h.p, h.ng, d);
    }
  }

  void update_statistics(const std::vector<visible_point>& vps, const std::vector<double>& direct,
                         const std::vector<std::atomic<uint32_t>>& counts) {
    // Each photon of a pass carries the whole source flux; the pass estimate averages them.
    const double photon_flux = s_.total_flux_lm() / double(st_.photons_per_pass);
    std::vector<double> pass_flux(detector_offset_.size(), 0.0);
    std::vector<double> pass_cell(cells_, 0.0);
    for (size_t k = 0; k < points_; ++k) {
      const visible_point& vp = vps[k];
      point_stats& ps = stats_[k];
      const double m = double(counts[k].load(std::memory_order_relaxed));
      double est = direct[k];
      if (vp.kind != vp_kind::none && vp.norm_m2 > 0.0) est += vp.weight * m * photon_flux / vp.norm_m2;
      if (k < detector_points_) {
        // A cell's estimate is the mean of its visible points.
        const size_t d = detector_of(k);
        const double share = est / double(detector_sub_[d] * detector_sub_[d]);
        pass_cell[cell_offset_[d] + (k - detector_offset_[d]) / size_t(detector_sub_[d] * detector_sub_[d])] += share;
        pass_flux[d] += share * cell_m2_[d];
      } else {
        ps.sum += est;
        ps.sum2 += est * est;
      }
      if (m <= 0.0) continue;
      if (vp.kind == vp_kind::cone) {
        const double s = (ps.cone_n + st_.alpha_cone * m) / (ps.cone_n + m);
        ps.cone_r2 *= std::sqrt(s);
        ps.cone_omc *= std::sqrt(s);
        ps.cone_n += st_.alpha_cone * m;
      } else if (vp.kind != vp_kind::none) {
        ps.r2 *= (ps.n + st_.alpha * m) / (ps.n + m);
        ps.n += st_.alpha * m;
      }
    }
    for (size_t c = 0; c < cells_; ++c) {
      cell_stats_[c].sum += pass_cell[c];
      cell_stats_[c].sum2 += pass_cell[c] * pass_cell[c];
    }
    for (size_t d = 0; d < pass_flux.size(); ++d) {
      flux_stats_[d].sum += pass_flux[d];
      flux_stats_[d].sum2 += pass_flux[d] * pass_flux[d];
    }
  }

  size_t detector_of(size_t k) const {
    size_t d = 0;
    while (d + 1 < detector_offset_.size() && k >= detector_offset_[d + 1]) ++d;
    return d;
  }

  // Every statistic in a fixed order: visible points, detector cells, detector fluxes.
  std::vector<point_stats*> all_stats() {
    std::vector<point_stats*> v;
    for (auto* group : {&stats_, &cell_stats_, &flux_stats_})
      for (point_stats& ps : *group) v.push_back(&ps);
    return v;
  }

  // The photon tallies of every pass so far: those before a resume plus each thread's.
  static trace_result photons_so_far(const tallies& base,
                                     tbb::enumerable_thread_specific<tallies>& local) {
    tallies total = base;
    for (const tallies& t : local) total.merge(t);
    trace_result r;
    r.batches = int(total.batch_photons.size());
    r.batch_photons = std::move(total.batch_photons);
    r.ledger = std::move(total.ledger);
    r.detectors = std::move(total.detectors);
    r.segments = total.segments;
    return r;
  }

  sppm_state snapshot(int passes_done, const tallies& base,
                      tbb::enumerable_thread_specific<tallies>& local) {
    sppm_state s;
    s.passes_done = passes_done;
    for (const point_stats* ps : all_stats())
      s.statistics.insert(s.statistics.end(), {ps->r2, ps->n, ps->cone_r2, ps->cone_omc,
                                               ps->cone_n, ps->sum, ps->sum2});
    s.photons = photons_so_far(base, local);
    return s;
  }

  // Loads a snapshot; returns the pass to continue from.
  int restore(const sppm_state& s, tallies& base) {
    std::vector<point_stats*> v = all_stats();
    if (s.statistics.size() != 7 * v.size())
      throw std::invalid_argument("checkpoint does not fit this scene and solver: " +
                                  std::to_string(s.statistics.size() / 7) + " statistics, expected " +
                                  std::to_string(v.size()));
    if (s.passes_done < 0 || s.passes_done > st_.passes)
      throw std::invalid_argument("checkpoint has " + std::to_string(s.passes_done) +
                                  " passes, the run " + std::to_string(st_.passes));
    const double* x = s.statistics.data();
    for (point_stats* ps : v) {
      *ps = {x[0], x[1], x[2], x[3], x[4], x[5], x[6]};
      x += 7;
    }
    if (s.photons.detectors.size() != base.detectors.size() ||
        s.photons.batch_photons.size() != base.batch_photons.size())
      throw std::invalid_argument("checkpoint tallies do not fit this scene");
    base.ledger = s.photons.ledger;
    base.detectors = s.photons.detectors;
    base.batch_photons = s.photons.batch_photons;
    base.segments = s.photons.segments;
    return s.passes_done;
  }

  void finish(sppm_result& res, tbb::enumerable_thread_specific<tallies>& local,
              const tallies& base) {
    const int P = std::max(1, res.passes_done);
    const auto mean_err = [P](const point_stats& ps, double& mean, double& err) {
      mean = ps.sum / P;
      err = P > 1 ? std::sqrt(std::max(0.0, ps.sum2 / P - mean * mean) / (P - 1)) : 0.0;
    };
    for (size_t d = 0; d < detector_offset_.size(); ++d) {
      const auto& det = s_.detectors()[d];
      sppm_image img;
      img.width = det.nx;
      img.height = det.ny;
      img.value.resize(det.cell_count());
      img.stderr_.resize(det.cell_count());
      for (int k = 0; k < det.cell_count(); ++k)
        mean_err(cell_stats_[cell_offset_[d] + k], img.value[k], img.stderr_[k]);
      double f, err;  // from the per-pass fluxes, so correlations between cells are kept
      mean_err(flux_stats_[d], f, err);
      res.detector_flux_lm.push_back(f);
      res.detector_flux_stderr_lm.push_back(err);
      res.detectors.push_back(std::move(img));
    }
    for (size_t c = 0; c < camera_offset_.size(); ++c) {
      const auto& cam = s_.cameras()[c];
      sppm_image img;
      img.width = cam.width;
      img.height = cam.height;
      img.value.resize(cam.pixel_count());
      img.stderr_.resize(cam.pixel_count());
      for (int k = 0; k < cam.pixel_count(); ++k)
        mean_err(stats_[camera_offset_[c] + k], img.value[k], img.stderr_[k]);
      res.cameras.push_back(std::move(img));
    }
    trace_result& pr = res.photons;
    pr = photons_so_far(base, local);
    pr.photon_flux_lm = s_.total_flux_lm() / double(std::max<uint64_t>(1, pr.ledger.emitted));
    pr.photons_requested = uint64_t(st_.passes) * st_.photons_per_pass;
    pr.complete = res.complete;
    res.initial_radius_mm = r0_;
    res.initial_cone_deg = theta0_;
  }

  const scene& s_;
  const sppm_settings& st_;
  trace_settings photon_settings_;
  size_t points_ = 0;
  std::vector<size_t> detector_offset_, camera_offset_, cell_offset_;
  std::vector<int> detector_sub_;     // visible points per cell side
  size_t detector_points_ = 0, cells_ = 0;
  std::vector<point_stats> cell_stats_;  // per detector cell: per-pass sums
  std::vector<int> detector_surface_;
  std::vector<media_stack> camera_media_;
  std::vector<point_stats> stats_;
  std::vector<point_stats> flux_stats_;  // per detector: per-pass flux sums
  std::vector<double> cell_m2_;
  double r0_ = 1.0, theta0_ = 20.0;
};

}  // namespace

sppm_result run_sppm(const scene& s, const sppm_settings& st) {
  if (s.sources().empty()) throw std::invalid_argument("the scene has no sources");
  sppm_solver solver(s, st);
  return solver.run();
}

}  // namespace lg
