#pragma once
// The 16 control points of a regular face as a uniform bicubic B-spline patch (the paper's
// regular case). Boundary faces get phantom points by linear extrapolation (p = 2 b - i), the
// B-spline boundary rule that makes the boundary curve interpolate like OpenSubdiv's smooth
// boundary (an infinitely sharp crease) and, applied twice, a sharp corner. An infinitely sharp
// crease or corner along the face's edges is treated the same way: the faces beyond it are
// replaced by phantoms (regular_patch.cpp says when that is exact).
#include <array>
#include <vector>

#include "subd/local_mesh.h"

namespace fdtess {

// grid[4*b + a] is P[a][b]: a runs along the face's u (corner 0 -> 1), b along v (0 -> 3);
// the face itself is the cell P[1][1] .. P[2][2], corner k at P[1][1], P[2][1], P[2][2], P[1][2].
using ControlGrid = std::array<Vec3r, 16>;

// Fills `grid` and returns true when all four corners of `quad` are regular and their rings
// fit one 4x4 grid; returns false (grid unspecified) otherwise.
// `ring` is scratch space, reused between calls.
bool gather_regular_patch(const LocalMesh& mesh, int quad, BoundaryMode mode, ControlGrid& grid,
                          VertexRing& ring);

// gather_regular_patch in two steps, for callers that gather from many meshes of one topology.
// The first finds the mesh point of each grid slot (-1: a phantom), from the topology alone,
// and returns false where gather_regular_patch does for the topology; the second takes the
// points and makes the phantoms, giving gather_regular_patch's grid and result.
using PatchSlots = std::array<int, 16>;
bool regular_patch_slots(const LocalMesh& mesh, int quad, BoundaryMode mode, PatchSlots& slots, VertexRing& ring);
bool grid_from_slots(const std::vector<Vec3r>& points, const PatchSlots& slots, ControlGrid& grid);

}  // namespace fdtess
