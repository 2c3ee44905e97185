// The scene on Embree: objects (tagged triangle meshes), materials, media, detectors and
// sources. Every triangle maps to a surface record (object, role, material, detector), which
// is all the tracer needs at a hit.
#pragma once

#include <embree3/rtcore.h>

#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/coincident_mask.h"
#include "core/detector.h"
#include "core/face_attachments.h"
#include "core/far_field.h"
#include "core/entrance_port.h"
#include "core/material.h"
#include "core/mesh.h"
#include "core/source.h"
#include "core/surface_regions.h"

namespace lg {

struct scene_object {
  std::string id;
  triangle_mesh mesh;
  std::vector<int> role_material;  // material index per mesh role
  int medium = -1;                 // material index of the medium inside (closed solids), or -1
};

// What the tracer looks up per triangle.
struct surface {
  int material = -1;  // surface interaction (for detectors: -1)
  int object = -1;    // owning object, or -1 for detectors
  int solid = -1;     // medium index if this face bounds a solid (then normals point outward)
  int detector = -1;  // irradiance detector index, or -1
  std::string name;   // "object/role" or "detector id", for messages and the ledger
  int emitter = -1;   // source index if this surface emits (seen by eye paths), or -1
  bool emit_front = true;  // emits on the side its winding normal points to
};

struct medium {
  int material;  // the dielectric that fills it
  double ior;
  double absorption_per_mm;
  std::string name;  // owning object id
};

struct ray_hit {
  double t;
  vec3 p;        // hit point reconstructed on the triangle (double precision)
  vec3 ng;       // unit geometric normal as the mesh is wound (outward for solids)
  int surface;
  unsigned geom;  // Embree geometry id
  unsigned prim;  // triangle within it
  int attach = -1;  // the triangle's attachment list (core/face_attachments.h), or -1
};

// A detector that cannot be traced as placed (it overlaps another, or crosses faces it does
// not lie on): the spec reader names its entry.
struct detector_placement_error : std::invalid_argument {
  detector_placement_error(int d, const std::string& what) : std::invalid_argument(what), detector(d) {}
  int detector;
};

inline constexpr int max_media_depth = 8;

// Media a photon is inside, innermost last. Fixed size: no allocation in the hot loop.
struct media_stack {
  int ids[max_media_depth];
  int size = 0;
  int top() const { return size ? ids[size - 1] : -1; }
  bool contains(int m) const {
    for (int i = 0; i < size; ++i)
      if (ids[i] == m) return true;
    return false;
  }
  void push(int m) {
    if (size < max_media_depth && !contains(m)) ids[size++] = m;
  }
  void remove(int m) {
    int j = 0;
    for (int i = 0; i < size; ++i)
      if (ids[i] != m) ids[j++] = ids[i];
    size = j;
  }
};

// Where a detector lies on faces, with its frame: what the Embree filter on the detector's
// own triangles needs to reject their hits there (core/face_attachments.cpp).
struct detector_mask_filter {
  detector_locator locator;
  coincident_mask mask;
  double tolerance = 0.0;  // how close to a face it must lie to count as on it (mm)
};

class scene {
 public:
  scene();
  ~scene();
  scene(const scene&) = delete;
  scene& operator=(const scene&) = delete;

  int add_material(std::string name, std::unique_ptr<material> m);
  int find_material(const std::string& name) const;  // -1 if absent
  // Objects whose medium is set must be closed; the scene orients them outward. Throws
  // std::invalid_argument naming the object and face when the mesh is unusable.
  int add_object(scene_object o);
  int add_detector(irradiance_detector d);
  // Far fields bin the photons that escape (not those returned through an entrance port).
  void add_far_field(far_field_detector f) { far_fields_.push_back(std::move(f)); }
  // Photons leaving the scene out through a port are booked as returned, not escaped.
  void add_entrance(entrance_port p) { entrances_.push_back(std::move(p)); }
  void add_source(std::unique_ptr<source> s);
  // Lambertian emission of flux_lm from an object's faces (role -1: all roles), on the side
  // the faces' normals point to (front) or the other. Returns the source index.
  int add_surface_emitter(int object, int role, bool front, double flux_lm);
  int add_camera(luminance_camera c);
  // Builds the Embree BVH and resolves which media each source starts in; finds the detectors
  // lying on faces and attaches them and the receivers to the faces (core/face_attachments.h).
  // Throws detector_placement_error for a detector it cannot place.
  void commit();

  // The hit record of point p on triangle prim of geometry geom (projected onto its plane).
  ray_hit face_hit(unsigned geom, unsigned prim, const vec3& p) const;
  // Nearest hit along o + t d, t in (0, tfar). Returns false on a miss.
  bool intersect(const vec3& o, const vec3& d, ray_hit& hit,
                 double tfar = std::numeric_limits<double>::infinity()) const;
  // Nearest hit with t in [tnear, tfar] on any geometry but `exclude` (finds coincident faces).
  bool intersect_excluding(const vec3& o, const vec3& d, unsigned exclude, double tnear,
                           double tfar, ray_hit& hit) const;
  // True when two solids' bounding boxes touch or overlap, so faces may coincide.
  bool solids_may_touch() const { return solids_may_touch_; }
  // Area sources that are not geometry: f(source, t) for every one whose emitting side the ray
  // (o, d) meets before t_max. Photons pass through them, so eye paths add their luminance and
  // go on (stopping there would hide from the eye the light photons bring through them).
  template <class F>
  void for_each_area_source(const vec3& o, const vec3& d, double t_max, F&& f) const {
    for (size_t i = 0; i < sources_.size(); ++i) {
      double t;
      if (sources_[i]->intersect_emitter(o, d, t_max, t)) f(int(i), t);
    }
  }
  // Origin for a new ray leaving point p on the side of normal n that `side` points to.
  static vec3 offset_origin(const vec3& p, const vec3& ng, const vec3& side);
  static double offset_distance(const vec3& p);  // how far offset_origin moves off the surface
  // How far apart along a ray (cos_d = ray.normal) two faces may be and still be one interface.
  static double coincidence_tolerance(const vec3& p, double cos_d);

  const std::vector<std::unique_ptr<material>>& materials() const { return materials_; }
  const std::vector<std::string>& material_names() const { return material_names_; }
  const std::vector<scene_object>& objects() const { return objects_; }
  const std::vector<surface>& surfaces() const { return surfaces_; }
  const std::vector<medium>& media() const { return media_; }
  const std::vector<irradiance_detector>& detectors() const { return detectors_; }
  const std::vector<far_field_detector>& far_fields() const { return far_fields_; }
  const std::vector<entrance_port>& entrances() const { return entrances_; }
  const std::vector<std::unique_ptr<source>>& sources() const { return sources_; }
  const std::vector<luminance_camera>& cameras() const { return cameras_; }
  // Attachments of the faces to detectors and receivers (core/face_attachments.h).
  const attachment_list& attachment_list_at(int list) const { return attachment_lists_[size_t(list)]; }
  const face_attachment* attachments(int list) const {
    return attachments_.data() + attachment_lists_[size_t(list)].first;
  }
  // Where detector d lies on object faces (empty for most), and its surface record.
  const coincident_mask& detector_mask(size_t d) const { return masks_[d]->mask; }
  unsigned object_geometry(size_t object) const { return object_geom_[object]; }
  const detector_locator& detector_frame(size_t d) const { return masks_[d]->locator; }
  int detector_surface(size_t d) const { return detector_surface_[d]; }
  // How close to a face detector d must lie to count as on it (mm): 64 float ulps of its
  // largest coordinate, four times the offset of new rays off a surface (offset_distance),
  // which would skip a detector closer than that (2.3 um at 300 mm); far below any
  // engineering distance.
  double face_tolerance(size_t d) const { return masks_[d]->tolerance; }
  // Axis-aligned bounds of all geometry (mm) and the total area of object surfaces (mm^2).
  Eigen::AlignedBox3d bounds() const { return bounds_; }
  double object_area_mm2() const { return object_area_; }
  const media_stack& source_media(size_t i) const { return source_media_[i]; }
  size_t triangle_count() const;
  double total_flux_lm() const;
  RTCScene embree_scene() const { return rtc_scene_; }
  // Media enclosing point p (ray-cast parity per solid), innermost last.
  media_stack media_at(const vec3& p) const;
  // The smooth patches of the surfaces and their boundaries (built on first use: only
  // density estimation needs them).
  const surface_regions& regions() const;

 private:
  // What a hit needs of its triangle beyond Embree's own hit record, in 40 bytes:
  // fetching the vertices instead costs dependent cache misses per hit on large meshes.
  struct triangle_info {
    double d;        // plane offset n.v0, with exactly the n below, so projections are consistent
    float n[3];      // unit winding normal
    float h[3];      // altitude onto the edge opposite vertex k (mm)
    int32_t surface;
    int32_t attach;  // attachment list, or -1
  };
  static_assert(sizeof(triangle_info) == 40, "one triangle's record stays within 40 bytes");
  struct geometry_record {
    std::vector<triangle_info> info;  // per triangle
    int32_t uniform_surface = -1;     // the surface of every face, or -1 if they differ
    bool has_attachments = false;     // some face carries detectors or receivers
    // Faces with an edge where the surface turns sharply (> 10 degrees): only there can a hit
    // just outside the triangle put the offset origin behind the neighbouring face. A bitset,
    // small enough to stay in cache.
    std::vector<uint64_t> sharp;
    bool is_sharp(unsigned prim) const { return (sharp[prim >> 6] >> (prim & 63)) & 1u; }
    double min_altitude = std::numeric_limits<double>::infinity();  // over all triangles
    std::vector<vec3f> vertices;  // Embree's vertex buffer (shared), plus one padding vertex
    std::vector<std::array<uint32_t, 3>> triangles;  // Embree's index buffer (shared)
  };
  unsigned attach(const triangle_mesh& mesh, std::vector<int32_t> face_surface);
  void attach_faces();  // core/face_attachments.cpp
  bool trace(RTCRayHit& rh, RTCIntersectContext& ctx, ray_hit& hit) const;
  static void mark_sharp_faces(geometry_record& rec);

  RTCDevice device_ = nullptr;
  RTCScene rtc_scene_ = nullptr;
  bool committed_ = false;
  bool solids_may_touch_ = false;
  std::vector<std::unique_ptr<material>> materials_;
  std::vector<std::string> material_names_;
  std::vector<scene_object> objects_;
  std::vector<surface> surfaces_;
  std::vector<medium> media_;
  std::vector<irradiance_detector> detectors_;
  std::vector<far_field_detector> far_fields_;
  std::vector<entrance_port> entrances_;
  std::vector<std::unique_ptr<source>> sources_;
  std::vector<media_stack> source_media_;
  std::vector<luminance_camera> cameras_;
  Eigen::AlignedBox3d bounds_;
  double object_area_ = 0.0;
  std::vector<geometry_record> geometries_;  // indexed by Embree geomID
  std::vector<unsigned> object_geom_;         // Embree geometry of each object
  std::vector<int> detector_geom_;            // of each detector (-1: a receiver)
  std::vector<int> detector_surface_;         // surface record of each detector
  std::vector<face_attachment> attachments_;
  std::vector<attachment_list> attachment_lists_;
  std::vector<std::unique_ptr<detector_mask_filter>> masks_;  // per detector

  mutable std::once_flag regions_once_;
  mutable surface_regions regions_;
};

}  // namespace lg
