// scene::attach_faces (core/face_attachments.h): finds the detectors that lie on object faces,
// cuts their own triangles away there, and gives every face the detectors and receivers that
// count at it.
#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <map>

#include "core/scene.h"

namespace lg {
namespace {

// Embree filter on a detector's triangles: inside its coincident region a hit is no hit, the
// faces there carry the detector.
void reject_coincident(const RTCFilterFunctionNArguments* args) {
  const auto& f = *static_cast<const detector_mask_filter*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    // During the filter the ray's tfar holds the distance of the hit on trial.
    const double t = RTCRayN_tfar(args->ray, args->N, i);
    const vec3 p(RTCRayN_org_x(args->ray, args->N, i) + t * RTCRayN_dir_x(args->ray, args->N, i),
                 RTCRayN_org_y(args->ray, args->N, i) + t * RTCRayN_dir_y(args->ray, args->N, i),
                 RTCRayN_org_z(args->ray, args->N, i) + t * RTCRayN_dir_z(args->ray, args->N, i));
    const Eigen::Vector2d q = f.locator.local(p);
    if (f.mask.find(q.x(), q.y()) >= 0) args->valid[i] = 0;
  }
}

enum class coincidence { none, on, crossing };

using point2 = Eigen::Vector2d;

// Whether the triangle (2-D) and the rectangle [-hw, hw] x [-hh, hh] overlap with a positive
// area (separating axes: the rectangle's two and the triangle's three edge normals).
bool overlaps_rectangle(const point2 p[3], double hw, double hh, double slack) {
  const auto separated = [&](const point2& axis) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int k = 0; k < 3; ++k) {
      const double s = axis.dot(p[k]);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    const double r = std::abs(axis.x()) * hw + std::abs(axis.y()) * hh;
    const double len = axis.norm();
    return hi <= -r + slack * len || lo >= r - slack * len;
  };
  if (separated(point2(1, 0)) || separated(point2(0, 1))) return false;
  for (int k = 0; k < 3; ++k) {
    const point2 e = p[(k + 1) % 3] - p[k];
    if (separated(point2(-e.y(), e.x()))) return false;
  }
  return true;
}

// How triangle v lies against detector d: on it (within tol), crossing it in a way that no
// tracing could resolve (the facets of a solid tessellated more coarsely than the cylinder
// through its vertices), or neither. `depth` gets how far a crossing triangle's interior lies
// off the cylinder.
coincidence classify(const irradiance_detector& d, const detector_locator& loc, const vec3 v[3],
                     double tol, double& depth) {
  if ((v[1] - v[0]).cross(v[2] - v[0]).squaredNorm() <= 0.0) return coincidence::none;
  if (d.shape == detector_shape::plane) {
    for (int k = 0; k < 3; ++k)
      if (std::abs((v[k] - loc.center).dot(loc.axis)) > tol) return coincidence::none;
    point2 p[3];
    for (int k = 0; k < 3; ++k) p[k] = loc.local(v[k]);
    return overlaps_rectangle(p, loc.half_w, loc.half_h, tol) ? coincidence::on : coincidence::none;
  }
  const auto radial = [&](const vec3& x) {
    const vec3 q = x - loc.center;
    return (q - q.dot(loc.axis) * loc.axis).norm();
  };
  double a_lo = HUGE_VAL, a_hi = -HUGE_VAL;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(radial(v[k]) - d.radius) > tol) return coincidence::none;
    const double a = (v[k] - loc.center).dot(loc.axis);
    a_lo = std::min(a_lo, a);
    a_hi = std::max(a_hi, a);
  }
  if (a_hi <= -loc.half_w + tol || a_lo >= loc.half_w - tol) return coincidence::none;
  // The interior: a side facet of a cylinder tessellated with N segments lies up to
  // r (1 - cos(pi / N)) inside its circle; from 23 segments on (1 % of r) the facets count as
  // on the cylinder, whose own facets deviate 128 times less.
  depth = 0.0;
  const vec3 mid[4] = {(v[0] + v[1] + v[2]) / 3.0, 0.5 * (v[0] + v[1]), 0.5 * (v[1] + v[2]),
                       0.5 * (v[2] + v[0])};
  for (const vec3& m : mid) depth = std::max(depth, std::abs(radial(m) - d.radius));
  return depth <= tol + 0.01 * d.radius ? coincidence::on : coincidence::crossing;
}

std::string fmt_mm(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// Whether two detectors lie in one surface where they overlap (tol: the larger of their face
// tolerances). Traced as they are, a photon crossing there would meet only one of them.
bool detectors_overlap(const irradiance_detector& a, const irradiance_detector& b, double tol) {
  if (a.receiver || b.receiver || a.shape != b.shape) return false;
  const vec3 na = a.normal.normalized(), nb = b.normal.normalized();
  if (std::abs(na.dot(nb)) < 1.0 - 1e-9) return false;
  const detector_locator la(a), lb(b);
  bool overlap = false;
  if (a.shape == detector_shape::plane) {
    if (std::abs((b.center - a.center).dot(na)) > tol) return false;
    // b's rectangle in a's frame, as two triangles against a's rectangle.
    const vec3 c[4] = {b.center + lb.half_w * lb.right + lb.half_h * lb.up,
                       b.center - lb.half_w * lb.right + lb.half_h * lb.up,
                       b.center - lb.half_w * lb.right - lb.half_h * lb.up,
                       b.center + lb.half_w * lb.right - lb.half_h * lb.up};
    const point2 t1[3] = {la.local(c[0]), la.local(c[1]), la.local(c[2])};
    const point2 t2[3] = {la.local(c[0]), la.local(c[2]), la.local(c[3])};
    overlap = overlaps_rectangle(t1, la.half_w, la.half_h, tol) || overlaps_rectangle(t2, la.half_w, la.half_h, tol);
  } else {
    const vec3 q = b.center - a.center;
    const double off_axis = (q - q.dot(na) * na).norm();
    const double sag = a.radius * (1.0 - std::cos(pi / a.facets())) + b.radius * (1.0 - std::cos(pi / b.facets()));
    if (off_axis > tol || std::abs(a.radius - b.radius) > tol + sag) return false;
    const double da = q.dot(na);
    overlap = std::abs(da) < la.half_w + lb.half_w - tol;
  }
  return overlap;
}

}  // namespace

void scene::attach_faces() {
  attachments_.clear();
  attachment_lists_.clear();
  for (auto& g : geometries_) {
    g.has_attachments = false;
    for (auto& ti : g.info) ti.attach = -1;
  }
  for (size_t i = 0; i < detectors_.size(); ++i) {
    double extent = 1.0;
    if (!detectors_[i].receiver)
      for (const vec3& p : detectors_[i].mesh().positions) extent = std::max(extent, p.cwiseAbs().maxCoeff());
    masks_[i]->tolerance = 64.0 * double(FLT_EPSILON) * extent;
  }
  // Detectors in one surface: the virtual one is carried by the other (an absorbing one if there
  // is one), which counts it first wherever they overlap; two absorbing ones cannot share a
  // place (which would take the light?), and a carrier carries from one surface only.
  std::vector<int> carrier(detectors_.size(), -1);
  for (size_t j = 0; j < detectors_.size(); ++j)
    for (size_t i = 0; i < j; ++i) {
      const irradiance_detector &a = detectors_[i], &b = detectors_[j];
      const double tol = std::max(masks_[i]->tolerance, masks_[j]->tolerance);
      if (!detectors_overlap(a, b, tol)) continue;
      if (a.absorbing && b.absorbing)
        throw detector_placement_error(
            int(j), "absorbing detectors '" + a.id + "' and '" + b.id +
                        "' lie in one surface where they overlap: only one of them could take the "
                        "light there; make one virtual (\"absorbing\": false) or move it by at least " +
                        fmt_mm(2.0 * tol) + " mm");
      const size_t host = b.absorbing ? j : i, guest = host == i ? j : i;
      if (carrier[guest] >= 0 || carrier[host] >= 0 ||
          std::count(carrier.begin(), carrier.end(), int(guest)) > 0)
        throw detector_placement_error(
            int(j), "detector '" + b.id + "' lies in one surface with '" + a.id +
                        "' and a third detector where they overlap: at most two detectors may share "
                        "a place; move one by at least " + fmt_mm(2.0 * tol) + " mm");
      carrier[guest] = int(host);
    }

  struct record {
    unsigned geom, prim;
    face_attachment a;
  };
  std::vector<record> recs;

  // 1. Detectors lying on faces: attached as layers, their own triangles cut away there.
  for (size_t di = 0; di < detectors_.size(); ++di) {
    const irradiance_detector& d = detectors_[di];
    if (d.receiver) continue;
    const detector_locator& loc = masks_[di]->locator;
    const double tol = masks_[di]->tolerance;
    std::vector<coincident_mask::triangle> tris;
    std::vector<size_t> tri_object;
    for (size_t oi = 0; oi < objects_.size(); ++oi) {
      const unsigned g = object_geom_[oi];
      const geometry_record& rec = geometries_[g];
      for (size_t f = 0; f < rec.triangles.size(); ++f) {
        vec3 v[3];
        for (int k = 0; k < 3; ++k) v[k] = rec.vertices[rec.triangles[f][size_t(k)]].cast<double>();
        double depth = 0.0;
        const coincidence c = classify(d, loc, v, tol, depth);
        if (c == coincidence::none) continue;
        const surface& sf = surfaces_[size_t(rec.info[f].surface)];
        if (c == coincidence::crossing)
          throw detector_placement_error(
              int(di), "cylinder detector '" + d.id + "' (radius " + fmt_mm(d.radius) +
                           " mm) runs through the vertices of '" + sf.name + "', whose flat facets lie up to " +
                           fmt_mm(depth) + " mm inside it (face " + std::to_string(f) +
                           "): photons on the far side of those facets would be counted. Give the "
                           "detector a radius at least " + fmt_mm(depth + 2.0 * tol) +
                           " mm larger, tessellate '" + objects_[oi].id +
                           "' with at least 24 segments, or count at the faces with a surface_receiver");
        if (sf.emitter >= 0)
          throw detector_placement_error(
              int(di), "detector '" + d.id + "' lies on the emitting faces '" + sf.name +
                           "' (a surface source): move it at least " + fmt_mm(2.0 * tol) + " mm off them");
        int8_t side = 1;  // outside a solid
        if (sf.solid < 0) {
          const triangle_info& ti = rec.info[f];
          const vec3 n(ti.n[0], ti.n[1], ti.n[2]);
          side = loc.front_normal((v[0] + v[1] + v[2]) / 3.0).dot(n) >= 0.0 ? 1 : -1;
        }
        recs.push_back({g, unsigned(f), {int(di), attach_kind::layer, side}});
        tris.push_back({loc.local(v[0]), loc.local(v[1]), loc.local(v[2]), g, unsigned(f)});
        tri_object.push_back(oi);
      }
    }
    // Where the detector shares its surface with its carrier (another detector), the carrier's
    // triangles carry it.
    const size_t on_faces = tris.size();
    if (carrier[di] >= 0) {
      const unsigned g = unsigned(detector_geom_[size_t(carrier[di])]);
      const geometry_record& rec = geometries_[g];
      for (size_t f = 0; f < rec.triangles.size(); ++f) {
        vec3 v[3];
        point2 p[3];
        for (int k = 0; k < 3; ++k) {
          v[k] = rec.vertices[rec.triangles[f][size_t(k)]].cast<double>();
          p[k] = loc.local(v[k]);
        }
        const bool cyl = d.shape == detector_shape::cylinder;
        if (!cyl && !overlaps_rectangle(p, loc.half_w, loc.half_h, tol)) continue;
        recs.push_back({g, unsigned(f), {int(di), attach_kind::layer, 0}});
        tris.push_back({p[0], p[1], p[2], g, unsigned(f)});
      }
    }
    if (tris.empty()) continue;
    // Faces of two objects under one detector (touching solids): outside of which?
    for (size_t k = 1; k < on_faces; ++k) {
      if (tri_object[k] == tri_object[0]) continue;
      std::vector<coincident_mask::triangle> first_object;
      for (size_t j = 0; j < on_faces; ++j)
        if (tri_object[j] == tri_object[0]) first_object.push_back(tris[j]);
      coincident_mask m;
      const bool cyl = d.shape == detector_shape::cylinder;
      m.build(first_object, -loc.half_w, cyl ? -pi * d.radius : -loc.half_h, loc.half_w,
              cyl ? pi * d.radius : loc.half_h, cyl, -tol);
      for (size_t j = 0; j < on_faces; ++j) {
        if (tri_object[j] == tri_object[0]) continue;
        const point2 c = (tris[j].a + tris[j].b + tris[j].c) / 3.0;
        if (m.find(c.x(), c.y()) >= 0)
          throw detector_placement_error(
              int(di), "detector '" + d.id + "' lies where faces of '" + objects_[tri_object[0]].id +
                           "' and '" + objects_[tri_object[j]].id +
                           "' touch: it is not clear on which side of them it is; move it off them by at least " +
                           fmt_mm(2.0 * tol) + " mm");
      }
      break;
    }
    const bool cyl = d.shape == detector_shape::cylinder;
    masks_[di]->mask.build(std::move(tris), -loc.half_w, cyl ? -pi * d.radius : -loc.half_h, loc.half_w,
                           cyl ? pi * d.radius : loc.half_h, cyl, tol);
    RTCGeometry geom = rtcGetGeometry(rtc_scene_, unsigned(detector_geom_[di]));
    rtcSetGeometryUserData(geom, masks_[di].get());
    rtcSetGeometryIntersectFilterFunction(geom, reject_coincident);
    rtcSetGeometryOccludedFilterFunction(geom, reject_coincident);
    rtcCommitGeometry(geom);
  }

  // 2. Receivers: every face of their roles.
  for (size_t di = 0; di < detectors_.size(); ++di) {
    const irradiance_detector& d = detectors_[di];
    if (!d.receiver) continue;
    for (const auto& [object, role] : d.faces) {
      const unsigned g = object_geom_.at(size_t(object));
      const triangle_mesh& m = objects_[size_t(object)].mesh;
      for (size_t f = 0; f < m.triangles.size(); ++f)
        if (m.face_role[f] == role) {
          if (surfaces_[size_t(geometries_[g].info[f].surface)].emitter >= 0)
            throw detector_placement_error(int(di), "surface_receiver '" + d.id + "' counts at '" +
                                                        surfaces_[size_t(geometries_[g].info[f].surface)].name +
                                                        "', which emits (a surface source): count "
                                                        "the source's light elsewhere");
          recs.push_back({g, unsigned(f), {int(di), d.measure, d.side}});
        }
    }
  }

  // 3. One list per distinct set of attachments; every face points at its list. Within a list
  // virtual detectors come before absorbing ones: where two share a place, both count.
  std::sort(recs.begin(), recs.end(), [&](const record& a, const record& b) {
    if (a.geom != b.geom) return a.geom < b.geom;
    if (a.prim != b.prim) return a.prim < b.prim;
    const bool aa = detectors_[size_t(a.a.detector)].absorbing, ba = detectors_[size_t(b.a.detector)].absorbing;
    if (aa != ba) return ba;
    return a.a.detector < b.a.detector;
  });
  std::map<std::vector<std::array<int, 3>>, int> lists;
  for (size_t i = 0; i < recs.size();) {
    size_t j = i;
    std::vector<std::array<int, 3>> key;
    while (j < recs.size() && recs[j].geom == recs[i].geom && recs[j].prim == recs[i].prim) {
      key.push_back({recs[j].a.detector, int(recs[j].a.kind), int(recs[j].a.side)});
      ++j;
    }
    auto [it, fresh] = lists.try_emplace(key, int(attachment_lists_.size()));
    if (fresh) {
      attachment_lists_.push_back({uint32_t(attachments_.size()), uint32_t(j - i)});
      for (size_t k = i; k < j; ++k) attachments_.push_back(recs[k].a);
    }
    geometry_record& g = geometries_[recs[i].geom];
    g.info[recs[i].prim].attach = it->second;
    g.has_attachments = true;
    i = j;
  }
}

}  // namespace lg
