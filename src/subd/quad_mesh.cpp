#include "subd/quad_mesh.h"

#include <CGAL/boost/graph/helpers.h>

#include "mesh/manifold_builder.h"
#include "subd/catmark_rules.h"

namespace fdtess {
namespace {

Vec3r at(const SurfaceMesh& m, VertexIndex v) {
  const Point3& p = m.point(v);
  return {p.x(), p.y(), p.z()};
}

Point3 to_point(const Vec3r& v) { return {v.x, v.y, v.z}; }

HalfedgeIndex halfedge_between(const SurfaceMesh& m, VertexIndex a, VertexIndex b) {
  return CGAL::halfedge(a, b, m).first;
}

// The halfedge leaving control face f's corner 0 (edge k then leaves corner k): a face's own
// halfedge runs from its last corner to its first (manifold_builder.h).
HalfedgeIndex first_corner_halfedge(const ControlMesh& c, std::size_t f) {
  return c.mesh.next(c.mesh.halfedge(FaceIndex(static_cast<std::uint32_t>(f))));
}

Vec3r face_centroid(const SurfaceMesh& m, FaceIndex f) {
  Vec3r sum{};
  int n = 0;
  for (VertexIndex v : CGAL::vertices_around_face(m.halfedge(f), m)) {
    sum = sum + at(m, v);
    ++n;
  }
  return (1.0 / n) * sum;
}

struct CreaseTables {
  std::vector<float> edge;          // per edge
  std::vector<PointCrease> point;   // per vertex
  std::vector<std::uint8_t> sharp;  // per vertex, QuadMesh::sharp_vertex
  std::vector<std::uint8_t> smooth_interior;  // per vertex, QuadMesh::smooth_interior_vertex
  std::vector<std::uint8_t> regular_interior;  // per vertex, QuadMesh::regular_interior_vertex
};

// Sdc's sharpness values are non-negative and saturate at the infinite value.
float clamp_sharpness(float s) { return s > 0.0f ? std::min(s, kInfiniteSharpness) : 0.0f; }

// Completes tables whose edge and point.vertex values are set: boundary edges infinite,
// boundary corners sharpened under edge-and-corner, Chaikin's sums, the sharp_vertex and
// smooth_interior_vertex and regular_interior_vertex flags.
void finish_tables(const SurfaceMesh& m, BoundaryMode mode, CreaseTables& t) {
  t.sharp.assign(m.num_vertices(), 0);
  t.smooth_interior.assign(m.num_vertices(), 0);
  t.regular_interior.assign(m.num_vertices(), 0);
  for (auto e : m.edges())
    if (m.is_border(e)) t.edge[e.idx()] = kInfiniteSharpness;
  for (VertexIndex v : m.vertices()) {
    PointCrease& c = t.point[v.idx()];
    c.semi_sum = 0;
    c.semi_count = 0;
    if (m.is_isolated(v)) continue;
    int faces = 0;
    bool border = false, sharp_edge = false, any_sharpness = false;
    for (HalfedgeIndex h : CGAL::halfedges_around_target(m.halfedge(v), m)) {
      const float s = t.edge[m.edge(h).idx()];
      add_edge(c, s);
      any_sharpness = any_sharpness || s != 0.0f;
      if (m.is_border(m.edge(h))) border = true;
      else sharp_edge = sharp_edge || is_sharp(s);
      if (!m.is_border(h)) ++faces;
    }
    // A boundary corner under edge-and-corner is infinitely sharp whatever its tag says, and
    // the smooth rules already keep it in place.
    const bool corner = border && faces == 1 && mode == BoundaryMode::kEdgeAndCorner;
    if (corner) c.vertex = kInfiniteSharpness;
    t.sharp[v.idx()] = sharp_edge || (is_sharp(c.vertex) && !corner) ? 1 : 0;
    t.smooth_interior[v.idx()] = !border && !any_sharpness && c.vertex == 0.0f ? 1 : 0;
    t.regular_interior[v.idx()] = t.smooth_interior[v.idx()] && faces == 4 ? 1 : 0;
  }
}

// The control mesh's tables from the soup's tags (all smooth when creases are off).
CreaseTables control_tables(const ControlMesh& c, BoundaryMode mode, const CreaseSettings& creases) {
  const SurfaceMesh& m = c.mesh;
  CreaseTables t;
  t.edge.assign(m.num_edges(), 0.0f);
  t.point.assign(m.num_vertices(), PointCrease{});
  if (creases.enabled) {
    const std::size_t nv = m.num_vertices();
    for (const CreaseTag& tag : c.soup.creases) {
      if (tag.v0 >= nv || tag.v1 >= nv || tag.v0 == tag.v1) continue;
      const auto [h, found] = CGAL::halfedge(VertexIndex(tag.v0), VertexIndex(tag.v1), m);
      if (found) t.edge[m.edge(h).idx()] = clamp_sharpness(tag.sharpness);
    }
    for (const CornerTag& tag : c.soup.corners)
      if (tag.vertex < nv) t.point[tag.vertex].vertex = clamp_sharpness(tag.sharpness);
  }
  finish_tables(m, mode, t);
  return t;
}

void take_tables(QuadMesh& q, CreaseTables&& t) {
  q.edge_sharpness = std::move(t.edge);
  q.point_crease = std::move(t.point);
  q.sharp_vertex = std::move(t.sharp);
  q.smooth_interior_vertex = std::move(t.smooth_interior);
  q.regular_interior_vertex = std::move(t.regular_interior);
}

// The incident edges' far ends and sharpness and the incident faces' centres of v.
VertexStencil gather_stencil(const SurfaceMesh& m, VertexIndex v, const std::vector<Vec3r>& face_pts,
                             const CreaseTables& t, std::vector<Vec3r>& ends, std::vector<float>& sharpness,
                             std::vector<Vec3r>& centres) {
  ends.clear();
  sharpness.clear();
  centres.clear();
  for (HalfedgeIndex h : CGAL::halfedges_around_target(m.halfedge(v), m)) {
    ends.push_back(at(m, m.source(h)));
    sharpness.push_back(t.edge[m.edge(h).idx()]);
    if (!m.is_border(h)) centres.push_back(face_pts[m.face(h)]);
  }
  return {at(m, v), t.point[v.idx()], ends, sharpness, centres};
}

Vec3r vertex_point(const SurfaceMesh& m, VertexIndex v, const std::vector<Vec3r>& face_pts,
                   BoundaryMode mode) {
  const Vec3r p = at(m, v);
  if (m.is_isolated(v)) return p;
  int faces = 0, edges = 0;
  Vec3r neighbours{}, centres{};
  HalfedgeIndex border;
  for (HalfedgeIndex h : CGAL::halfedges_around_target(m.halfedge(v), m)) {
    ++edges;
    neighbours = neighbours + at(m, m.source(h));
    if (m.is_border(h)) {
      border = h;
    } else {
      ++faces;
      centres = centres + face_pts[m.face(h)];
    }
  }
  if (border != SurfaceMesh::null_halfedge()) {
    if (faces == 1 && mode == BoundaryMode::kEdgeAndCorner) return p;
    const Vec3r prev = at(m, m.source(border)), next = at(m, m.target(m.next(border)));
    return 0.125 * (prev + next) + 0.75 * p;
  }
  const double n = edges;
  return ((n - 2.0) / n) * p + (1.0 / (n * n)) * (neighbours + centres);
}

// The control mesh's own faces: its connectivity copied, or moved out of `taken` (the same
// mesh as control's).
QuadMesh copy_quads(const ControlMesh& control, CreaseTables&& tables, SurfaceMesh* taken) {
  QuadMesh q;
  take_tables(q, std::move(tables));
  const std::size_t nf = control.soup.faces();
  q.first_halfedge.resize(nf);
  q.base_face.resize(nf);
  q.sub_face.assign(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    q.first_halfedge[f] = first_corner_halfedge(control, f);
    q.base_face[f] = static_cast<std::uint32_t>(f);
  }
  if (taken) q.mesh = std::move(*taken);
  else q.mesh = control.mesh;
  return q;
}

}  // namespace

bool all_quads(const ControlMesh& control) {
  for (std::size_t f = 0; f < control.soup.faces(); ++f)
    if (control.soup.face_size(f) != 4) return false;
  return true;
}

namespace {

// The refined mesh's points, in its vertex order: vertex points (same index as their vertex),
// edge points, face points. Points at sharpness take the crease rules; the rest keep the
// smooth rules' own arithmetic.
void add_refined_points(const SurfaceMesh& m, const std::vector<Vec3r>& face_pts, BoundaryMode mode,
                        const CreaseTables& t, CreaseMethod method, SurfaceMesh& out) {
  std::vector<Vec3r> ends, centres;
  std::vector<float> sharpness;
  for (VertexIndex v : m.vertices()) {
    const bool sharp = !m.is_isolated(v) && t.sharp[v.idx()];
    const Vec3r p = sharp ? catmark_vertex_point(gather_stencil(m, v, face_pts, t, ends, sharpness, centres), method).position
                          : vertex_point(m, v, face_pts, mode);
    out.add_vertex(to_point(p));
  }
  for (auto e : m.edges()) {
    const HalfedgeIndex h = m.halfedge(e);
    const Vec3r a = at(m, m.source(h)), b = at(m, m.target(h));
    const Vec3r mid = 0.5 * (a + b);
    const float s = t.edge[e.idx()];
    if (m.is_border(e)) {
      out.add_vertex(to_point(mid));
    } else if (is_sharp(s)) {
      const EdgeStencil stencil{a, b, t.point[m.source(h).idx()], t.point[m.target(h).idx()], s,
                                face_pts[m.face(h)], face_pts[m.face(m.opposite(h))]};
      float half_a = 0, half_b = 0;
      out.add_vertex(to_point(catmark_edge_point(stencil, method, half_a, half_b).position));
    } else {
      out.add_vertex(to_point(0.5 * mid + 0.25 * (face_pts[m.face(h)] + face_pts[m.face(m.opposite(h))])));
    }
  }
  for (FaceIndex f : m.faces()) out.add_vertex(to_point(face_pts[f]));
}

// The refined mesh's faces: face f's corner k becomes the quad (corner, edge point of the edge
// leaving it, face point, edge point of the edge entering it), in the control mesh's face and
// corner order.
void add_refined_faces(const ControlMesh& control, QuadMesh& q) {
  const SurfaceMesh& m = control.mesh;
  const auto nv = static_cast<std::uint32_t>(m.num_vertices()), ne = static_cast<std::uint32_t>(m.num_edges());
  const std::size_t children = control.soup.face_vertices.size();
  std::vector<std::uint32_t> offsets(children + 1), corners;
  corners.reserve(4 * children);
  q.base_face.reserve(children);
  q.sub_face.reserve(children);
  for (std::size_t f = 0; f < control.soup.faces(); ++f) {
    const std::size_t n = control.soup.face_size(f);
    HalfedgeIndex leaving = first_corner_halfedge(control, f);
    for (std::size_t k = 0; k < n; ++k, leaving = m.next(leaving)) {
      corners.push_back(m.source(leaving).idx());
      corners.push_back(nv + m.edge(leaving).idx());
      corners.push_back(nv + ne + static_cast<std::uint32_t>(f));
      corners.push_back(nv + m.edge(m.prev(leaving)).idx());
      q.base_face.push_back(static_cast<std::uint32_t>(f));
      q.sub_face.push_back(static_cast<std::uint32_t>(k));
    }
  }
  for (std::size_t c = 0; c <= children; ++c) offsets[c] = static_cast<std::uint32_t>(4 * c);
  add_manifold_faces(q.mesh, {offsets, corners});
  // A face's halfedge runs from its last corner to its first (manifold_builder.h), so the next
  // one leaves the corner vertex.
  q.first_halfedge.reserve(children);
  for (FaceIndex c : q.mesh.faces()) q.first_halfedge.push_back(q.mesh.next(q.mesh.halfedge(c)));
}

// The refined mesh's tables: each half of a parent edge takes the sharpness decayed at its
// end vertex, edges inside a parent face are smooth, vertex children decay their sharpness.
CreaseTables refined_tables(const SurfaceMesh& m, const QuadMesh& q, const CreaseTables& parent,
                            BoundaryMode mode, CreaseMethod method) {
  CreaseTables t;
  t.edge.assign(q.mesh.num_edges(), 0.0f);
  t.point.assign(q.mesh.num_vertices(), PointCrease{});
  for (VertexIndex v : m.vertices()) t.point[v.idx()].vertex = decay(parent.point[v.idx()].vertex);
  const std::size_t nv = m.num_vertices();
  for (VertexIndex v : m.vertices()) {
    if (m.is_isolated(v)) continue;
    for (HalfedgeIndex h : CGAL::halfedges_around_source(v, m)) {
      const VertexIndex mid(static_cast<std::uint32_t>(nv + m.edge(h).idx()));
      const HalfedgeIndex child = halfedge_between(q.mesh, v, mid);
      if (child == SurfaceMesh::null_halfedge()) continue;
      t.edge[q.mesh.edge(child).idx()] = child_edge_sharpness(parent.edge[m.edge(h).idx()], parent.point[v.idx()], method);
    }
  }
  finish_tables(q.mesh, mode, t);
  return t;
}

// Marks the faces whose control face is a hole.
void mark_holes(const PolygonSoup& soup, QuadMesh& q) {
  if (soup.holes.empty()) return;
  std::vector<std::uint8_t> control_hole(soup.faces(), 0);
  for (std::uint32_t f : soup.holes)
    if (f < control_hole.size()) control_hole[f] = 1;
  q.hole.resize(q.base_face.size());
  for (std::size_t f = 0; f < q.hole.size(); ++f) q.hole[f] = control_hole[q.base_face[f]];
}


// `taken`: control's own mesh, to be moved rather than copied, or null.
QuadMesh make_quad_mesh_of_faces(const ControlMesh& control, BoundaryMode mode, const CreaseSettings& creases,
                                 SurfaceMesh* taken) {
  CreaseTables tables = control_tables(control, mode, creases);
  if (all_quads(control)) return copy_quads(control, std::move(tables), taken);
  const SurfaceMesh& m = control.mesh;
  QuadMesh q;
  q.refined = true;
  std::vector<Vec3r> face_pts(m.num_faces());
  for (FaceIndex f : m.faces()) face_pts[f] = face_centroid(m, f);
  add_refined_points(m, face_pts, mode, tables, creases.method, q.mesh);

  add_refined_faces(control, q);
  take_tables(q, refined_tables(m, q, tables, mode, creases.method));
  return q;
}

}  // namespace

QuadMesh make_quad_mesh(const ControlMesh& control, BoundaryMode mode, const CreaseSettings& creases) {
  QuadMesh q = make_quad_mesh_of_faces(control, mode, creases, nullptr);
  mark_holes(control.soup, q);
  return q;
}

QuadMesh take_quad_mesh(ControlMesh& control, BoundaryMode mode, const CreaseSettings& creases) {
  QuadMesh q = make_quad_mesh_of_faces(control, mode, creases, &control.mesh);
  mark_holes(control.soup, q);
  return q;
}

}  // namespace fdtess
