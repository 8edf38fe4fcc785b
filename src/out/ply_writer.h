#pragma once
// PLY writer, binary little-endian (Greg Turk's PLY format, format binary_little_endian 1.0):
// element vertex with float x y z nx ny nz (then s t, texture coordinates under the names
// Blender reads, when the tessellation has them), element face with `list uchar uint vertex_indices`,
// one quad per lattice quad, counter-clockwise like the control face, or two triangles per quad
// with WriteOptions::triangles. The counts in the header are known from the topology.
#include <functional>

#include "out/mesh_writer.h"

namespace fdtess {

class ByteStream;
class LatticeNumbering;

WriteResult write_ply(const Tessellator& tessellator, const WriteOptions& options);
// The same with the tessellation's numbering made already (as write_glb's, gltf_writer.h).
WriteResult write_ply(const Tessellator& tessellator, const LatticeNumbering& whole,
                      const WriteOptions& options);

// The face list of the numbering's range, as write_ply writes it after the vertices: a quad per
// lattice quad, or with `triangles` its two triangles (a, b, c), (a, c, d); on `threads`
// threads, the same bytes for every count.
void write_ply_faces(const LatticeNumbering& numbering, bool triangles, ByteStream& out,
                     const std::function<bool()>& cancelled, int threads = 1);

}  // namespace fdtess
