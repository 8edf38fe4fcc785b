#pragma once
// Gathers the neighbourhood of one quad-mesh face from the CGAL halfedges into a LocalMesh:
// every face incident to one of its four corners, with the surface boundary marked.
#include <utility>
#include <vector>

#include "subd/local_mesh.h"
#include "subd/quad_mesh.h"
#include "subd/regular_patch.h"

namespace fdtess {

class NeighbourhoodGatherer {
 public:
  explicit NeighbourhoodGatherer(const QuadMesh& quads) : quads_(quads) {}
  // Fills `out` and returns the index of `face` in it (its corner 0 is the face's corner 0).
  // With `link` false, `out.across` is left for the caller's out.link(), which only the
  // planner needs: a tabulated plan (face_plan_cache.h) reads the quads and points alone.
  int gather(FaceIndex face, LocalMesh& out, bool link = true);

  // The fast path for the common case: when the face and its eight neighbours form a 4x4
  // grid of interior valence-4 vertices, reads the 16 control points straight off the
  // halfedges and returns true. Otherwise returns false; gather() handles every case.
  bool gather_interior_regular(FaceIndex face, ControlGrid& grid) const;

 private:
  int local_index(VertexIndex v, LocalMesh& out);
  void add_face(HalfedgeIndex start, LocalMesh& out);

  const QuadMesh& quads_;
  std::vector<std::pair<std::uint32_t, int>> local_;  // (mesh vertex, local index), reused
  std::vector<FaceIndex> faces_;
};

}  // namespace fdtess
