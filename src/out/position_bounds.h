#pragma once
// The bounds of a vertex pass's positions without the pass: glTF's POSITION accessor needs its
// min and max before the data, and a stream that cannot seek back (a pipe) cannot have them
// patched in after. A patch of the limit surface lies in the convex hull of the control points
// it depends on (every Catmull-Clark and crease weight is non-negative), and a regular face's
// patch in the tighter hull of its Bezier points, so only the faces whose points reach past the
// extremes found so far are tessellated.
#include <cstdint>
#include <functional>

#include "out/lattice_numbering.h"
#include "out/vertex_stream.h"
#include "tess/tessellator.h"

namespace fdtess {

// Exactly the Bounds that run_vertex_pass(tessellator, numbering, ...) gives a
// BinaryVertexWriter, -0 and +0 included, as if the tessellator had no texture coordinates:
// the positions, and the UV lanes (0, 0) once there is a vertex (those of the pass itself
// without texture coordinates). Polls `cancelled` vertex_pass_faces(numbering) times,
// as that pass does. `faces_tessellated`, when given, is set to the faces it evaluated (every
// face of the pass where it had to run the whole pass).
Bounds position_bounds(const Tessellator& tessellator, const LatticeNumbering& numbering,
                       const std::function<bool()>& cancelled, std::uint64_t* faces_tessellated = nullptr);

}  // namespace fdtess
