#pragma once
// glTF 2.0 writers (Khronos glTF 2.0 specification: 3.6 buffers, buffer views and accessors,
// 3.7.2 meshes, 4.4 the GLB container).
//
// One mesh of TRIANGLES with POSITION and NORMAL interleaved in one buffer view (byteStride 24,
// so the vertex pass writes it in one go; 32 with TEXCOORD_0 after them when the tessellation
// has texture coordinates, stored as 1 - v since glTF's v runs down the image) and the indices
// in the buffer view after it: uint16 where every index fits below 65535 (the value glTF
// reserves), uint32 otherwise. POSITION min/max are those of the float32 values written.
//
// GLB: one buffer, at most kMaxGlbBytes in all; the size is known from the topology, and a GLB
// that would be larger is refused before any work. Bounds: patched into fixed-width fields at the
// end on a seekable file, found by a first evaluation pass on a pipe or device.
//
// .gltf to a file: the JSON, and the binary data in NAME.bin beside it (NAME: the output's name
// without .gltf). An output whose buffer would pass WriteOptions::max_buffer_bytes is cut into
// parts by faces, each a primitive of the mesh with its own buffer NAME.bin, NAME-1.bin, ...;
// the samples on a seam between parts are in both, with the same values (their owner's).
// .gltf to standard output or a device, where no file can go beside it: the buffers are embedded
// as base64 data URIs, after a first pass for the bounds.
#include "out/mesh_writer.h"

#include <cstddef>
#include <string>

namespace fdtess {

class LatticeNumbering;

// NAME.bin, NAME-1.bin, ... beside a .gltf (NAME: its name without .gltf): the path to write
// part `part` to and the URI that names it in the JSON.
struct GltfBinName {
  std::string path, uri;
};
GltfBinName gltf_bin_name(const std::string& gltf_path, std::size_t part);

WriteResult write_glb(const Tessellator& tessellator, const WriteOptions& options);
// The same with the tessellation's numbering, LatticeNumbering(tessellator.welding_mesh(),
// tessellator.lattice_size()), made already (write_tessellation makes it once for the
// prediction and the writer).
WriteResult write_glb(const Tessellator& tessellator, const LatticeNumbering& whole,
                      const WriteOptions& options);
// predicted_glb_bytes (mesh_writer.h) from the tessellation's numbering.
std::uint64_t predicted_glb_bytes(const LatticeNumbering& whole, bool uvs);
WriteResult write_gltf(const Tessellator& tessellator, const WriteOptions& options);
// The same with the tessellation's numbering, made already: a part that is the whole mesh
// (every .gltf under WriteOptions::max_buffer_bytes) takes it instead of its own.
WriteResult write_gltf(const Tessellator& tessellator, const LatticeNumbering& whole,
                       const WriteOptions& options);

}  // namespace fdtess
