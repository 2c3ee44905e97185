#include "core/integrators/merging_eye.h"

#include "core/interface.h"
#include "core/ray_footprint.h"

namespace lg {

namespace {

double ior_of(const scene& s, int medium) { return medium >= 0 ? s.media()[size_t(medium)].ior : 1.0; }

// The three nested discs of the visible point, clipped to its patch of surface.
void clip_kernel(const scene& s, const ray_hit& h, visible_point& vp) {
  vp.region = s.regions().region(h.geom, h.prim);
  const double r = std::sqrt(vp.r2);
  const double radii[kernel_levels] = {r * std::sqrt(0.5), r, r * std::sqrt(2.0)};
  s.regions().clipped_disc_areas(vp.region, h.p, h.ng, radii, kernel_levels, vp.area_mm2);
}

}  // namespace

eye_record trace_camera_sample(const scene& s, const eye_tracer_settings& st, size_t c,
                               const media_stack& media0, double x, double y, double lu, double lv,
                               const kernel_state& ks, double odds, sample_stream& u) {
  const luminance_camera& cam = s.cameras()[c];
  eye_record e;
  const camera_ray ray = cam.generate_ray(x, y, lu, lv);
  ray_footprint fp{cam.differentials(x, y, lu, lv)};
  vec3 o = ray.o, d = ray.d;
  media_stack media = media0;
  double beta = 1.0;
  int depth = 0, suffix_depth = 0;
  bool merged = false;
  // The continuation past the merge vertex: the survival of its losses (S). It has no Russian
  // roulette: a photon could not tell which of its paths the roulette would have cut, and the
  // MIS weights of the two techniques must add up to one on every path.
  double S = 1.0;
  const auto& surfaces = s.surfaces();

  // Emission of `source` reached through `medium`, attenuated by `att` since the last vertex.
  const auto emission = [&](int source, int medium, double att) {
    const double Le = att * s.sources()[size_t(source)]->luminance_cd_m2();
    if (!merged) {
      e.direct += beta * Le;
      return;
    }
    // Balance of the two ways to find this path: continuing the eye path (density 1 x Q)
    // and merging photons (X, see photon_transport.h and merging.cpp).
    const double n = ior_of(s, medium);
    const double X = e.vp.mis_a * S * Le / (n * n);
    e.suffix_u += beta * Le;
    e.suffix_w += beta * Le / (1.0 + X);
    e.suffix_hit = true;
  };

  for (int guard = 0; guard < 100000; ++guard) {
    ray_hit h;
    const bool hit = s.intersect(o, d, h);
    ++e.segments;
    const double t_hit = hit ? h.t : std::numeric_limits<double>::infinity();
    const int cur = media.top();
    const double a = cur >= 0 ? s.media()[size_t(cur)].absorption_per_mm : 0.0;
    // Area sources are passed through, as photons pass through them.
    s.for_each_area_source(o, d, t_hit, [&](int src, double t) {
      emission(src, cur, a > 0.0 ? std::exp(-a * t) : 1.0);
    });
    if (a > 0.0 && std::isfinite(t_hit)) {
      const double att = std::exp(-a * t_hit);
      beta *= att;
      S *= att;
    }
    if (!hit) return e;
    if (!merged) fp.transfer(d, h.t, h.ng);  // the footprint matters up to the merge vertex
    const surface& sf = surfaces[h.surface];
    const double cos_d = d.dot(h.ng);
    if (sf.detector >= 0) {
      if (s.detectors()[size_t(sf.detector)].absorbing) return e;  // black to the eye
      o = scene::offset_origin(h.p, h.ng, d);
      continue;
    }
    if (h.attach >= 0 && absorbing_layer(s, h, cos_d < 0.0 ? 1 : -1)) return e;
    if (sf.emitter >= 0 && (cos_d < 0.0) == sf.emit_front) emission(sf.emitter, cur, 1.0);

    const surface_crossing cr = resolve_crossing(s, h, o, d, media);
    const eye_scatter es = s.materials()[size_t(cr.material)]->sample_eye(cr.it, u);
    if (es.kind == eye_scatter::absorbed) return e;
    if (es.kind == eye_scatter::diffuse) {
      if (merged) return e;  // the merge's photons cover what lies beyond
      visible_point& vp = e.vp;
      vp.kind = vp_kind::diffuse;
      vp.p = h.p;
      vp.n = cr.it.n;
      vp.weight = beta * es.weight;
      vp.surface = h.surface;
      e.fp_r = fp.spatial_radius(h.ng);
      const double r = st.init_radius_mm > 0.0 ? st.init_radius_mm
                                                 : std::clamp(e.fp_r, st.r_floor_mm, st.r_max_mm);
      vp.r2 = ks.initialized > 0.0 ? ks.r2 : r * r;
      clip_kernel(s, h, vp);
      vp.norm_m2 = 1e-6 * vp.area_mm2[1];
      if (!(vp.norm_m2 > 0.0)) vp.kind = vp_kind::none;
      return e;
    }

    // Specular: carry the footprint along the chosen branch.
    if (!merged) {
      const double cos_i = std::min(1.0, -cr.it.dir.dot(cr.it.n));
      if (es.transmitted) {
        const double eta = cr.it.n1 / cr.it.n2;
        const double cos_t = safe_sqrt(1.0 - eta * eta * (1.0 - cos_i * cos_i));
        fp.refract(d, cr.it.n, eta, cos_i, cos_t);
      } else {
        fp.reflect(cr.it.n);
      }
    }
    if (merged) {
      S *= es.survival;
      ++suffix_depth;
    } else if (++depth >= st.max_specular_depth) {
      if (!st.cone_gathering) return e;  // pbrt-v4's SPPM: the path's light is lost
      visible_point& vp = e.vp;
      const vec3 side = es.dir.dot(h.ng) > 0.0 ? h.ng : vec3(-h.ng);
      const double cos_s = std::abs(es.dir.dot(h.ng));
      e.fp_r = fp.spatial_radius(h.ng);
      e.fp_theta = fp.angular_radius();
      const double r = st.init_radius_mm > 0.0 ? st.init_radius_mm
                                                 : std::clamp(e.fp_r, st.r_floor_mm, st.r_max_mm);
      const double theta = st.init_cone_deg > 0.0 ? deg_to_rad(st.init_cone_deg)
                                                  : std::max(e.fp_theta, 1e-5);
      vp.r2 = ks.initialized > 0.0 ? ks.r2 : r * r;
      double sin2 = ks.initialized > 0.0 ? ks.s : std::min(st.s_max, std::pow(std::sin(theta), 2));
      // The outer cone (2 s) stays above the horizon, where pi sin^2 cos(theta_s) is its
      // exact projected solid angle.
      sin2 = std::min(sin2, 0.499 * cos_s * cos_s);
      if (!(sin2 > 1e-14)) return e;
      vp.kind = vp_kind::cone;
      vp.s = sin2;
      vp.p = h.p;
      vp.n = side;
      vp.ws = es.dir;
      vp.weight = beta * es.weight;
      vp.surface = h.surface;
      vp.cos_s = cos_s;
      clip_kernel(s, h, vp);
      vp.norm_m2 = 1e-6 * vp.area_mm2[1] * pi * sin2 * cos_s;
      if (!(vp.norm_m2 > 0.0)) {
        vp.kind = vp_kind::none;
        return e;
      }
      if (!st.continue_past_merge) return e;
      // Radiance reaches the cone from the medium on the continuation's side.
      const double n_ws = es.transmitted ? cr.it.n2 : cr.it.n1;
      vp.mis_a = odds >= 0.0
                     ? odds / st.q_ref
                     : st.photon_count * vp.norm_m2 * n_ws * n_ws / st.total_flux_lm / st.eye_samples;
      merged = true;
    }
    beta *= es.weight;
    if (es.transmitted) media = cr.after;
    d = es.dir;
    // An absorbing detector lying on the face on the side the path leaves into.
    if (h.attach >= 0 && absorbing_layer(s, h, d.dot(h.ng) > 0.0 ? 1 : -1)) return e;
    o = scene::offset_origin(h.p, h.ng, d);
    // Photons with as many specular vertices before the merge are merged with weight 1.
    if (merged && suffix_depth >= st.max_depth) return e;
  }
  return e;
}

}  // namespace lg
