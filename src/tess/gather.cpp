#include "tess/gather.h"

#include <algorithm>

namespace fdtess {

int NeighbourhoodGatherer::local_index(VertexIndex v, LocalMesh& out) {
  // Linear search: a neighbourhood has 16 points when regular, O(valence) otherwise.
  for (const auto& [mv, li] : local_)
    if (mv == v.idx()) return li;
  const Point3& p = quads_.mesh.point(v);
  const int li = out.add_point({p.x(), p.y(), p.z()}, quads_.point_crease[v.idx()]);
  local_.emplace_back(static_cast<std::uint32_t>(v.idx()), li);
  return li;
}

void NeighbourhoodGatherer::add_face(HalfedgeIndex start, LocalMesh& out) {
  const SurfaceMesh& m = quads_.mesh;
  std::array<int, 4> corners{};
  std::array<bool, 4> border{};
  std::array<float, 4> sharpness{};
  HalfedgeIndex h = start;
  for (int k = 0; k < 4; ++k) {
    corners[k] = local_index(m.source(h), out);
    border[k] = m.is_border(m.opposite(h));
    sharpness[k] = quads_.edge_sharpness[m.edge(h).idx()];
    h = m.next(h);
  }
  out.add_quad(corners, border, sharpness);
}

bool NeighbourhoodGatherer::gather_interior_regular(FaceIndex face, ControlGrid& grid) const {
  const SurfaceMesh& m = quads_.mesh;
  // Grid slot of corner k and the slot steps of its ring: neighbour i of corner k lies at
  // corner + rot^i(edge k direction), diagonal i at corner + rot^i + rot^(i+1) (regular_patch.h).
  static constexpr int kCorner[4][2] = {{1, 1}, {2, 1}, {2, 2}, {1, 2}};
  static constexpr int kDir[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  std::array<std::uint32_t, 16> slot;
  slot.fill(UINT32_MAX);
  auto place = [&](int a, int b, VertexIndex v) {
    std::uint32_t& s = slot[4 * b + a];
    if (s != UINT32_MAX && s != v.idx()) return false;
    s = static_cast<std::uint32_t>(v.idx());
    return true;
  };
  // The corners' flags first. Creases leave the B-spline rules; an interior corner has a face
  // on both sides of every edge at it, so the rings below need no test for the boundary, and 4
  // faces, so each ring closes after 4.
  if (!has_regular_interior_corners(quads_, face)) return false;
  HalfedgeIndex out_edge = quads_.first_halfedge[face];
  for (int k = 0; k < 4; ++k, out_edge = m.next(out_edge)) {
    HalfedgeIndex o = out_edge;
    for (int i = 0; i < 4; ++i) {
      const int d = (k + i) & 3, d1 = (k + i + 1) & 3;
      const HalfedgeIndex nx = m.next(o);  // every face of a QuadMesh is a quad: o, nx, and two more
      if (!place(kCorner[k][0] + kDir[d][0], kCorner[k][1] + kDir[d][1], m.target(o))) return false;
      if (!place(kCorner[k][0] + kDir[d][0] + kDir[d1][0], kCorner[k][1] + kDir[d][1] + kDir[d1][1], m.target(nx)))
        return false;
      o = m.opposite(m.prev(o));
    }
  }
  for (int s = 0; s < 16; ++s) {
    if (slot[s] == UINT32_MAX) return false;
    const Point3& p = m.point(VertexIndex(slot[s]));
    grid[s] = {p.x(), p.y(), p.z()};
  }
  return true;
}

bool NeighbourhoodGatherer::walk_corner_rings(FaceIndex face, CornerRings& rings) const {
  const SurfaceMesh& m = quads_.mesh;
  const std::vector<std::uint8_t>& smooth = quads_.smooth_interior_vertex;
  std::uint32_t* out = rings.vertices.data();
  const HalfedgeIndex first = quads_.first_halfedge[face];
  HalfedgeIndex leaving = first;
  // The corners first: around an interior one every halfedge has a face, which the walk needs.
  for (int k = 0; k < 4; ++k, leaving = m.next(leaving)) {
    const std::uint32_t v = m.source(leaving).idx();
    if (!smooth[v]) return false;
    *out++ = v;
  }
  for (int k = 0; k < 4; ++k, leaving = m.next(leaving)) {
    HalfedgeIndex o = leaving;
    int faces = 0;
    do {
      if (++faces > CornerRings::kMaxValence) return false;
      // Every face of the quad mesh is a quad: o, its next, and the one before o.
      const HalfedgeIndex nx = m.next(o);
      const std::uint32_t edge = m.target(o).idx(), diagonal = m.target(nx).idx();
      if (!smooth[edge] || !smooth[diagonal]) return false;
      *out++ = edge;
      *out++ = diagonal;
      o = m.opposite(m.prev(o));
    } while (o != leaving);
    rings.valence[k] = faces;
  }
  rings.count = static_cast<int>(out - rings.vertices.data());
  return true;
}

int NeighbourhoodGatherer::gathered_index(VertexIndex v) const {
  for (const auto& [mv, li] : local_)
    if (mv == v.idx()) return li;
  return -1;
}

int NeighbourhoodGatherer::gather(FaceIndex face, LocalMesh& out, bool link) {
  const SurfaceMesh& m = quads_.mesh;
  out.clear();
  local_.clear();
  faces_.clear();
  faces_.push_back(face);
  const HalfedgeIndex first = quads_.first_halfedge[face];
  add_face(first, out);
  // The order depends on the topology alone: corners from the face's corner 0, each ring from
  // the face's own edge at that corner, each face from its edge leaving the corner. Two faces
  // whose neighbourhoods are alike then give the same LocalMesh but for the points, which is
  // what lets face_plan_cache.h share one plan between them.
  HalfedgeIndex leaving = first;
  for (int k = 0; k < 4; ++k, leaving = m.next(leaving)) {
    for (HalfedgeIndex h : CGAL::halfedges_around_source(leaving, m)) {
      if (m.is_border(h)) continue;
      const FaceIndex f = m.face(h);
      if (std::find(faces_.begin(), faces_.end(), f) != faces_.end()) continue;
      faces_.push_back(f);
      add_face(h, out);
    }
  }
  if (link) out.link();
  return 0;
}

}  // namespace fdtess
