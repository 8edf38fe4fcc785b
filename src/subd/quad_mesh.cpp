#include "subd/quad_mesh.h"

#include <CGAL/boost/graph/helpers.h>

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

// Corner halfedges of control face f in the soup's corner order: h[k] leaves corner k.
std::vector<HalfedgeIndex> corner_halfedges(const ControlMesh& c, std::size_t f) {
  const auto& s = c.soup;
  const std::size_t n = s.face_size(f), base = s.face_offsets[f];
  std::vector<HalfedgeIndex> h(n);
  for (std::size_t k = 0; k < n; ++k) {
    h[k] = halfedge_between(c.mesh, VertexIndex(s.face_vertices[base + k]),
                            VertexIndex(s.face_vertices[base + (k + 1) % n]));
  }
  return h;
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

QuadMesh copy_quads(const ControlMesh& control) {
  QuadMesh q;
  q.mesh = control.mesh;
  const std::size_t nf = control.soup.faces();
  q.first_halfedge.resize(nf);
  q.base_face.resize(nf);
  q.sub_face.assign(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    q.first_halfedge[f] = corner_halfedges(control, f)[0];
    q.base_face[f] = static_cast<std::uint32_t>(f);
  }
  return q;
}

}  // namespace

bool all_quads(const ControlMesh& control) {
  for (std::size_t f = 0; f < control.soup.faces(); ++f)
    if (control.soup.face_size(f) != 4) return false;
  return true;
}

QuadMesh make_quad_mesh(const ControlMesh& control, BoundaryMode mode) {
  if (all_quads(control)) return copy_quads(control);
  const SurfaceMesh& m = control.mesh;
  QuadMesh q;
  q.refined = true;
  std::vector<Vec3r> face_pts(m.num_faces());
  for (FaceIndex f : m.faces()) face_pts[f] = face_centroid(m, f);

  // Vertex order of the refined mesh: vertex points (same index as their vertex), edge points,
  // face points.
  const std::size_t nv = m.num_vertices(), ne = m.num_edges();
  for (VertexIndex v : m.vertices()) q.mesh.add_vertex(to_point(vertex_point(m, v, face_pts, mode)));
  for (auto e : m.edges()) {
    const HalfedgeIndex h = m.halfedge(e);
    const Vec3r mid = 0.5 * (at(m, m.source(h)) + at(m, m.target(h)));
    if (m.is_border(e)) {
      q.mesh.add_vertex(to_point(mid));
    } else {
      q.mesh.add_vertex(to_point(0.5 * mid + 0.25 * (face_pts[m.face(h)] + face_pts[m.face(m.opposite(h))])));
    }
  }
  for (FaceIndex f : m.faces()) q.mesh.add_vertex(to_point(face_pts[f]));

  for (std::size_t f = 0; f < control.soup.faces(); ++f) {
    const auto corners = corner_halfedges(control, f);
    const std::size_t n = corners.size();
    for (std::size_t k = 0; k < n; ++k) {
      const VertexIndex vp(static_cast<std::uint32_t>(m.source(corners[k]).idx()));
      const VertexIndex e_out(static_cast<std::uint32_t>(nv + m.edge(corners[k]).idx()));
      const VertexIndex fp(static_cast<std::uint32_t>(nv + ne + f));
      const VertexIndex e_in(static_cast<std::uint32_t>(nv + m.edge(corners[(k + n - 1) % n]).idx()));
      q.mesh.add_face(vp, e_out, fp, e_in);
      q.first_halfedge.push_back(halfedge_between(q.mesh, vp, e_out));
      q.base_face.push_back(static_cast<std::uint32_t>(f));
      q.sub_face.push_back(static_cast<std::uint32_t>(k));
    }
  }
  return q;
}

}  // namespace fdtess
