#include "core/scene.h"

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <stdexcept>

#include "core/shapes.h"

namespace lg {
namespace {

void embree_error(void*, RTCError code, const char* msg) {
  std::fprintf(stderr, "lightguide: Embree error %d: %s\n", int(code), msg ? msg : "");
}

// One device for the process, with its error callback registered once (Embree tutorial habit).
RTCDevice shared_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("verbose=0");
    if (!d) throw std::runtime_error("cannot create the Embree device");
    rtcSetDeviceErrorFunction(d, embree_error, nullptr);
    return d;
  }();
  return device;
}

}  // namespace

scene::scene() : device_(shared_device()) {
  rtc_scene_ = rtcNewScene(device_);
  // Robust mode: watertight triangle tests, so grazing rays cannot slip through shared edges.
  // The context filter finds faces of touching solids that coincide with the first hit.
  rtcSetSceneFlags(rtc_scene_, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  rtcSetSceneBuildQuality(rtc_scene_, RTC_BUILD_QUALITY_HIGH);
}

scene::~scene() {
  if (rtc_scene_) rtcReleaseScene(rtc_scene_);
}

int scene::add_material(std::string name, std::unique_ptr<material> m) {
  material_names_.push_back(std::move(name));
  materials_.push_back(std::move(m));
  return int(materials_.size() - 1);
}

int scene::find_material(const std::string& name) const {
  for (size_t i = 0; i < material_names_.size(); ++i)
    if (material_names_[i] == name) return int(i);
  return -1;
}

int scene::add_object(scene_object o) {
  const std::string where = "object '" + o.id + "'";
  if (o.mesh.triangles.empty()) throw std::invalid_argument(where + ": mesh has no faces");
  if (o.role_material.size() != o.mesh.roles.size())
    throw std::invalid_argument(where + ": one material per surface role is required");
  for (size_t r = 0; r < o.role_material.size(); ++r) {
    const int m = o.role_material[r];
    if (m < 0 || m >= int(materials_.size()))
      throw std::invalid_argument(where + ": role '" + o.mesh.roles[r] + "' has no material");
    if (materials_[m]->is_dielectric() && o.medium < 0)
      throw std::invalid_argument(where + ": dielectric surfaces must bound a closed solid");
  }
  for (size_t f = 0; f < o.mesh.triangles.size(); ++f)
    for (uint32_t v : o.mesh.triangles[f])
      if (v >= o.mesh.positions.size())
        throw std::invalid_argument(where + ": face " + std::to_string(f) + " uses vertex " +
                                    std::to_string(v) + ", which does not exist");
  for (size_t i = 0; i < o.mesh.positions.size(); ++i)
    if (!o.mesh.positions[i].allFinite())
      throw std::invalid_argument(where + ": vertex " + std::to_string(i) + " is not finite");

  int solid = -1;
  if (o.medium >= 0) {
    if (!materials_[o.medium]->is_dielectric())
      throw std::invalid_argument(where + ": the medium inside a solid must be a dielectric");
    if (auto err = check_closed(o.mesh))
      throw std::invalid_argument(where + " is used as a solid but " + *err);
    if (signed_volume(o.mesh) < 0.0) flip_orientation(o.mesh);  // normals point outward
    const material& mm = *materials_[o.medium];
    media_.push_back({o.medium, mm.ior(), mm.absorption_per_mm(), o.id});
    solid = int(media_.size() - 1);
  }
  const int index = int(objects_.size());
  std::vector<int32_t> role_surface(o.mesh.roles.size());
  for (size_t r = 0; r < o.mesh.roles.size(); ++r) {
    surfaces_.push_back({o.role_material[r], index, solid, -1, o.id + "/" + o.mesh.roles[r]});
    role_surface[r] = int32_t(surfaces_.size() - 1);
  }
  std::vector<int32_t> face_surface(o.mesh.triangles.size());
  for (size_t f = 0; f < face_surface.size(); ++f) face_surface[f] = role_surface[o.mesh.face_role[f]];
  object_geom_.push_back(attach(o.mesh, std::move(face_surface)));
  objects_.push_back(std::move(o));
  return index;
}

int scene::add_detector(irradiance_detector d) {
  const int index = int(detectors_.size());
  surfaces_.push_back({-1, -1, -1, index, d.id});
  detector_surface_.push_back(int(surfaces_.size() - 1));
  if (d.receiver) {
    detector_geom_.push_back(-1);  // counts at object faces only
  } else {
    const triangle_mesh m = d.mesh();
    detector_geom_.push_back(int(attach(m, std::vector<int32_t>(m.triangles.size(), int32_t(surfaces_.size() - 1)))));
  }
  masks_.push_back(std::make_unique<detector_mask_filter>(detector_mask_filter{detector_locator(d), {}}));
  detectors_.push_back(std::move(d));
  return index;
}

void scene::add_source(std::unique_ptr<source> s) { sources_.push_back(std::move(s)); }

int scene::add_surface_emitter(int object, int role, bool front, double flux_lm) {
  const scene_object& o = objects_.at(size_t(object));
  std::vector<std::array<vec3, 3>> tris;
  for (size_t f = 0; f < o.mesh.triangles.size(); ++f) {
    if (role >= 0 && o.mesh.face_role[f] != role) continue;
    const auto& t = o.mesh.triangles[f];
    tris.push_back({o.mesh.positions[t[0]], o.mesh.positions[t[1]], o.mesh.positions[t[2]]});
  }
  if (tris.empty()) throw std::invalid_argument("object '" + o.id + "': no faces to emit from");
  const std::string name = o.id + (role >= 0 ? "/" + o.mesh.roles[size_t(role)] : std::string());
  sources_.push_back(make_surface_emitter(flux_lm, std::move(tris), front, name));
  const int index = int(sources_.size() - 1);
  for (auto& sf : surfaces_) {
    if (sf.object != object) continue;
    if (role >= 0 && sf.name != o.id + "/" + o.mesh.roles[size_t(role)]) continue;
    if (sf.emitter >= 0)
      throw std::invalid_argument("surface '" + sf.name + "' already has an emitter");
    sf.emitter = index;
    sf.emit_front = front;
  }
  return index;
}

int scene::add_camera(luminance_camera c) {
  cameras_.push_back(std::move(c));
  return int(cameras_.size() - 1);
}

namespace {

// Sets the bit of every face that shares an edge with a face turned by more than 10 degrees,
// or an edge used by more than two faces.
void mark_sharp(const std::vector<vec3f>& verts, const std::vector<std::array<uint32_t, 3>>& tris,
                std::vector<uint64_t>& sharp) {
  sharp.assign((tris.size() + 63) / 64, 0);
  std::vector<std::pair<uint64_t, uint32_t>> edges;  // (undirected edge key, face)
  edges.reserve(3 * tris.size());
  for (size_t f = 0; f < tris.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint64_t a = tris[f][k], b = tris[f][(k + 1) % 3];
      edges.push_back({std::min(a, b) << 32 | std::max(a, b), uint32_t(f)});
    }
  std::sort(edges.begin(), edges.end());
  const auto normal = [&](uint32_t f) {
    const vec3 a = verts[tris[f][0]].cast<double>();
    return vec3((verts[tris[f][1]].cast<double>() - a).cross(verts[tris[f][2]].cast<double>() - a)).normalized();
  };
  const auto mark = [&](uint32_t f) { sharp[f >> 6] |= uint64_t(1) << (f & 63); };
  const double cos_limit = std::cos(10.0 * pi / 180.0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i > 2) {
      for (size_t k = i; k < j; ++k) mark(edges[k].second);
    } else if (j - i == 2 && normal(edges[i].second).dot(normal(edges[i + 1].second)) < cos_limit) {
      mark(edges[i].second);
      mark(edges[i + 1].second);
    }
    i = j;
  }
}

}  // namespace

void scene::mark_sharp_faces(geometry_record& rec) { mark_sharp(rec.vertices, rec.triangles, rec.sharp); }

unsigned scene::attach(const triangle_mesh& mesh, std::vector<int32_t> face_surface) {
  geometry_record rec;
  rec.vertices.reserve(mesh.positions.size() + 1);  // + Embree's padding, below
  for (const vec3& p : mesh.positions) rec.vertices.push_back(p.cast<float>());
  rec.triangles = mesh.triangles;
  rec.info.resize(mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    // From the float vertices Embree intersects, so planes and edges match its triangles.
    const auto& t = mesh.triangles[f];
    const vec3 a = rec.vertices[t[0]].cast<double>(), b = rec.vertices[t[1]].cast<double>(),
               c = rec.vertices[t[2]].cast<double>();
    const vec3 n = (b - a).cross(c - a);
    const double area2 = n.norm();
    triangle_info& ti = rec.info[f];
    const Eigen::Vector3f nf = area2 > 0.0 ? Eigen::Vector3f(vec3(n / area2).cast<float>()) : Eigen::Vector3f::UnitZ();
    for (int k = 0; k < 3; ++k) ti.n[k] = nf[k];
    ti.d = nf.cast<double>().dot(a);
    const double edge[3] = {(c - b).norm(), (c - a).norm(), (b - a).norm()};
    for (int k = 0; k < 3; ++k) ti.h[k] = edge[k] > 0.0 ? float(area2 / edge[k]) : 0.0f;
    ti.surface = face_surface[f];
    ti.attach = -1;
    rec.min_altitude = std::min(rec.min_altitude, double(std::min({ti.h[0], ti.h[1], ti.h[2]})));
    if (f == 0) rec.uniform_surface = ti.surface;
    if (ti.surface != rec.uniform_surface) rec.uniform_surface = -1;
  }
  mark_sharp_faces(rec);

  RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree reads the record's own arrays (no second copy: 12 bytes a vertex and a triangle).
  // Its 16-byte vertex loads may read 4 bytes past the last vertex: one spare vertex, not
  // counted, pads the array.
  const size_t vertex_count = rec.vertices.size();
  rec.vertices.push_back(vec3f::Zero());
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, rec.vertices.data(),
                             0, sizeof(vec3f), vertex_count);
  static_assert(sizeof(std::array<uint32_t, 3>) == 3 * sizeof(unsigned));
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, rec.triangles.data(), 0,
                             sizeof(std::array<uint32_t, 3>), rec.triangles.size());
  rtcCommitGeometry(g);
  const unsigned id = rtcAttachGeometry(rtc_scene_, g);
  rtcReleaseGeometry(g);
  if (id != geometries_.size()) throw std::logic_error("Embree geometry ids are not sequential");
  geometries_.push_back(std::move(rec));
  return id;
}

void scene::commit() {
  bounds_ = Eigen::AlignedBox3d();
  object_area_ = 0.0;
  for (const auto& o : objects_) {
    for (const vec3& p : o.mesh.positions) bounds_.extend(p);
    object_area_ += surface_area(o.mesh);
  }
  for (const auto& d : detectors_) {
    if (d.receiver) continue;  // on object faces: no surface of its own
    for (const vec3& p : d.mesh().positions) bounds_.extend(p);
    object_area_ += d.area_mm2();
  }
  for (const auto& src : sources_) bounds_.extend(src->reference_point());
  attach_faces();
  rtcCommitScene(rtc_scene_);
  committed_ = true;
  // Solids whose (slightly grown) boxes meet may share faces: only then look for coincident hits.
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const auto& o : objects_) {
    if (o.medium < 0) continue;
    Eigen::AlignedBox3d b;
    for (const vec3& p : o.mesh.positions) b.extend(p);
    const double pad = 1e-4 * std::max(1.0, b.diagonal().norm());
    boxes.push_back(Eigen::AlignedBox3d(b.min().array() - pad, b.max().array() + pad));
  }
  solids_may_touch_ = false;
  for (size_t i = 0; i < boxes.size(); ++i)
    for (size_t j = i + 1; j < boxes.size(); ++j)
      if (boxes[i].intersects(boxes[j])) solids_may_touch_ = true;
  source_media_.clear();
  for (const auto& s : sources_) source_media_.push_back(media_at(s->reference_point()));
}

const surface_regions& scene::regions() const {
  std::call_once(regions_once_, [&] {
    for (const geometry_record& g : geometries_) {
      std::vector<int32_t> face_surface(g.info.size());
      for (size_t f = 0; f < g.info.size(); ++f) face_surface[f] = g.info[f].surface;
      regions_.add_mesh(g.vertices, g.triangles, face_surface);
    }
    regions_.finish();
  });
  return regions_;
}

size_t scene::triangle_count() const {
  size_t n = 0;
  for (const auto& g : geometries_) n += g.triangles.size();
  return n;
}

double scene::total_flux_lm() const {
  double f = 0.0;
  for (const auto& s : sources_) f += s->flux_lm();
  return f;
}

namespace {

RTCRayHit make_ray(const vec3& o, const vec3& d, double tnear, double tfar) {
  RTCRayHit rh;
  rh.ray.org_x = float(o.x());
  rh.ray.org_y = float(o.y());
  rh.ray.org_z = float(o.z());
  rh.ray.dir_x = float(d.x());
  rh.ray.dir_y = float(d.y());
  rh.ray.dir_z = float(d.z());
  rh.ray.tnear = float(tnear);
  rh.ray.tfar = tfar < double(FLT_MAX) ? float(tfar) : std::numeric_limits<float>::infinity();
  rh.ray.mask = ~0u;
  rh.ray.time = 0.0f;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// Intersection context that rejects every hit on one geometry.
struct excluding_context {
  RTCIntersectContext base;  // first member: Embree passes &base back to the filter
  unsigned exclude;
};

void reject_excluded(const RTCFilterFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const excluding_context*>(args->context);
  for (unsigned i = 0; i < args->N; ++i)
    if (args->valid[i] != 0 && RTCHitN_geomID(args->hit, args->N, i) == ctx->exclude)
      args->valid[i] = 0;
}

}  // namespace

bool scene::trace(RTCRayHit& rh, RTCIntersectContext& ctx, ray_hit& hit) const {
  rtcIntersect1(rtc_scene_, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  const geometry_record& g = geometries_[rh.hit.geomID];
  hit.t = rh.ray.tfar;
  // Embree's geometric normal follows the winding order, like ours; it is in the cache.
  hit.ng = vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  hit.geom = rh.hit.geomID;
  hit.prim = rh.hit.primID;
  // From the float ray Embree traced, so t matches its origin and direction.
  const vec3 of(rh.ray.org_x, rh.ray.org_y, rh.ray.org_z), df(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
  hit.p = of + hit.t * df;
  // Float barycentrics can put the point just outside the triangle (u + v = 1 + 1 ulp). At a
  // corner of a solid the offset origin then lies outside the neighbouring face and the photon
  // escapes (1 in 20000 photons in a 2 x 2 x 1000 mm TIR rod). A point farther than twice the
  // offset distance (plus the float error of t) from every edge is safe; distance to the edge
  // opposite vertex k = barycentric_k x altitude_k.
  const double u = rh.hit.u, v = rh.hit.v, b0 = 1.0 - u - v;
  const double margin = offset_distance(hit.p);
  const double t_err = 4.0 * double(FLT_EPSILON) * (of.cwiseAbs().maxCoeff() + hit.t);
  const double safe = margin + t_err;
  const double b_min = std::min(b0, std::min(u, v));

  const bool sharp = g.is_sharp(rh.hit.primID);

  // Fastest: one surface for the whole mesh, no sharp edge near, and t accurate enough that
  // the point is within a quarter offset of the plane. Touches no per-triangle memory.
  if (g.uniform_surface >= 0 && !g.has_attachments &&
      t_err * std::abs(df.dot(hit.ng)) <= 0.5 * margin * df.norm() &&
      (!sharp || b_min * g.min_altitude >= safe)) {
    hit.surface = g.uniform_surface;
    hit.attach = -1;
    return true;
  }
  // Otherwise one cache line per triangle: surface id, plane and altitudes.
  const triangle_info& ti = g.info[rh.hit.primID];
  hit.surface = ti.surface;
  hit.attach = ti.attach;
  // Onto the plane, in double, with the normal its offset was computed with (Embree's float
  // normal and a double plane offset disagree by up to 5e-4 mm at 300 mm from the origin).
  hit.ng = vec3(ti.n[0], ti.n[1], ti.n[2]);
  hit.p -= (hit.ng.dot(hit.p) - ti.d) * hit.ng;
  if (!sharp || (b0 * ti.h[0] >= safe && u * ti.h[1] >= safe && v * ti.h[2] >= safe)) return true;

  // Near an edge: rebuild the point from barycentrics on the exact triangle and keep it one
  // offset distance inside every edge, or midway where the triangle is narrower than that (the
  // tips of long thin triangles).
  const auto& tri = g.triangles[rh.hit.primID];
  const vec3 v0 = g.vertices[tri[0]].cast<double>();
  const vec3 e1 = g.vertices[tri[1]].cast<double>() - v0;
  const vec3 e2 = g.vertices[tri[2]].cast<double>() - v0;
  hit.p = v0 + u * e1 + v * e2;
  const vec3 corner[3] = {v0, v0 + e1, v0 + e2};
  vec3 inward[3];
  double dist[3];
  for (int k = 0; k < 3; ++k) {
    inward[k] = hit.ng.cross(corner[(k + 1) % 3] - corner[k]).normalized();
    dist[k] = (hit.p - corner[k]).dot(inward[k]);
  }
  for (int pass = 0; pass < 2; ++pass)  // a second pass settles points outside two edges
    for (int k = 0; k < 3; ++k) {
      if (dist[k] >= margin) continue;
      double room = std::numeric_limits<double>::infinity();  // to the far side along inward[k]
      for (int j = 0; j < 3; ++j) {
        const double rate = inward[k].dot(inward[j]);
        if (j != k && rate < 0.0) room = std::min(room, dist[j] / -rate);
      }
      const double step = std::min(margin - dist[k], 0.5 * (room - dist[k]));
      if (step <= 0.0) continue;
      hit.p += step * inward[k];
      for (int j = 0; j < 3; ++j) dist[j] += step * inward[k].dot(inward[j]);
    }
  return true;
}

ray_hit scene::face_hit(unsigned geom, unsigned prim, const vec3& p) const {
  const triangle_info& ti = geometries_[geom].info[prim];
  ray_hit h;
  h.t = 0.0;
  h.ng = vec3(ti.n[0], ti.n[1], ti.n[2]);
  h.p = p - (h.ng.dot(p) - ti.d) * h.ng;
  h.surface = ti.surface;
  h.geom = geom;
  h.prim = prim;
  h.attach = ti.attach;
  return h;
}

bool scene::intersect(const vec3& o, const vec3& d, ray_hit& hit, double tfar) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = make_ray(o, d, 0.0, tfar);
  return trace(rh, ctx, hit);
}

bool scene::intersect_excluding(const vec3& o, const vec3& d, unsigned exclude, double tnear,
                                double tfar, ray_hit& hit) const {
  excluding_context ctx;
  rtcInitIntersectContext(&ctx.base);
  ctx.base.filter = reject_excluded;
  ctx.exclude = exclude;
  RTCRayHit rh = make_ray(o, d, std::max(0.0, tnear), tfar);
  return trace(rh, ctx.base, hit);
}

double scene::offset_distance(const vec3& p) {
  // A few float ulps of the largest coordinate: Embree works in float.
  return 16.0 * double(FLT_EPSILON) * std::max(1.0, p.cwiseAbs().maxCoeff());
}

vec3 scene::offset_origin(const vec3& p, const vec3& ng, const vec3& side) {
  const double eps = offset_distance(p);
  return p + (side.dot(ng) >= 0.0 ? eps : -eps) * ng;
}

double scene::coincidence_tolerance(const vec3& p, double cos_d) {
  const double scale = std::max(1.0, p.cwiseAbs().maxCoeff());
  return 8.0 * double(FLT_EPSILON) * scale / std::max(std::abs(cos_d), 1e-3);
}

media_stack scene::media_at(const vec3& p) const {
  media_stack result;
  if (media_.empty()) return result;
  // Parity of boundary crossings along a ray in a direction unlikely to graze any edge.
  const vec3 dir = vec3(0.5773502691896257, 0.5773502691896258, 0.5773502691896259 + 1e-3).normalized();
  std::vector<int> crossings(media_.size(), 0);
  std::vector<double> first(media_.size(), -1.0);
  vec3 o = p;
  double travelled = 0.0;
  ray_hit h;
  for (int guard = 0; guard < 100000 && intersect(o, dir, h); ++guard) {
    travelled += h.t;
    const int s = surfaces_[h.surface].solid;
    if (s >= 0) {
      if (crossings[s]++ == 0) first[s] = travelled;
      // A touching solid's coincident face is skipped by the offset below: count it here.
      if (solids_may_touch_) {
        const double tol = coincidence_tolerance(h.p, dir.dot(h.ng));
        ray_hit h2;
        if (intersect_excluding(o, dir, h.geom, h.t - tol, h.t + tol, h2)) {
          const int s2 = surfaces_[h2.surface].solid;
          if (s2 >= 0 && s2 != s && crossings[s2]++ == 0) first[s2] = travelled;
        }
      }
    }
    o = offset_origin(h.p, h.ng, dir);
  }
  std::vector<int> inside;
  for (size_t m = 0; m < media_.size(); ++m)
    if (crossings[m] % 2 == 1) inside.push_back(int(m));
  // The solid whose boundary comes first along the ray is the innermost: it goes on top.
  std::sort(inside.begin(), inside.end(), [&](int a, int b) { return first[a] > first[b]; });
  for (int m : inside) result.push(m);
  return result;
}

}  // namespace lg
