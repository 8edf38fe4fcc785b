#pragma once
// Wavefront OBJ writer: `v` and `vn` lines, one pair per welded vertex (so vertex k and normal k
// share the index), then one `f a//a b//b c//c d//d` line per lattice quad, counter-clockwise
// like the control face, or two triangles per quad with WriteOptions::triangles. With texture
// coordinates, a `vt u v` line between each `v` and `vn` (OBJ's v runs up the image, as the
// tessellator's does) and faces `f a/a/a ...`; a vertex on a UV seam is written once per side.
// Numbers are written with std::to_chars: the shortest text that reads back as the same float.
#include "out/mesh_writer.h"

namespace fdtess {

class LatticeNumbering;

WriteResult write_obj(const Tessellator& tessellator, const WriteOptions& options);
// The same with the tessellation's numbering made already (as write_glb's, gltf_writer.h).
WriteResult write_obj(const Tessellator& tessellator, const LatticeNumbering& whole,
                      const WriteOptions& options);

}  // namespace fdtess
