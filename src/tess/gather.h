#pragma once
// Gathers the neighbourhood of one quad-mesh face from the CGAL halfedges into a LocalMesh:
// every face incident to one of its four corners, with the surface boundary marked.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "subd/local_mesh.h"
#include "subd/quad_mesh.h"
#include "subd/regular_patch.h"

namespace fdtess {

// The vertices met walking the rings of a face's four corners (walk_corner_rings): the corners
// 0..3, then for each corner k in turn, starting at the face's edge leaving it, each incident
// face's edge neighbour and diagonal. A vertex that several rings share is met once per ring.
struct CornerRings {
  static constexpr int kMaxValence = 28;  // the most faces walk_corner_rings takes at a corner
  int valence[4] = {};
  int count = 0;  // 4 + 2 * (valence[0] + ... + valence[3])
  std::array<std::uint32_t, 4 + 8 * kMaxValence> vertices;
};

// Whether the four corners of `face` are regular interior vertices
// (QuadMesh::regular_interior_vertex): gather_interior_regular's first test, which settles most
// irregular faces before any walk.
inline bool has_regular_interior_corners(const QuadMesh& quads, FaceIndex face) {
  const SurfaceMesh& m = quads.mesh;
  HalfedgeIndex h = quads.first_halfedge[face];
  for (int k = 0; k < 4; ++k, h = m.next(h))
    if (!quads.regular_interior_vertex[m.source(h).idx()]) return false;
  return true;
}

class NeighbourhoodGatherer {
 public:
  explicit NeighbourhoodGatherer(const QuadMesh& quads) : quads_(quads) {}
  const SurfaceMesh& mesh() const { return quads_.mesh; }
  // Fills `out` and returns the index of `face` in it (its corner 0 is the face's corner 0).
  // With `link` false, `out.across` is left for the caller's out.link(), which only the
  // planner needs: a tabulated plan (face_plan_cache.h) reads the quads and points alone.
  int gather(FaceIndex face, LocalMesh& out, bool link = true);

  // The fast path for the common case: when the face and its eight neighbours form a 4x4
  // grid of interior valence-4 vertices, reads the 16 control points straight off the
  // halfedges and returns true. Otherwise returns false; gather() handles every case.
  bool gather_interior_regular(FaceIndex face, ControlGrid& grid) const;

  // Walks the rings of the face's corners into `rings` when every vertex met is a smooth
  // interior one (QuadMesh::smooth_interior_vertex), so that no edge or point of them is
  // creased or on the boundary, which is what a tabulated plan needs (face_plan_cache.h).
  // Returns false otherwise, or when a corner has more than CornerRings::kMaxValence faces.
  // Reads the halfedges alone: no LocalMesh, no search.
  bool walk_corner_rings(FaceIndex face, CornerRings& rings) const;

  // After gather(): the index gather() gave mesh vertex v in its LocalMesh, or -1.
  int gathered_index(VertexIndex v) const;

 private:
  int local_index(VertexIndex v, LocalMesh& out);
  void add_face(HalfedgeIndex start, LocalMesh& out);

  const QuadMesh& quads_;
  std::vector<std::pair<std::uint32_t, int>> local_;  // (mesh vertex, local index), reused
  std::vector<FaceIndex> faces_;
};

}  // namespace fdtess
