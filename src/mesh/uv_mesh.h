#pragma once
// The control mesh of the texture coordinates: the control mesh cut open along its UV seams,
// with a UV (u, v, 0) as each point, so that the tessellator can subdivide texture coordinates
// with the same rules, patches and lattice as positions.
//
// This is OpenSubdiv's face-varying topology (Vtr::FVarLevel) made into a mesh of its own:
// - A vertex's faces are grouped into runs that meet across continuous edges (both ends of the
//   edge carry the same UV in both faces); each run becomes one vertex of the UV mesh. So an
//   edge with different UVs on its two sides (a seam) is a boundary edge on each side.
// - The UV mesh has every edge and vertex sharpness of the control mesh (when creases are on),
//   and a boundary edge is infinitely sharp, as in OpenSubdiv.
// - The face-varying option decides which UV vertices are sharpened into corners, with
//   OpenSubdiv's rules (FVarLevel::completeTopologyFromFaceValues): island corners (one face),
//   junctions of more than two islands, darts and concave corners, per mode (uv_mode.h).
//   A UV value whose faces at a vertex form several runs is a corner, as OpenSubdiv makes it.
// Not modelled: the "dependent" sharpness of corners-plus1/plus2, where one of two UV values
// at a vertex is semi-sharp and the other is given its weights; the semi-sharp vertex rules
// apply to each UV vertex on its own instead.
//
// Faces keep their index and corner order, so face f of the UV mesh is face f of the control
// mesh and their lattices coincide sample for sample.
#include "mesh/control_mesh.h"
#include "subd/uv_mode.h"

namespace fdtess {

struct UvMesh {
  ControlMesh control;  // points (u, v, 0); soup.face_vertices are UV-vertex indices
  // The boundary rule to build its quad mesh with: edge-and-corner whenever every UV vertex
  // of one face is a corner (every mode but smooth), otherwise edge-only with the corners
  // that stay sharp tagged.
  BoundaryMode boundary = BoundaryMode::kEdgeOnly;
  std::size_t seam_edges = 0;  // edges of the control mesh whose two sides' UVs differ
};

// Builds the UV mesh of a control mesh that has texture coordinates, for `mode` (not kNone)
// and the positions' boundary rule. `creases`: carry the control mesh's crease and corner tags.
UvMesh build_uv_mesh(const ControlMesh& control, UvMode mode, BoundaryMode boundary, bool creases);

}  // namespace fdtess
