// The photon transport loop, shared by the forward tracer and the SPPM photon passes.
// Internal to core: include only from solver implementations.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/interface.h"
#include "core/path_filter.h"
#include "core/photon_paths.h"
#include "core/photon_tracer.h"

namespace lg {

// Per-thread accumulators, merged once at the end (integer sums: order does not matter).
struct tallies {
  photon_ledger ledger;
  std::vector<detector_counts> detectors;
  std::vector<detector_counts> far_fields;  // escapes by direction, [batch * cells + cell]
  std::vector<detector_counts> angular;     // per detector, front hits by direction (0 cells: none)
  std::vector<detector_counts> luminance;   // per detector, front hits in its luminance cone
  std::vector<detector_counts> meters;      // per luminance meter (forward): photons it accepts
  std::vector<uint64_t> batch_photons;
  uint64_t segments = 0;
  // Path records (core/path_filter.h): kept while a photon is traced when a detector has a
  // path_filter or the caller asks for them; scratch, never merged.
  bool recording = false;
  path_record path;
  photon_fate fate = photon_fate::escaped;  // of the last photon traced with records
  std::vector<int8_t> keeps;  // per detector, this photon: -1 not yet asked, 0 / 1

  void merge(const tallies& t) {
    ledger.merge(t.ledger);
    segments += t.segments;
    for (size_t b = 0; b < batch_photons.size(); ++b) batch_photons[b] += t.batch_photons[b];
    for (size_t d = 0; d < detectors.size(); ++d)
      for (size_t k = 0; k < detectors[d].counts.size(); ++k)
        detectors[d].counts[k] += t.detectors[d].counts[k];
    for (size_t f = 0; f < far_fields.size(); ++f)
      for (size_t k = 0; k < far_fields[f].counts.size(); ++k)
        far_fields[f].counts[k] += t.far_fields[f].counts[k];
    for (size_t d = 0; d < angular.size(); ++d)
      for (size_t k = 0; k < angular[d].counts.size(); ++k) angular[d].counts[k] += t.angular[d].counts[k];
    for (size_t d = 0; d < luminance.size(); ++d)
      for (size_t k = 0; k < luminance[d].counts.size(); ++k) luminance[d].counts[k] += t.luminance[d].counts[k];
    for (size_t m = 0; m < meters.size(); ++m)
      for (size_t k = 0; k < meters[m].counts.size(); ++k) meters[m].counts[k] += t.meters[m].counts[k];
  }
};

struct ignore_segment {
  void operator()(const vec3&, const vec3&, double, const vec3&) const {}
};

class tracer {
 public:
  // Keeps references to s and st: both must outlive the tracer.
  tracer(const scene& s, const trace_settings& st) : s_(s), st_(st) {
    for (const auto& d : s.detectors()) {
      frames_.emplace_back(d);
      filters_.push_back(d.filter.get());
      recording_ = recording_ || d.filter != nullptr;
    }
    recording_ = recording_ || st.record_paths;
    if (st.meters)
      for (const auto& c : s.cameras())
        if (c.kind == camera_kind::meter)
          meters_.push_back({c.position, c.forward(), c.aperture_radius_mm * c.aperture_radius_mm,
                             std::cos(deg_to_rad(c.half_angle_deg))});
    for (const auto& f : s.far_fields()) far_frames_.emplace_back(f);
    double acc = 0.0;
    for (size_t i = 0; i < s.sources().size(); ++i) {
      cumulative_.push_back(acc += s.sources()[i]->flux_lm());
      // Le / n^2 of the source's medium: with the survival so far it gives the photon's
      // density in ray space (basic etendue), which MIS weights of merges need.
      const int m = s.source_media(i).top();
      const double n = m >= 0 ? s.media()[size_t(m)].ior : 1.0;
      source_q_.push_back(s.sources()[i]->luminance_cd_m2() / (n * n));
    }
  }

  tallies make_tallies() const {
    tallies t;
    t.ledger.absorbed_surface.assign(s_.materials().size(), 0);
    t.ledger.absorbed_bulk.assign(s_.media().size(), 0);
    t.ledger.absorbed_by_surface.assign(s_.surfaces().size(), 0);
    t.ledger.escaped_by.assign(s_.surfaces().size() + 1, 0);
    t.ledger.returned_by.assign(s_.entrances().size(), 0);
    for (const auto& d : s_.detectors())
      t.detectors.push_back({d.cell_count(), st_.batches,
                             std::vector<uint64_t>(size_t(d.cell_count()) * st_.batches, 0)});
    for (const auto& d : s_.detectors())
      t.angular.push_back({d.angular_cell_count(), st_.batches,
                           std::vector<uint64_t>(size_t(d.angular_cell_count()) * st_.batches, 0)});
    for (const auto& d : s_.detectors())
      t.luminance.push_back({d.luminance_cell_count(), st_.batches,
                             std::vector<uint64_t>(size_t(d.luminance_cell_count()) * st_.batches, 0)});
    for (size_t m = 0; m < meters_.size(); ++m) t.meters.push_back({1, st_.batches, std::vector<uint64_t>(size_t(st_.batches), 0)});
    for (const auto& f : s_.far_fields())
      t.far_fields.push_back({f.cell_count(), st_.batches,
                              std::vector<uint64_t>(size_t(f.cell_count()) * st_.batches, 0)});
    t.batch_photons.assign(st_.batches, 0);
    t.recording = recording_;
    if (recording_) {
      t.path.reset(s_.surfaces().size());
      t.path.hits.reserve(64);
      t.keeps.assign(s_.detectors().size(), -1);
    }
    return t;
  }

  // Traces one photon on random stream `stream`, counting it into `batch`. on_hit(h, d, q) sees
  // every surface and detector hit (before the interaction) with the arriving direction d and,
  // when `mis`, q = S Le / n_src^2 of a photon whose path so far is purely specular from an
  // area emitter (S: the survival probabilities of its losses, a mirror's R, bulk absorption),
  // q = 0 for other photons an eye path could find only through a diffuse vertex or not at all,
  // q = -1 for photons from point and beam sources whose path is purely specular (no eye path
  // can ever find them: only merging sees that light), and q = 0 for photons with
  // mis_max_vertices or more scattering vertices (eye paths stop continuing there).
  // on_segment(o, d, length, end) sees every straight piece of the path once its end is known:
  // length is the distance to the hit (end: the hit point in double precision) or the bulk
  // absorption (end: o + length d), infinity when it leaves the scene (end: o).
  // The photon's index in the run is `stream` (forward: stream k is photon k).
  template <bool mis = false, class hook, class segment_hook = ignore_segment>
  void trace(uint64_t stream, int batch, tallies& t, hook&& on_hit,
             segment_hook&& on_segment = segment_hook{}) const {
    trace_photon<mis>(stream, stream, batch, t, on_hit, on_segment);
  }
  // As trace, for callers whose streams are not the run-wide photon indices (SPPM passes):
  // `photon` is photon's index in the run, counted from 0 over all passes, which sources that
  // emit without replacement (ray files) need.
  template <bool mis = false, class hook, class segment_hook = ignore_segment>
  void trace_photon(uint64_t stream, uint64_t photon, int batch, tallies& t, hook&& on_hit,
                    segment_hook&& on_segment = segment_hook{}) const {
    if (!t.recording) return trace_path<mis>(stream, photon, batch, t, on_hit, on_segment);
    // With path records: the photon's fate from its ledger channel, then the counts its
    // filtered detectors deferred.
    const photon_ledger& L = t.ledger;
    const uint64_t detected = L.detected, escaped = L.escaped, returned = L.returned, terminated = L.terminated;
    t.path.reset(s_.surfaces().size());
    trace_path<mis>(stream, photon, batch, t, on_hit, on_segment);
    t.fate = L.detected > detected     ? photon_fate::detected
             : L.escaped > escaped     ? photon_fate::escaped
             : L.returned > returned   ? photon_fate::returned
             : L.terminated > terminated ? photon_fate::terminated
                                         : photon_fate::absorbed;
    std::fill(t.keeps.begin(), t.keeps.end(), int8_t(-1));
    for (const path_record::detector_hit& h : t.path.hits) {
      if (!h.deferred) continue;
      int8_t& k = t.keeps[size_t(h.detector)];
      if (k < 0) k = filters_[size_t(h.detector)]->keeps(t.path, t.fate) ? 1 : 0;
      if (k) count_front(h.detector, size_t(h.cell), h.angular, h.in_cone, batch, t);
    }
  }

 private:
  template <bool mis, class hook, class segment_hook>
  void trace_path(uint64_t stream, uint64_t photon, int batch, tallies& t, hook&& on_hit,
                  segment_hook&& on_segment) const {
    pcg32 rng(st_.seed, stream);
    ++t.batch_photons[batch];
    ++t.ledger.emitted;

    // Pick a source in proportion to its flux; every photon carries total_flux / N.
    const double u = rng.uniform() * cumulative_.back();
    size_t si = 0;
    while (si + 1 < cumulative_.size() && u >= cumulative_[si]) ++si;
    const emission e = s_.sources()[si]->sample_photon(photon, rng);
    media_stack media = s_.source_media(si);
    double q = mis ? (source_q_[si] > 0.0 ? source_q_[si] : -1.0) : 0.0;
    vec3 o = e.position, d = e.direction;
    int last_surface = -1;  // the last object surface met, for the ledger's escaped_by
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
          on_segment(o, d, free_path, vec3(o + free_path * d));
          if (!meters_.empty()) meter_crossings(o, d, free_path, batch, t);
          ++t.ledger.absorbed_bulk[cur];
          return;
        }
        if (mis && q > 0.0) q *= std::exp(-mediums[cur].absorption_per_mm * h.t);  // q < 0 stays
      }
      if (!meters_.empty()) meter_crossings(o, d, hit ? h.t : HUGE_VAL, batch, t);
      if (!hit) {
        on_segment(o, d, std::numeric_limits<double>::infinity(), o);
        for (size_t port = 0; port < s_.entrances().size(); ++port)
          if (s_.entrances()[port].crossed_outward(o, d)) {
            ++t.ledger.returned;
            ++t.ledger.returned_by[port];
            return;
          }
        ++t.ledger.escaped;
        ++t.ledger.escaped_by[size_t(last_surface + 1)];
        // Far fields see only what escapes: light returned through a port goes back to the
        // source side, not out into the room.
        for (size_t f = 0; f < far_frames_.size(); ++f) {
          detector_counts& fc = t.far_fields[f];
          ++fc.counts[size_t(batch) * fc.cells + size_t(far_frames_[f].cell(d))];
        }
        return;
      }

      on_segment(o, d, h.t, h.p);
      const surface& sf = surfaces[h.surface];
      const double cos_d = d.dot(h.ng);  // < 0: arriving on the side the normal points to
      const double q_hit = bounces < mis_max_vertices || q < 0.0 ? q : 0.0;

      if (sf.detector >= 0) {
        if (h.attach >= 0) carried_passes(h, d, q_hit, batch, t, on_hit);
        on_hit(h, d, q_hit);
        if (detector_pass(sf.detector, h.p, d, cos_d < 0.0, h.ng, batch, t)) return;
        o = scene::offset_origin(h.p, h.ng, d);  // a virtual plane: pass through
        continue;
      }

      // Detectors lying on the face and receivers counting at it (core/face_attachments.h).
      const int arrive = cos_d < 0.0 ? 1 : -1;
      if (h.attach >= 0 && face_events(h, d, arrive, attach_kind::incident, q_hit, batch, t, on_hit))
        return;
      on_hit(h, d, q_hit);

      if (bounces >= st_.max_bounces) {
        ++t.ledger.terminated;
        return;
      }
      ++bounces;

      const surface_crossing c = resolve_crossing(s_, h, o, d, media);
      const int mat = c.material;
      last_surface = c.surface;
      if (t.recording) {
        t.path.meet(h.surface);
        t.path.last_surface = c.surface;  // as the ledger books it (a touching solid's opaque face)
      }
      const scatter_result r = materials[mat]->sample(c.it, rng);
      if (r.kind == scatter_kind::absorbed) {
        if (h.attach >= 0) face_events(h, d, arrive, attach_kind::absorbed, q_hit, batch, t, on_hit);
        ++t.ledger.absorbed_surface[mat];
        ++t.ledger.absorbed_by_surface[size_t(c.surface)];
        return;
      }
      if (r.kind == scatter_kind::transmitted) media = c.after;
      if (mis) q = !r.specular ? 0.0 : q > 0.0 ? q * r.survival : q;
      d = r.dir;
      if (h.attach >= 0 &&
          face_events(h, d, d.dot(h.ng) > 0.0 ? 1 : -1, attach_kind::exiting,
                      bounces < mis_max_vertices || q < 0.0 ? q : 0.0, batch, t, on_hit))
        return;
      o = scene::offset_origin(h.p, h.ng, d);
    }
  }

 private:
  // A photon at detector di, travelling along dir, hitting its front or its back: counted at
  // the front (against normal n); true when the detector stops it (absorbing).
  bool detector_pass(int di, const vec3& p, const vec3& dir, bool front, const vec3& n, int batch,
                     tallies& t) const {
    const detector_locator& df = frames_[size_t(di)];
    if (front) {
      const size_t cell = size_t(df.cell(p));
      const bool in_cone = df.luminance && df.in_luminance_cone(-dir, n);
      const int angular = df.n_theta > 0 ? df.angular_cell(p, dir) : -1;
      const bool deferred = filters_[size_t(di)] != nullptr;
      if (t.recording) t.path.hits.push_back({di, int(cell), angular, in_cone, deferred});
      if (!deferred) count_front(di, cell, angular, in_cone, batch, t);
    }
    if (!df.absorbing) return false;
    if (front)
      ++t.ledger.detected;
    else
      ++t.ledger.absorbed_detector_back;
    return true;
  }

  // Meters (forward): a photon travelling along d from o for `length` that crosses a meter's
  // aperture disc towards it within its acceptance cone is counted (the aperture stops
  // nothing).
  void meter_crossings(const vec3& o, const vec3& d, double length, int batch, tallies& t) const {
    for (size_t m = 0; m < meters_.size(); ++m) {
      const meter_disc& md = meters_[m];
      const double c = -d.dot(md.axis);  // the meter looks along axis: light travels against it
      if (c < md.cos_half) continue;
      const double s = (md.centre - o).dot(md.axis) / -c;  // distance to the aperture's plane
      if (!(s > 0.0 && s < length)) continue;
      if ((o + s * d - md.centre).squaredNorm() > md.radius2) continue;
      ++t.meters[m].counts[size_t(batch)];
    }
  }

  // The virtual detectors that detector hit h carries (sharing its surface there) count first.
  template <class hook>
  void carried_passes(const ray_hit& h, const vec3& dir, double q, int batch, tallies& t,
                      hook&& on_hit) const {
    const face_attachment* a = s_.attachments(h.attach);
    const uint32_t n = s_.attachment_list_at(h.attach).count;
    for (uint32_t i = 0; i < n; ++i) {
      const detector_locator& df = frames_[size_t(a[i].detector)];
      if (!df.covers(h.p)) continue;
      ray_hit dh = h;
      dh.surface = s_.detector_surface(size_t(a[i].detector));
      dh.attach = -1;
      dh.ng = df.front_normal(h.p);
      on_hit(dh, dir, q);
      detector_pass(a[i].detector, h.p, dir, dir.dot(dh.ng) < 0.0, dh.ng, batch, t);
    }
  }

  void count_front(int di, size_t cell, int angular, bool in_cone, int batch, tallies& t) const {
    detector_counts& dc = t.detectors[size_t(di)];
    ++dc.counts[size_t(batch) * dc.cells + cell];
    if (in_cone) {
      detector_counts& lc = t.luminance[size_t(di)];
      ++lc.counts[size_t(batch) * lc.cells + cell];
    }
    if (angular >= 0) {
      detector_counts& ac = t.angular[size_t(di)];
      ++ac.counts[size_t(batch) * ac.cells + size_t(angular)];
    }
  }

  // The attachments of face hit h at one moment of the photon's interaction: `when` is
  // incident (arriving from `side` along dir, before the face acts), exiting (leaving into
  // `side` along dir, after it) or absorbed (by the face, arriving from `side`). Detector
  // layers on the side concerned are passed (before and after the face acts); receivers of
  // that kind count. Every count is offered to on_hit as a hit on the detector's surface
  // record, with a normal the photon travels against. True when a detector stopped the photon.
  template <class hook>
  bool face_events(const ray_hit& h, const vec3& dir, int side, attach_kind when, double q, int batch,
                   tallies& t, hook&& on_hit) const {
    const face_attachment* a = s_.attachments(h.attach);
    const uint32_t n = s_.attachment_list_at(h.attach).count;
    // Arriving, the photon passes the detectors on its side before the face's receivers count
    // it; leaving, the receivers count it before it passes the detectors beyond.
    for (int round = 0; round < 2; ++round) {
      const bool layers = (round == 0) == (when == attach_kind::incident);
      for (uint32_t i = 0; i < n; ++i) {
        const face_attachment& at = a[i];
        if ((at.kind == attach_kind::layer) != layers) continue;
        ray_hit dh = h;
        dh.surface = s_.detector_surface(size_t(at.detector));
        dh.attach = -1;
        if (layers) {
          if (when == attach_kind::absorbed || at.side != side) continue;
          const detector_locator& df = frames_[size_t(at.detector)];
          if (!df.covers(h.p)) continue;
          dh.ng = df.front_normal(h.p);
          on_hit(dh, dir, q);
          if (detector_pass(at.detector, h.p, dir, dir.dot(dh.ng) < 0.0, dh.ng, batch, t)) return true;
        } else if (at.kind == when && side_counts(at.side, side)) {
          dh.ng = dir.dot(h.ng) < 0.0 ? h.ng : vec3(-h.ng);
          on_hit(dh, dir, q);
          detector_pass(at.detector, h.p, dir, true, dh.ng, batch, t);  // receivers never stop photons
        }
      }
    }
    return false;
  }

  const scene& s_;
  const trace_settings& st_;
  std::vector<detector_locator> frames_;
  std::vector<const path_filter*> filters_;  // per detector, its path_filter or none
  bool recording_ = false;
  struct meter_disc {
    vec3 centre, axis;  // the aperture's centre; where the meter looks (unit)
    double radius2, cos_half;
  };
  std::vector<meter_disc> meters_;  // with trace_settings::meters
  std::vector<far_field_locator> far_frames_;
  std::vector<double> cumulative_;
  std::vector<double> source_q_;

 public:
  int mis_max_vertices = 1 << 30;
};

}  // namespace lg
