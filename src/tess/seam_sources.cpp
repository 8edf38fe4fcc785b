#include "tess/seam_sources.h"

#include <CGAL/boost/graph/helpers.h>

#include <algorithm>

namespace fdtess {
namespace {

HalfedgeIndex face_halfedge(const QuadMesh& q, std::uint32_t f, int k) {
  HalfedgeIndex h = q.first_halfedge[f];
  for (int s = 0; s < k; ++s) h = q.mesh.next(h);
  return h;
}

int halfedge_number(const QuadMesh& q, std::uint32_t f, HalfedgeIndex h) {
  for (int k = 0; k < 4; ++k)
    if (face_halfedge(q, f, k) == h) return k;
  return -1;
}

int corner_number(const QuadMesh& q, std::uint32_t f, VertexIndex v) {
  for (int k = 0; k < 4; ++k)
    if (q.mesh.source(face_halfedge(q, f, k)) == v) return k;
  return -1;
}

// The lowest face at each vertex: the owner of the vertex's sample.
std::vector<std::uint32_t> vertex_owners(const QuadMesh& q) {
  std::vector<std::uint32_t> owner(q.mesh.num_vertices(), UINT32_MAX);
  for (FaceIndex f : q.mesh.faces())
    for (VertexIndex v : CGAL::vertices_around_face(q.mesh.halfedge(f), q.mesh))
      owner[v.idx()] = std::min<std::uint32_t>(owner[v.idx()], f.idx());
  return owner;
}

}  // namespace

SeamSources::SeamSources(const QuadMesh& positions, const QuadMesh& uvs) {
  const std::vector<std::uint32_t> position_owner = vertex_owners(positions), uv_owner = vertex_owners(uvs);
  const auto faces = static_cast<std::uint32_t>(positions.mesh.num_faces());
  index_.assign(faces, kNone);
  for (std::uint32_t g = 0; g < faces; ++g) {
    FaceBorrows b;
    for (int k = 0; k < 4; ++k) {
      const HalfedgeIndex h = face_halfedge(positions, g, k), hu = face_halfedge(uvs, g, k);
      // Corner k: ours to write in the UV mesh, another face's in the positions.
      const std::uint32_t p = position_owner[positions.mesh.source(h).idx()];
      if (uv_owner[uvs.mesh.source(hu).idx()] == g && p != g) {
        b.elements |= 1u << k;
        b.from[k] = {p, corner_number(positions, p, positions.mesh.source(h))};
      }
      // Edge k: a seam (a border of the UV mesh inside the positions) owned by a lower face.
      const HalfedgeIndex o = positions.mesh.opposite(h);
      if (positions.mesh.is_border(o) || !uvs.mesh.is_border(uvs.mesh.opposite(hu))) continue;
      const std::uint32_t across = positions.mesh.face(o).idx();
      if (across < g) {
        b.elements |= 1u << (4 + k);
        b.from[4 + k] = {across, 4 + halfedge_number(positions, across, o)};
      }
    }
    if (b.elements == 0) continue;
    index_[g] = static_cast<std::uint32_t>(borrows_.size());
    borrows_.push_back(b);
  }
}

}  // namespace fdtess
