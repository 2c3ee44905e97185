#include "core/path_sampler.h"

#include "core/interface.h"
#include "core/sampling.h"

namespace lg {

path_sampler::path_sampler(const scene& s, int max_depth) : s_(s), max_depth_(max_depth) {
  for (const auto& d : s.detectors()) {
    const vec3 n = d.front_normal(0.0, 0.0);
    detector_media_.push_back(s.media_at(scene::offset_origin(d.surface_point(0.0, 0.0), n, n)));
  }
  for (const auto& c : s.cameras()) {
    camera_media_.push_back(s.media_at(c.position));
    camera_axes_.push_back(c.axes());
  }
}

double path_sampler::camera_sample(size_t c, int pixel, sample_stream& u, uint64_t& segments,
                                   primary_guide* guide, size_t guided) const {
  const auto& cam = s_.cameras()[c];
  auto [jx, jy, lu, lv] = u.get4d();
  const bool meter = cam.kind == camera_kind::meter, lens = cam.aperture_radius_mm > 0.0;
  primary_guide::warped w{0.0, 0.0, 1.0, 0};
  if (!lens) guide = nullptr;  // inside a pixel, stratified samples do well
  if (guide && guide->active()) {
    w = guide->warp(guided, lu, lv);
    lu = w.a;
    lv = w.b;
  }
  const camera_ray r = cam.generate_ray(camera_axes_[c], meter ? jx : pixel % cam.width + jx,
                                        meter ? jy : pixel / cam.width + jy, lu, lv);
  const double v = radiance(r.o, r.d, camera_media_[c], true, u, segments) / w.pdf;
  if (guide && guide->active()) guide->record(guided, w.cell, v);
  return v;
}

double path_sampler::detector_sample(size_t d, int cell, sample_stream& u, uint64_t& segments) const {
  const auto& det = s_.detectors()[d];
  const auto [jx, jy] = u.get2d();
  const double x = -0.5 * det.width + (cell % det.nx + jx) * det.width / det.nx;
  const double y = -0.5 * det.height + (cell / det.nx + jy) * det.height / det.ny;
  const vec3 n = det.front_normal(x, y);
  const vec3 p = det.surface_point(x, y);
  const double direct = direct_light(p, n, 1.0, u, segments);
  const auto [u1, u2] = u.get2d();
  const vec3 dir = frame(n).to_world(sample_cosine_hemisphere(u1, u2)).normalized();
  // The cosine-sampled ray leaves the light seen directly to the light sample.
  return direct + pi * radiance(scene::offset_origin(p, n, n), dir, detector_media_[d], false, u,
                                segments);
}

double path_sampler::direct_light(const vec3& x, const vec3& n, double f, sample_stream& u,
                                  uint64_t& segments) const {
  const auto& sources = s_.sources();
  const double pick = u.get1d();
  const size_t i = std::min(sources.size() - 1, size_t(pick * double(sources.size())));
  const auto [a, b] = u.get2d();
  source::emitter_sample e;
  if (!sources[i]->sample_emitter_at(a, b, e)) return 0.0;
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

double path_sampler::radiance(vec3 o, vec3 d, media_stack media, bool count_emission,
                              sample_stream& u, uint64_t& segments) const {
  double L = 0.0, beta = 1.0, eta_scale = 1.0;
  const auto& surfaces = s_.surfaces();
  for (int depth = 0; depth < max_depth_; ++depth) {
    ray_hit h;
    const bool hit = s_.intersect(o, d, h);
    ++segments;
    const double t_hit = hit ? h.t : std::numeric_limits<double>::infinity();
    const int cur = media.top();
    const double a = cur >= 0 ? s_.media()[cur].absorption_per_mm : 0.0;
    if (count_emission)
      s_.for_each_area_source(o, d, t_hit, [&](int src, double t) {
        L += beta * (a > 0.0 ? std::exp(-a * t) : 1.0) * s_.sources()[size_t(src)]->luminance_cd_m2();
      });
    if (a > 0.0 && std::isfinite(t_hit)) beta *= std::exp(-a * t_hit);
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
    const eye_scatter es = s_.materials()[size_t(c.material)]->sample_eye(c.it, u);
    if (es.kind == eye_scatter::absorbed) return L;
    if (es.kind == eye_scatter::specular) {
      beta *= es.weight;
      if (es.transmitted) {
        media = c.after;
        eta_scale *= (c.it.n2 / c.it.n1) * (c.it.n2 / c.it.n1);
      }
      d = es.dir;
      count_emission = true;
    } else {
      L += beta * direct_light(h.p, c.it.n, es.weight, u, segments);
      beta *= es.weight * pi;  // cosine sampling: f cos / pdf = pi f
      const auto [u1, u2] = u.get2d();
      d = frame(c.it.n).to_world(sample_cosine_hemisphere(u1, u2)).normalized();
      count_emission = false;
    }
    // Russian roulette on the throughput without radiance scaling, past a few vertices.
    const double rr = beta * eta_scale;
    if (depth >= 4 && rr < 1.0) {
      const double q = std::max(0.05, rr);
      if (u.get1d() >= q) return L;
      beta /= q;
    }
    o = scene::offset_origin(h.p, h.ng, d);
  }
  return L;
}

}  // namespace lg
