#pragma once
// PLY writer, binary little-endian (Greg Turk's PLY format, format binary_little_endian 1.0):
// element vertex with float x y z nx ny nz (then s t, texture coordinates under the names
// Blender reads, when the tessellation has them), element face with `list uchar uint vertex_indices`,
// one quad per lattice quad, counter-clockwise like the control face, or two triangles per quad
// with WriteOptions::triangles. The counts in the header are known from the topology.
#include "out/mesh_writer.h"

namespace fdtess {

WriteResult write_ply(const Tessellator& tessellator, const WriteOptions& options);

}  // namespace fdtess
