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

// The lowest face at each vertex (skipping holes when `writers`): the face that computes the
// vertex's sample, or (writers) the one that writes it (LatticeNumbering's rule).
std::vector<std::uint32_t> vertex_owners(const QuadMesh& q, bool writers) {
  std::vector<std::uint32_t> owner(q.mesh.num_vertices(), UINT32_MAX);
  for (FaceIndex f : q.mesh.faces()) {
    if (writers && q.is_hole(f.idx())) continue;
    for (VertexIndex v : CGAL::vertices_around_face(q.mesh.halfedge(f), q.mesh))
      owner[v.idx()] = std::min<std::uint32_t>(owner[v.idx()], f.idx());
  }
  return owner;
}

}  // namespace

SeamSources::SeamSources(const QuadMesh& positions, const QuadMesh& uvs) {
  const std::vector<std::uint32_t> position_owner = vertex_owners(positions, false),
                                   uv_owner = vertex_owners(uvs, true);
  const auto faces = static_cast<std::uint32_t>(positions.mesh.num_faces());
  index_.assign(faces, kNone);
  for (std::uint32_t g = 0; g < faces; ++g) {
    if (uvs.is_hole(g)) continue;
    FaceBorrows b;
    for (int k = 0; k < 4; ++k) {
      const HalfedgeIndex h = face_halfedge(positions, g, k), hu = face_halfedge(uvs, g, k);
      // Corner k: ours to write in the UV mesh, another face's in the positions.
      const std::uint32_t p = position_owner[positions.mesh.source(h).idx()];
      if (uv_owner[uvs.mesh.source(hu).idx()] == g && p != g) {
        b.elements |= 1u << k;
        b.from[k] = {p, corner_number(positions, p, positions.mesh.source(h))};
      }
      // Edge k: ours to write (a border of the UV mesh, or a hole or a later face across it),
      // computed by a lower face across it in the positions.
      const HalfedgeIndex o = positions.mesh.opposite(h), ou = uvs.mesh.opposite(hu);
      if (positions.mesh.is_border(o)) continue;
      const bool ours = uvs.mesh.is_border(ou) || uvs.is_hole(uvs.mesh.face(ou).idx()) || uvs.mesh.face(ou).idx() > g;
      const std::uint32_t across = positions.mesh.face(o).idx();
      if (ours && across < g) {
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
