#pragma once
// The all-quad mesh that the tessellator walks: the control mesh itself when every face is a
// quad, otherwise the control mesh after one global Catmull-Clark step (which counts as one
// level of the requested depth, as in OpenSubdiv's uniform refinement).
#include <cstdint>
#include <vector>

#include "mesh/control_mesh.h"
#include "subd/crease.h"
#include "util/vec3.h"

namespace fdtess {

struct QuadMesh {
  SurfaceMesh mesh;  // every face a quad
  // Per face: the halfedge leaving the face's corner 0, so that lattice coordinates (i, j) of a
  // face are well defined: i runs from corner 0 to corner 1, j from corner 0 to corner 3.
  std::vector<HalfedgeIndex> first_halfedge;
  // Per face: the control-mesh face it lies in, and which child of it it is: child k starts at
  // the control face's corner k and runs over the midpoint of edge k to the face centre
  // (OpenSubdiv's child face order). Without refinement, base_face[f] = f and sub_face = 0.
  std::vector<std::uint32_t> base_face;
  std::vector<std::uint32_t> sub_face;
  bool refined = false;
  // Per face: 1 where its control face is a hole (`t hole`): it is evaluated, since its
  // neighbours' surface is unchanged, but not emitted. Empty when there are no holes.
  std::vector<std::uint8_t> hole;
  bool is_hole(std::uint32_t f) const { return f < hole.size() && hole[f] != 0; }

  // Face f's halfedge leaving its corner k (edge k runs from corner k to corner k+1).
  HalfedgeIndex face_halfedge(std::uint32_t f, int k) const {
    HalfedgeIndex h = first_halfedge[f];
    for (int s = 0; s < k; ++s) h = mesh.next(h);
    return h;
  }
  // Which edge of face f halfedge h is, or -1.
  int edge_number(std::uint32_t f, HalfedgeIndex h) const {
    for (int k = 0; k < 4; ++k)
      if (face_halfedge(f, k) == h) return k;
    return -1;
  }
  // Which corner of face f vertex v is, or -1.
  int corner_number(std::uint32_t f, VertexIndex v) const {
    for (int k = 0; k < 4; ++k)
      if (mesh.source(face_halfedge(f, k)) == v) return k;
    return -1;
  }
  // Creases (crease.h), per edge and per vertex of `mesh`: edge sharpness (infinite on the
  // boundary), each vertex's crease data (a boundary corner is infinitely sharp under
  // edge-and-corner, as OpenSubdiv makes it), and whether a vertex has sharpness or a sharp
  // edge other than the boundary, i.e. whether the faces at it leave the B-spline rules.
  std::vector<float> edge_sharpness;
  std::vector<PointCrease> point_crease;
  std::vector<std::uint8_t> sharp_vertex;
  // Per vertex: 1 where it is interior and neither it nor any edge at it is sharp. A set of
  // faces whose corners all have it is closed and smooth, edges included (each edge's ends
  // are among the corners), so its subdivision is linear in its points.
  std::vector<std::uint8_t> smooth_interior_vertex;
  // Per vertex: 1 where it is smooth interior (above) and has 4 faces: a face whose four
  // corners all have it is a regular B-spline patch.
  std::vector<std::uint8_t> regular_interior_vertex;
};

struct CreaseSettings {
  bool enabled = false;  // honour the soup's `t crease` and `t corner` tags
  CreaseMethod method = CreaseMethod::kUniform;
};

// True when every face of the control mesh is a quad.
bool all_quads(const ControlMesh& control);

// Builds the quad mesh: a copy of the control mesh's topology, or one Catmull-Clark step of it
// (smooth boundaries; under edge-and-corner, boundary vertices with one face stay put; with
// creases enabled, the crease rules of catmark_rules.h and the sharpness decayed once). Crease
// tags naming an edge the mesh does not have are ignored, as OpenSubdiv ignores them.
QuadMesh make_quad_mesh(const ControlMesh& control, BoundaryMode mode, const CreaseSettings& creases = {});

// The same, but an all-quad control mesh's Surface_mesh becomes the quad mesh's, moved rather
// than copied (its halfedges, 16 bytes each, are the largest array of a run), and
// `control.mesh` is left empty; the soup stays. A mesh with other faces is refined as above
// and left as it is.
QuadMesh take_quad_mesh(ControlMesh& control, BoundaryMode mode, const CreaseSettings& creases = {});

}  // namespace fdtess
