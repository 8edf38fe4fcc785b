#include "tess/gather.h"

#include <algorithm>

namespace fdtess {

int NeighbourhoodGatherer::local_index(VertexIndex v, LocalMesh& out) {
  // Linear search: a neighbourhood has 16 points when regular, O(valence) otherwise.
  for (const auto& [mv, li] : local_)
    if (mv == v.idx()) return li;
  const Point3& p = quads_.mesh.point(v);
  const int li = out.add_point({p.x(), p.y(), p.z()});
  local_.emplace_back(static_cast<std::uint32_t>(v.idx()), li);
  return li;
}

void NeighbourhoodGatherer::add_face(HalfedgeIndex start, LocalMesh& out) {
  const SurfaceMesh& m = quads_.mesh;
  std::array<int, 4> corners{};
  std::array<bool, 4> border{};
  HalfedgeIndex h = start;
  for (int k = 0; k < 4; ++k) {
    corners[k] = local_index(m.source(h), out);
    border[k] = m.is_border(m.opposite(h));
    h = m.next(h);
  }
  out.add_quad(corners, border);
}

int NeighbourhoodGatherer::gather(FaceIndex face, LocalMesh& out) {
  const SurfaceMesh& m = quads_.mesh;
  out.clear();
  local_.clear();
  faces_.clear();
  faces_.push_back(face);
  add_face(quads_.first_halfedge[face], out);
  for (VertexIndex corner : CGAL::vertices_around_face(m.halfedge(face), m)) {
    for (HalfedgeIndex h : CGAL::halfedges_around_target(m.halfedge(corner), m)) {
      if (m.is_border(h)) continue;
      const FaceIndex f = m.face(h);
      if (std::find(faces_.begin(), faces_.end(), f) != faces_.end()) continue;
      faces_.push_back(f);
      add_face(m.halfedge(f), out);
    }
  }
  out.link();
  return 0;
}

}  // namespace fdtess
