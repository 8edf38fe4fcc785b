#pragma once
// The Catmull-Clark vertex and edge points with creases: OpenSubdiv's Sdc::Scheme<CATMARK>
// masks (sdc/scheme.h ComputeVertexVertexMask and ComputeEdgeVertexMask, sdc/catmarkScheme.h),
// on plain data so that the global step (quad_mesh.cpp), the local splitter (split.cpp) and the
// ring refinement at the limit (limit_masks.cpp) share one implementation.
//   Vertex: Smooth and Dart take the smooth rule, Crease 3/4 v + 1/8 of its two sharp
//   neighbours, Corner v itself; where the rule changes to the child's, the parent's and the
//   child's points are blended by the fractional weight (crease.h).
//   Edge: smooth (v0 + v1 + f0 + f1) / 4, sharp the midpoint; a sharp edge whose child is not
//   a crease blends the two by its sharpness.
#include <span>

#include "subd/crease.h"
#include "util/vec3.h"

namespace fdtess {

struct VertexStencil {
  Vec3r vertex;
  PointCrease crease;
  std::span<const Vec3r> neighbours;    // far end of each incident edge, in ring order
  std::span<const float> sharpness;     // of each incident edge (boundary edges infinite)
  std::span<const Vec3r> face_centres;  // of each incident face (face i after edge i)
};

struct RefinedPoint {
  Vec3r position;
  PointCrease crease;  // the child point's
};

// The vertex point. A boundary vertex must have its boundary edges infinitely sharp, so that it
// never takes the smooth rule, which needs as many faces as edges.
RefinedPoint catmark_vertex_point(const VertexStencil& s, CreaseMethod method);

struct EdgeStencil {
  Vec3r a, b;
  PointCrease at_a, at_b;
  float sharpness = 0.0f;  // infinite on the boundary
  Vec3r face_a, face_b;    // centres of the two faces (unused when sharp enough)
};

// The edge point; half_a and half_b receive the sharpness of the child edges at a and at b.
RefinedPoint catmark_edge_point(const EdgeStencil& s, CreaseMethod method, float& half_a, float& half_b);

}  // namespace fdtess
