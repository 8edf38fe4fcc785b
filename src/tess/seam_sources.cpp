#include "tess/seam_sources.h"

#include <CGAL/boost/graph/helpers.h>

#include <algorithm>

namespace fdtess {
namespace {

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
      const HalfedgeIndex h = positions.face_halfedge(g, k), hu = uvs.face_halfedge(g, k);
      // Corner k: ours to write in the UV mesh, another face's in the positions.
      const std::uint32_t p = position_owner[positions.mesh.source(h).idx()];
      if (uv_owner[uvs.mesh.source(hu).idx()] == g && p != g) {
        b.elements |= 1u << k;
        b.from[k] = {p, positions.corner_number(p, positions.mesh.source(h))};
      }
      // Edge k: ours to write (a border of the UV mesh, or a hole or a later face across it),
      // computed by a lower face across it in the positions.
      const HalfedgeIndex o = positions.mesh.opposite(h), ou = uvs.mesh.opposite(hu);
      if (positions.mesh.is_border(o)) continue;
      const bool ours = uvs.mesh.is_border(ou) || uvs.is_hole(uvs.mesh.face(ou).idx()) || uvs.mesh.face(ou).idx() > g;
      const std::uint32_t across = positions.mesh.face(o).idx();
      if (ours && across < g) {
        b.elements |= 1u << (4 + k);
        b.from[4 + k] = {across, 4 + positions.edge_number(across, o)};
      }
    }
    if (b.elements == 0) continue;
    index_[g] = static_cast<std::uint32_t>(borrows_.size());
    borrows_.push_back(b);
  }
}

}  // namespace fdtess
