#pragma once
// Gathers the neighbourhood of one quad-mesh face from the CGAL halfedges into a LocalMesh:
// every face incident to one of its four corners, with the surface boundary marked.
#include "subd/local_mesh.h"
#include "subd/quad_mesh.h"

namespace fdtess {

// Returns the index of `face` in `out` (its corner 0 is the face's corner 0).
int gather_neighbourhood(const QuadMesh& quads, FaceIndex face, LocalMesh& out);

}  // namespace fdtess
