#include "tess/gather.h"

#include <algorithm>

namespace fdtess {
namespace {

struct Gatherer {
  const SurfaceMesh& m;
  LocalMesh& out;
  std::vector<std::pair<std::uint32_t, int>> local;  // (mesh vertex, local index)
  std::vector<FaceIndex> faces;

  int local_index(VertexIndex v) {
    for (const auto& [mv, li] : local)
      if (mv == v.idx()) return li;
    const Point3& p = m.point(v);
    const int li = out.add_point({p.x(), p.y(), p.z()});
    local.emplace_back(static_cast<std::uint32_t>(v.idx()), li);
    return li;
  }

  void add_face(HalfedgeIndex start) {
    std::array<int, 4> corners{};
    std::array<bool, 4> border{};
    HalfedgeIndex h = start;
    for (int k = 0; k < 4; ++k) {
      corners[k] = local_index(m.source(h));
      border[k] = m.is_border(m.opposite(h));
      h = m.next(h);
    }
    out.add_quad(corners, border);
  }
};

}  // namespace

int gather_neighbourhood(const QuadMesh& quads, FaceIndex face, LocalMesh& out) {
  const SurfaceMesh& m = quads.mesh;
  out.clear();
  Gatherer g{m, out, {}, {}};
  g.faces.push_back(face);
  g.add_face(quads.first_halfedge[face]);
  for (VertexIndex corner : CGAL::vertices_around_face(m.halfedge(face), m)) {
    for (HalfedgeIndex h : CGAL::halfedges_around_target(m.halfedge(corner), m)) {
      if (m.is_border(h)) continue;
      const FaceIndex f = m.face(h);
      if (std::find(g.faces.begin(), g.faces.end(), f) != g.faces.end()) continue;
      g.faces.push_back(f);
      g.add_face(m.halfedge(f));
    }
  }
  out.link();
  return 0;
}

}  // namespace fdtess
