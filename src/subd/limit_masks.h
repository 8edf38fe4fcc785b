#pragma once
// Catmull-Clark limit position and limit normal of a vertex from its ring: the masks of
// OpenSubdiv's Sdc::Scheme<SCHEME_CATMARK> (assignSmoothLimitMask, assignCreaseLimitMask,
// assignCornerLimitMask and their tangent variants), after Halstead et al. 1993 for smooth
// vertices and Biermann et al. 2000 for boundary (crease) vertices. Exact: the masks are the
// dominant left eigenvectors of the local subdivision matrix, so they give the limit surface's
// point and tangent plane from the ring at any level.
#include "subd/local_mesh.h"

namespace fdtess {

struct LimitSample {
  Vec3r position;
  Vec3r normal;  // unit, oriented by the counter-clockwise face winding; zero if degenerate
};

// The limit of `ring.vertex`. Needs an all-quad ring (diagonals are quad corners).
LimitSample limit_of(const LocalMesh& mesh, const VertexRing& ring, BoundaryMode mode);

}  // namespace fdtess
