#include "core/path_sampler.h"

#include "core/interface.h"
#include "core/receiver_layout.h"
#include "core/sampling.h"

namespace lg {

path_sampler::path_sampler(const scene& s, int max_depth) : s_(s), max_depth_(max_depth) {
  for (size_t i = 0; i < s.detectors().size(); ++i) {
    const auto& d = s.detectors()[i];
    detector_media_.push_back(detector_media(i));
    // A detector lying on faces lies on one side of them: the media there, from a point a
    // little off the first face it lies on.
    media_stack layer;
    const coincident_mask& m = s.detector_mask(i);
    for (size_t k = 0; k < m.size(); ++k) {
      const coincident_mask::triangle& t = m.at(int(k));
      ray_hit h;
      const Eigen::Vector2d c = (t.a + t.b + t.c) / 3.0;
      const vec3 p = d.surface_point(c.x(), c.y());
      if (face_under(i, p, h)) {
        const face_attachment* a = s.attachments(h.attach);
        int side = 1;
        for (uint32_t k = 0; k < s.attachment_list_at(h.attach).count; ++k)
          if (a[k].detector == int(i)) side = a[k].side;
        layer = s.media_at(h.p + 4.0 * s.face_tolerance(i) * double(side) * h.ng);
        break;
      }
    }
    layer_media_.push_back(layer);
    std::vector<side_media> sides;
    if (d.receiver)
      for (const receiver_pieces::piece& pc : d.pieces->pieces) {
        bool seen = false;
        for (const side_media& sm : sides) seen = seen || sm.geom == pc.geom;
        if (seen) continue;
        const ray_hit h = s.face_hit(pc.geom, pc.prim, (pc.a + pc.b + pc.c) / 3.0);
        const double off = 8.0 * scene::offset_distance(h.p);
        sides.push_back({pc.geom, s.media_at(h.p + off * h.ng), s.media_at(h.p - off * h.ng)});
      }
    receiver_media_.push_back(std::move(sides));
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

std::vector<media_stack> path_sampler::detector_media(size_t i) const {
  // Eye paths start just off the detector's front. The media there, at up to 32 x 32 points of
  // it (not where it lies on faces: those starts are the face's, see detector_sample): one
  // stack when they all agree, else one per cell (at its centre) for a detector that passes
  // through solids.
  const irradiance_detector& d = s_.detectors()[i];
  if (d.receiver) return {media_stack{}};  // samples its faces' sides (receiver_sample)
  const coincident_mask& m = s_.detector_mask(i);
  const auto media_at = [&](double x, double y, bool& on_face) {
    const Eigen::Vector2d q = s_.detector_frame(i).local(d.surface_point(x, y));
    on_face = m.find(q.x(), q.y()) >= 0;
    const vec3 n = d.front_normal(x, y);
    return s_.media_at(scene::offset_origin(d.surface_point(x, y), n, n));
  };
  const auto same = [](const media_stack& a, const media_stack& b) {
    if (a.size != b.size) return false;
    for (int k = 0; k < a.size; ++k)
      if (a.ids[k] != b.ids[k]) return false;
    return true;
  };
  const int gx = std::min(d.nx, 32), gy = std::min(d.ny, 32);
  std::vector<media_stack> seen;
  for (int j = 0; j < gy; ++j)
    for (int k = 0; k < gx; ++k) {
      bool on_face = false;
      const media_stack ms = media_at(-0.5 * d.width + (k + 0.5) * d.width / gx,
                                      -0.5 * d.height + (j + 0.5) * d.height / gy, on_face);
      if (!on_face && (seen.empty() || !same(seen[0], ms))) seen.push_back(ms);
    }
  if (seen.size() <= 1) return {seen.empty() ? media_stack{} : seen[0]};
  std::vector<media_stack> cells;
  for (int c = 0; c < d.cell_count(); ++c) {
    bool on_face = false;
    cells.push_back(media_at(d.cell_x(c % d.nx), d.cell_y(c / d.nx), on_face));
  }
  return cells;
}

bool path_sampler::face_under(size_t d, const vec3& p, ray_hit& h) const {
  const coincident_mask& m = s_.detector_mask(d);
  if (m.empty()) return false;
  const Eigen::Vector2d q = s_.detector_frame(d).local(p);
  const int k = m.find(q.x(), q.y());
  if (k < 0) return false;
  const coincident_mask::triangle& t = m.at(k);
  h = s_.face_hit(t.geom, t.prim, p);
  // Shared with another detector (its carrier), not a face: eye paths pass that one.
  return s_.surfaces()[size_t(h.surface)].detector < 0;
}

double path_sampler::receiver_sample(size_t d, int cell, sample_stream& u, uint64_t& segments) const {
  const irradiance_detector& det = s_.detectors()[d];
  const receiver_pieces& P = *det.pieces;
  const uint32_t first = P.cell_first[size_t(cell)], last = P.cell_first[size_t(cell) + 1];
  if (first == last) return 0.0;  // no face in the cell
  // A point uniform on the faces in the cell: a piece by its area, then a point in it.
  double x = u.get1d() * det.face_area_mm2[size_t(cell)];
  uint32_t i = first;
  while (i + 1 < last && x >= P.pieces[i].area) x -= P.pieces[i++].area;
  const receiver_pieces::piece& pc = P.pieces[i];
  auto [b1, b2] = u.get2d();
  if (b1 + b2 > 1.0) b1 = 1.0 - b1, b2 = 1.0 - b2;
  const ray_hit h = s_.face_hit(pc.geom, pc.prim, pc.a + b1 * (pc.b - pc.a) + b2 * (pc.c - pc.a));
  // Both sides: one at random, counted twice.
  int side = det.side;
  double weight = 1.0;
  if (side == 0) {
    side = u.get1d() < 0.5 ? 1 : -1;
    weight = 2.0;
  }
  const vec3 n = double(side) * h.ng;  // into the side counted
  media_stack media;
  for (const side_media& sm : receiver_media_[d])
    if (sm.geom == pc.geom) media = side > 0 ? sm.plus : sm.minus;
  const auto [u1, u2] = u.get2d();
  if (det.measure == attach_kind::incident) {
    // What arrives at the face from that side: an absorbing detector lying there takes it first.
    if (absorbing_layer(s_, h, side)) return 0.0;
    const vec3 dir = frame(n).to_world(sample_cosine_hemisphere(u1, u2)).normalized();
    const double direct = direct_light(h.p, n, 1.0, u, segments);
    return weight * (direct + pi * radiance(scene::offset_origin(h.p, n, n), dir, media, false, u, segments));
  }
  // What leaves the face into that side: seen from there, looking at the face.
  const vec3 dir = frame(vec3(-n)).to_world(sample_cosine_hemisphere(u1, u2)).normalized();
  return weight * pi * radiance(h.p, dir, media, true, u, segments, &h);
}

double path_sampler::detector_sample(size_t d, int cell, sample_stream& u, uint64_t& segments) const {
  const auto& det = s_.detectors()[d];
  if (det.receiver) return receiver_sample(d, cell, u, segments);
  const auto [jx, jy] = u.get2d();
  const double x = -0.5 * det.width + (cell % det.nx + jx) * det.width / det.nx;
  const double y = -0.5 * det.height + (cell / det.nx + jy) * det.height / det.ny;
  const vec3 n = det.front_normal(x, y);
  const vec3 p = det.surface_point(x, y);
  // On a face, with the face in front of the detector: light reaches the detector only
  // through the face, so the eye path starts with the face's interaction (and no light sample
  // passes it).
  ray_hit h;
  if (face_under(d, p, h)) {
    const face_attachment* a = s_.attachments(h.attach);
    int side = 1;
    for (uint32_t k = 0; k < s_.attachment_list_at(h.attach).count; ++k)
      if (a[k].detector == int(d)) side = a[k].side;
    if (double(side) * h.ng.dot(n) < 0.0) {
      const auto [u1, u2] = u.get2d();
      const vec3 dir = frame(n).to_world(sample_cosine_hemisphere(u1, u2)).normalized();
      return pi * radiance(h.p, dir, layer_media_[d], true, u, segments, &h, int(d));
    }
  }
  const double direct = direct_light(p, n, 1.0, u, segments);
  const auto [u1, u2] = u.get2d();
  const vec3 dir = frame(n).to_world(sample_cosine_hemisphere(u1, u2)).normalized();
  // The cosine-sampled ray leaves the light seen directly to the light sample.
  const std::vector<media_stack>& media = detector_media_[d];
  return direct + pi * radiance(scene::offset_origin(p, n, n), dir,
                                media[media.size() == 1 ? 0 : size_t(cell)], false, u, segments);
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
  // Anything in between (glass included) blocks the connection, but for virtual detectors:
  // they count light and let it pass.
  ray_hit h;
  const vec3 seg = target - o;
  const double len = seg.norm();
  const vec3 dir = seg / len;
  vec3 from = o;
  double left = len * (1.0 - 1e-6);
  for (int pass = 0; pass < 64; ++pass) {
    ++segments;
    if (!s_.intersect(from, dir, h, left)) return f * le_geom * double(sources.size());
    const int det = s_.surfaces()[h.surface].detector;
    if (det < 0 || s_.detectors()[size_t(det)].absorbing) return 0.0;
    left -= h.t;
    from = scene::offset_origin(h.p, h.ng, dir);
  }
  return 0.0;
}

double path_sampler::radiance(vec3 o, vec3 d, media_stack media, bool count_emission,
                              sample_stream& u, uint64_t& segments, const ray_hit* first,
                              int own) const {
  double L = 0.0, beta = 1.0, eta_scale = 1.0;
  const auto& surfaces = s_.surfaces();
  for (int depth = 0; depth < max_depth_; ++depth) {
    ray_hit h;
    bool hit = true;
    const bool at_first = depth == 0 && first;
    if (at_first) {
      h = *first;  // at o: nothing in between
    } else {
      hit = s_.intersect(o, d, h);
      ++segments;
      const double t_hit = hit ? h.t : std::numeric_limits<double>::infinity();
      const int cur = media.top();
      const double a = cur >= 0 ? s_.media()[cur].absorption_per_mm : 0.0;
      if (count_emission)
        s_.for_each_area_source(o, d, t_hit, [&](int src, double t) {
          L += beta * (a > 0.0 ? std::exp(-a * t) : 1.0) * s_.sources()[size_t(src)]->luminance_cd_m2();
        });
      if (a > 0.0 && std::isfinite(t_hit)) beta *= std::exp(-a * t_hit);
    }
    if (!hit) return L;
    const surface& sf = surfaces[h.surface];
    const double cos_d = d.dot(h.ng);
    if (sf.detector >= 0) {
      if (s_.detectors()[size_t(sf.detector)].absorbing) return L;
      o = scene::offset_origin(h.p, h.ng, d);
      continue;
    }
    if (h.attach >= 0 && absorbing_layer(s_, h, cos_d < 0.0 ? 1 : -1, at_first ? own : -1)) return L;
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
    // An absorbing detector lying on the face on the side the path leaves into.
    if (h.attach >= 0 && absorbing_layer(s_, h, d.dot(h.ng) > 0.0 ? 1 : -1)) return L;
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
