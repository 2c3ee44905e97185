// The one translation unit of the generators that includes CGAL (about a minute to compile).
// Self-intersection tests run on TBB threads (CGAL_LINKED_WITH_TBB): on a 5.7 million triangle
// prism pipe they are most of the build, with many exact (coplanar) predicates.
// Roles survive the boolean through a corefinement visitor writing a face property map
// (CGAL example corefinement_mesh_union_with_attributes.cpp).
#include "lightguide/mesh_cgal.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <map>
#include <memory>

namespace lg {
namespace {

namespace pmp = CGAL::Polygon_mesh_processing;
using kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using surface_mesh = CGAL::Surface_mesh<kernel::Point_3>;
using face_index = surface_mesh::Face_index;
using role_map = surface_mesh::Property_map<face_index, int>;
using cdt_vertex = CGAL::Triangulation_vertex_base_with_info_2<uint32_t, kernel>;
using cdt_face = CGAL::Constrained_triangulation_face_base_2<kernel>;
using cdt = CGAL::Constrained_Delaunay_triangulation_2<
    kernel, CGAL::Triangulation_data_structure_2<cdt_vertex, cdt_face>, CGAL::Exact_predicates_tag>;

// Builds a halfedge mesh; false when a face cannot be added (non-manifold or flipped).
bool to_surface_mesh(const triangle_mesh& m, surface_mesh& out, role_map* roles,
                     const std::vector<int>& role_ids) {
  std::vector<surface_mesh::Vertex_index> v;
  v.reserve(m.positions.size());
  for (const vec3& p : m.positions)
    v.push_back(out.add_vertex(kernel::Point_3(p.x(), p.y(), p.z())));
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    const face_index fi = out.add_face(v[t[0]], v[t[1]], v[t[2]]);
    if (fi == surface_mesh::null_face()) return false;
    if (roles) (*roles)[fi] = role_ids[m.face_role[f]];
  }
  return true;
}

// Copies face roles into split and copied faces. CGAL copies visitors: state lives in a
// shared block so every copy writes the same maps.
struct role_visitor : public pmp::Corefinement::Default_visitor<surface_mesh> {
  struct state {
    std::map<const surface_mesh*, role_map> maps;
    int current = -1;
  };
  std::shared_ptr<state> s = std::make_shared<state>();

  void before_subface_creations(face_index f_old, surface_mesh& tm) {
    s->current = s->maps.at(&tm)[f_old];
  }
  void after_subface_created(face_index f_new, surface_mesh& tm) {
    s->maps.at(&tm)[f_new] = s->current;
  }
  void after_face_copy(face_index f_src, const surface_mesh& src, face_index f_tgt,
                       surface_mesh& tgt) {
    s->maps.at(&tgt)[f_tgt] = s->maps.at(&src)[f_src];
  }
};

std::string describe(const char* which, const surface_mesh& m) {
  if (!CGAL::is_closed(m)) return std::string(which) + " is not closed";
  if (pmp::does_self_intersect<CGAL::Parallel_if_available_tag>(m))
    return std::string(which) + " intersects itself";
  if (!pmp::does_bound_a_volume(m)) return std::string(which) + " does not bound a volume";
  return "";
}

}  // namespace

std::optional<std::string> check_solid_mesh(const triangle_mesh& m) {
  for (size_t i = 0; i < m.positions.size(); ++i)
    if (!m.positions[i].allFinite()) return "vertex " + std::to_string(i) + ": not finite";
  // Indices, zero-area faces, open and non-manifold edges, orientation (core, cheap).
  if (auto err = check_closed(m)) return err;
  // Vertices: a closed edge-manifold mesh may still pinch at a vertex (two fans of faces
  // meeting there), which the halfedge structure cannot hold. Walk the fan of each vertex's
  // first face across its edges; fewer faces than meet at the vertex means a second fan.
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> face_of_edge;  // directed edge -> face
  std::vector<uint32_t> incident(m.positions.size(), 0), first(m.positions.size(), 0);
  for (uint32_t f = 0; f < m.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.triangles[f][k];
      face_of_edge[{v, m.triangles[f][(k + 1) % 3]}] = f;
      if (incident[v]++ == 0) first[v] = f;
    }
  for (uint32_t v = 0; v < m.positions.size(); ++v) {
    if (incident[v] == 0) continue;
    uint32_t f = first[v], fan = 0;
    do {
      const auto& t = m.triangles[f];
      const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
      f = face_of_edge.at({t[(k + 1) % 3], v});  // exists: check_closed found every reverse
      ++fan;
    } while (f != first[v] && fan <= incident[v]);
    if (fan != incident[v])
      return "face " + std::to_string(first[v]) + ": non-manifold vertex " + std::to_string(v) +
             " (" + std::to_string(incident[v]) + " faces meet there, " + std::to_string(fan) +
             " of them around this face; the surface touches itself)";
  }
  surface_mesh sm;
  std::vector<surface_mesh::Vertex_index> v;
  v.reserve(m.positions.size());
  for (const vec3& p : m.positions)
    v.push_back(sm.add_vertex(kernel::Point_3(p.x(), p.y(), p.z())));
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    if (sm.add_face(v[t[0]], v[t[1]], v[t[2]]) == surface_mesh::null_face())
      return "face " + std::to_string(f) + ": CGAL cannot add it to a halfedge mesh";
  }
  // Faces were added in order, so CGAL's face index is the triangle index.
  std::vector<std::pair<face_index, face_index>> pairs;
  pmp::self_intersections(sm, std::back_inserter(pairs));
  if (!pairs.empty()) {
    auto first = pairs.front();
    for (auto [a, b] : pairs) {
      if (a > b) std::swap(a, b);
      if (first.first > first.second) std::swap(first.first, first.second);
      if (std::make_pair(a, b) < first) first = {a, b};
    }
    return "face " + std::to_string(first.first.idx()) + ": self-intersects face " +
           std::to_string(first.second.idx());
  }
  return std::nullopt;
}

cgal_mesh_report cgal_inspect(const triangle_mesh& m) {
  cgal_mesh_report r;
  surface_mesh sm;
  if (!to_surface_mesh(m, sm, nullptr, {})) {
    r.manifold = false;
    return r;
  }
  r.closed = CGAL::is_closed(sm);
  r.self_intersects = pmp::does_self_intersect<CGAL::Parallel_if_available_tag>(sm);
  r.area = pmp::area(sm);
  if (r.closed) r.volume = pmp::volume(sm);
  return r;
}

triangle_mesh mesh_difference(const triangle_mesh& a, const triangle_mesh& b) {
  // Result roles: a's, then b's that are new (merged by name).
  triangle_mesh result;
  result.roles.clear();
  std::vector<int> a_ids, b_ids;
  for (const auto& r : a.roles) a_ids.push_back(result.role_index(r));
  for (const auto& r : b.roles) b_ids.push_back(result.role_index(r));

  surface_mesh ma, mb;
  auto [ra, ra_new] = ma.add_property_map<face_index, int>("f:lg_role", -1);
  auto [rb, rb_new] = mb.add_property_map<face_index, int>("f:lg_role", -1);
  if (!ra_new || !rb_new) throw mesh_boolean_error("boolean: the role property map exists already");
  if (!to_surface_mesh(a, ma, &ra, a_ids))
    throw mesh_boolean_error("boolean: the solid is not a manifold mesh");
  if (!to_surface_mesh(b, mb, &rb, b_ids))
    throw mesh_boolean_error("boolean: the cutting tool is not a manifold mesh");
  for (const std::string& problem : {describe("the solid", ma), describe("the cutting tool", mb)})
    if (!problem.empty()) throw mesh_boolean_error("boolean: " + problem);

  role_visitor visitor;
  visitor.s->maps.emplace(&ma, ra);
  visitor.s->maps.emplace(&mb, rb);
  bool ok = false;
  try {
    ok = pmp::corefine_and_compute_difference(
        ma, mb, ma, CGAL::parameters::visitor(visitor).throw_on_self_intersection(true));
  } catch (const pmp::Corefinement::Self_intersection_exception&) {
    throw mesh_boolean_error("boolean: corefinement found self-intersections");
  }
  if (!ok)
    throw mesh_boolean_error(
        "boolean: CGAL could not compute the difference (non-manifold result)");
  if (!CGAL::is_closed(ma)) throw mesh_boolean_error("boolean: the result is not closed");
  if (pmp::does_self_intersect<CGAL::Parallel_if_available_tag>(ma))
    throw mesh_boolean_error("boolean: the result intersects itself (rounding of new vertices)");

  ma.collect_garbage();  // compacts indices and the property maps with them
  const auto [roles, found] = ma.property_map<face_index, int>("f:lg_role");
  if (!found) throw mesh_boolean_error("boolean: the role property map was lost");
  result.positions.reserve(ma.number_of_vertices());
  for (auto v : ma.vertices()) {
    const auto& p = ma.point(v);
    result.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (face_index f : ma.faces()) {
    std::array<uint32_t, 3> t;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(ma.halfedge(f), ma)) {
      if (k == 3) throw mesh_boolean_error("boolean: the result has a non-triangular face");
      t[k++] = uint32_t(v.idx());
    }
    if (k != 3) throw mesh_boolean_error("boolean: the result has a degenerate face");
    const int role = roles[f];
    if (role < 0) throw mesh_boolean_error("boolean: a face of the result lost its surface role");
    result.add_triangle(t[0], t[1], t[2], uint16_t(role));
  }
  return result;
}

std::vector<std::array<uint32_t, 3>> triangulate_with_holes(
    const std::vector<Eigen::Vector2d>& outer,
    const std::vector<std::vector<Eigen::Vector2d>>& holes) {
  cdt t;
  std::vector<int> loop_of;  // per point: -1 outer, else its hole
  const auto add_loop = [&](const std::vector<Eigen::Vector2d>& pts, int loop) {
    std::vector<cdt::Vertex_handle> v;
    for (const auto& p : pts) {
      v.push_back(t.insert(kernel::Point_2(p.x(), p.y())));
      v.back()->info() = uint32_t(loop_of.size());
      loop_of.push_back(loop);
    }
    for (size_t i = 0; i < v.size(); ++i) t.insert_constraint(v[i], v[(i + 1) % v.size()]);
  };
  add_loop(outer, -1);
  for (size_t h = 0; h < holes.size(); ++h) add_loop(holes[h], int(h));
  if (t.number_of_vertices() != loop_of.size())
    throw mesh_boolean_error("triangulation: two points of the face coincide");
  // Convex holes: a face is inside a hole exactly when all its corners lie on that hole.
  std::vector<std::array<uint32_t, 3>> tris;
  for (auto f = t.finite_faces_begin(); f != t.finite_faces_end(); ++f) {
    const uint32_t a = f->vertex(0)->info(), b = f->vertex(1)->info(), c = f->vertex(2)->info();
    if (loop_of[a] >= 0 && loop_of[a] == loop_of[b] && loop_of[a] == loop_of[c]) continue;
    tris.push_back({a, b, c});
  }
  return tris;
}

}  // namespace lg
