#pragma once
// Catmull-Clark limit position and limit normal of a vertex from its ring: the masks of
// OpenSubdiv's Sdc::Scheme<SCHEME_CATMARK> (assignSmoothLimitMask, assignCreaseLimitMask,
// assignCornerLimitMask and their tangent variants), after Halstead et al. 1993 for smooth
// vertices and Biermann et al. 2000 for boundary (crease) vertices. Exact: the masks are the
// dominant left eigenvectors of the local subdivision matrix, so they give the limit surface's
// point and tangent plane from the ring at any level.
//
// With creases: where an edge at the vertex or the vertex itself still has semi-sharpness, the
// ring is first subdivided with the crease rules (catmark_rules.h) until it has decayed, so the
// masks see the rules that hold from then on and the result is the true limit (OpenSubdiv's
// Limit() would treat the leftover sharpness as infinite). A Crease vertex has a limit normal
// per side: the side of the face being tessellated is taken, as a boundary of that sector. At a
// Corner the normal is the tangent plane of the face's own corner.
#include "subd/local_mesh.h"

namespace fdtess {

struct LimitSample {
  Vec3r position;
  Vec3r normal;  // unit, oriented by the counter-clockwise face winding; zero if degenerate
  // At a smooth vertex of three or more faces, the normal is normalized(cross(along, across))
  // of two tangents that, like the position, are linear in the ring's points: `smooth` is set
  // and they are kept, so that a linear map from points to samples can be tabulated
  // (face_plan_cache.h). Zero and false at every other kind of vertex.
  Vec3r along, across;
  bool smooth = false;
};

// The limit of `ring.vertex` seen from `quad`, one of the ring's faces. Needs an all-quad ring
// (diagonals are quad corners); sharpness decays by `method` while the ring is subdivided.
LimitSample limit_of(const LocalMesh& mesh, const VertexRing& ring, int quad, CreaseMethod method);

}  // namespace fdtess
