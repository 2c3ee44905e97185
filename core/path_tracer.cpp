#include "core/path_tracer.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <chrono>

#include "core/interface.h"
#include "core/sampling.h"

namespace lg {
namespace {

class path_tracer {
 public:
  path_tracer(const scene& s, const path_settings& st) : s_(s), st_(st) {
    for (const auto& d : s.detectors()) {
      offsets_.push_back(points_);
      points_ += size_t(d.cell_count());
      const vec3 n = d.front_normal(0.0, 0.0);
      detector_media_.push_back(s.media_at(scene::offset_origin(d.surface_point(0.0, 0.0), n, n)));
    }
    detector_points_ = points_;
    for (const auto& c : s.cameras()) {
      offsets_.push_back(points_);
      points_ += size_t(c.pixel_count());
      camera_media_.push_back(s.media_at(c.position));
    }
  }

  path_result run() {
    const auto start = std::chrono::steady_clock::now();
    std::vector<double> sum(points_, 0.0), sum2(points_, 0.0), pass(points_, 0.0);
    std::vector<uint64_t> segments(points_, 0);
    const int threads = st_.threads > 0 ? st_.threads : tbb::info::default_concurrency();
    tbb::task_arena arena(threads);
    path_result res;
    int p = 0;
    for (; p < st_.passes; ++p) {
      if (st_.cancel && st_.cancel->load()) break;
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, points_, 64), [&](const auto& range) {
          _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
          _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
          for (size_t k = range.begin(); k != range.end(); ++k) {
            double v = 0.0;
            for (int j = 0; j < st_.samples_per_pass; ++j) {
              pcg32 rng(st_.seed, hash_combine(0x9a7e0000ull + uint64_t(p), k * 4096 + uint64_t(j)));
              v += sample_point(k, rng, segments[k]);
            }
            pass[k] = v / st_.samples_per_pass;
          }
        });
      });
      for (size_t k = 0; k < points_; ++k) sum[k] += pass[k], sum2[k] += pass[k] * pass[k];
      if (st_.progress) st_.progress(p + 1, st_.passes);
      if (st_.time_limit_s > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
              st_.time_limit_s) {
        ++p;
        break;
      }
    }
    res.passes_done = p;
    res.complete = p == st_.passes || (st_.time_limit_s > 0.0 && !(st_.cancel && st_.cancel->load()));
    const int P = std::max(1, p);
    const auto image = [&](size_t offset, int w, int h) {
      sppm_image img;
      img.width = w;
      img.height = h;
      for (size_t k = offset; k < offset + size_t(w) * h; ++k) {
        const double mean = sum[k] / P;
        img.value.push_back(mean);
        img.stderr_.push_back(P > 1 ? std::sqrt(std::max(0.0, sum2[k] / P - mean * mean) / (P - 1)) : 0.0);
      }
      return img;
    };
    size_t i = 0;
    for (const auto& d : s_.detectors()) res.detectors.push_back(image(offsets_[i++], d.nx, d.ny));
    for (const auto& c : s_.cameras()) res.cameras.push_back(image(offsets_[i++], c.width, c.height));
    for (uint64_t n : segments) res.segments += n;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  }

 private:
  // One sample of point k: a camera pixel's luminance or a detector cell's illuminance.
  double sample_point(size_t k, pcg32& rng, uint64_t& segments) const {
    if (k < detector_points_) {
      size_t d = 0;
      while (d + 1 < s_.detectors().size() && k >= offsets_[d + 1]) ++d;
      const auto& det = s_.detectors()[d];
      const int cell = int(k - offsets_[d]);
      const double x = -0.5 * det.width + (cell % det.nx + rng.uniform()) * det.width / det.nx;
      const double y = -0.5 * det.height + (cell / det.nx + rng.uniform()) * det.height / det.ny;
      const vec3 n = det.front_normal(x, y);
      const vec3 p = det.surface_point(x, y);
      const double u1 = rng.uniform(), u2 = rng.uniform();
      const vec3 dir = frame(n).to_world(sample_cosine_hemisphere(u1, u2)).normalized();
      // E = light sampled directly (the detector as a diffuse vertex with f = 1) plus
      // pi x the mean radiance of cosine-sampled rays, which leave direct light to the sample.
      const double direct = direct_light(p, n, 1.0, rng, segments);
      return direct + pi * radiance(scene::offset_origin(p, n, n), dir, detector_media_[d], false,
                                    rng, segments);
    }
    size_t c = 0;
    while (c + 1 < s_.cameras().size() && k >= offsets_[detector_ord(c + 1)]) ++c;
    const auto& cam = s_.cameras()[c];
    const int pixel = int(k - offsets_[detector_ord(c)]);
    const double px = pixel % cam.width + rng.uniform(), py = pixel / cam.width + rng.uniform();
    return radiance(cam.position, cam.ray_direction(px, py), camera_media_[c], true, rng, segments);
  }
  size_t detector_ord(size_t camera) const { return s_.detectors().size() + camera; }

  // Emitted luminance reaching x along direction -d from area or point lights, by one light
  // sample (next-event estimation) for a diffuse vertex with BSDF value f and normal n.
  double direct_light(const vec3& x, const vec3& n, double f, pcg32& rng, uint64_t& segments) const {
    const auto& sources = s_.sources();
    const size_t i = std::min(sources.size() - 1, size_t(rng.uniform() * double(sources.size())));
    source::emitter_sample e;
    if (!sources[i]->sample_emitter(rng, e)) return 0.0;
    vec3 w = e.y - x;
    const double dist2 = w.squaredNorm(), dist = std::sqrt(dist2);
    w /= dist;
    const double cos_x = w.dot(n);
    if (cos_x <= 0.0) return 0.0;
    // Shadow ray between points lifted off both surfaces, so that neither end is hit at
    // grazing angles (aiming at y itself, 2.5% of connections in a furnace hit y's own face).
    const vec3 o = scene::offset_origin(x, n, w);
    const vec3 target = e.intensity_cd > 0.0 ? e.y : scene::offset_origin(e.y, e.n, e.n);
    double le_geom;  // (emitted radiance or intensity) x geometry, per unit light pdf
    if (e.intensity_cd > 0.0) {
      le_geom = e.intensity_cd * cos_x / (dist2 * 1e-6);  // lux from a point source
    } else {
      const double cos_l = -w.dot(e.n);
      if (cos_l <= 0.0) return 0.0;
      le_geom = sources[i]->luminance_cd_m2() * cos_x * cos_l / (dist2 * e.pdf_area);
    }
    // Anything in between (glass included) blocks the connection.
    ray_hit h;
    ++segments;
    const vec3 seg = target - o;
    const double len = seg.norm();
    if (s_.intersect(o, seg / len, h, len * (1.0 - 1e-6))) return 0.0;
    return f * le_geom * double(sources.size());
  }

  // count_emission: whether emission reached next counts. Light sampling at a diffuse vertex
  // covers emitters seen directly from it; emission reached through at least one specular
  // vertex (which a shadow ray cannot follow) is counted when the path finds it.
  double radiance(vec3 o, vec3 d, media_stack media, bool count_emission, pcg32& rng,
                  uint64_t& segments) const {
    double L = 0.0, beta = 1.0;
    const auto& surfaces = s_.surfaces();
    for (int depth = 0; depth < st_.max_depth; ++depth) {
      ray_hit h;
      const bool hit = s_.intersect(o, d, h);
      ++segments;
      const double t_hit = hit ? h.t : std::numeric_limits<double>::infinity();
      double t_emit = t_hit;
      const int src = s_.nearest_area_source(o, d, t_emit);
      const int cur = media.top();
      if (cur >= 0 && s_.media()[cur].absorption_per_mm > 0.0 && std::isfinite(t_emit))
        beta *= std::exp(-s_.media()[cur].absorption_per_mm * t_emit);
      if (src >= 0) {
        if (count_emission) L += beta * s_.sources()[size_t(src)]->luminance_cd_m2();
        return L;
      }
      if (!hit) return L;
      const surface& sf = surfaces[h.surface];
      const double cos_d = d.dot(h.ng);
      if (sf.detector >= 0) {
        if (s_.detectors()[size_t(sf.detector)].absorbing) return L;
        o = scene::offset_origin(h.p, h.ng, d);
        continue;
      }
      if (count_emission && sf.emitter >= 0 && (cos_d < 0.0) == sf.emit_front)
        L += beta * s_.sources()[size_t(sf.emitter)]->luminance_cd_m2();
      const surface_crossing c = resolve_crossing(s_, h, o, d, media);
      const eye_scatter es = s_.materials()[size_t(c.material)]->sample_eye(c.it, rng);
      if (es.kind == eye_scatter::absorbed) return L;
      if (es.kind == eye_scatter::specular) {
        beta *= es.weight;
        if (es.transmitted) media = c.after;
        d = es.dir;
        count_emission = true;
      } else {
        L += beta * direct_light(h.p, c.it.n, es.weight, rng, segments);
        beta *= es.weight * pi;  // cosine sampling: f cos / pdf = pi f
        const double u1 = rng.uniform(), u2 = rng.uniform();
        d = frame(c.it.n).to_world(sample_cosine_hemisphere(u1, u2)).normalized();
        count_emission = false;
      }
      // Russian roulette on long paths keeps the estimator unbiased.
      if (depth > 8) {
        const double q = std::min(0.95, beta);
        if (rng.uniform() >= q) return L;
        beta /= q;
      }
      o = scene::offset_origin(h.p, h.ng, d);
    }
    return L;
  }

  const scene& s_;
  const path_settings& st_;
  size_t points_ = 0, detector_points_ = 0;
  std::vector<size_t> offsets_;
  std::vector<media_stack> camera_media_, detector_media_;
};

}  // namespace

path_result run_path_tracer(const scene& s, const path_settings& st) {
  if (s.sources().empty()) throw std::invalid_argument("the scene has no sources");
  path_tracer pt(s, st);
  return pt.run();
}

}  // namespace lg
