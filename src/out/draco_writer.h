#pragma once
// glTF 2.0 output with KHR_draco_mesh_compression (the extension's specification; Draco
// bitstream 2.2), in memory bounded by a chunk size.
//
// The Draco encoder needs a whole mesh in memory, so the surface is cut into chunks of at most
// DracoOptions::chunk_vertices vertices (out/draco_chunks.h): each chunk becomes one primitive
// of the glTF mesh, is encoded on its own and written out as soon as it is done. Peak memory is
// that of one chunk (its vertices, the Draco mesh and the encoder's working set), whatever the
// depth or the output size. (Where a chunk's faces meet at a vertex in two fans, Draco's
// edgebreaker gives each fan a point of its own, so a chunk may decode to a few vertices more.)
//
// No cracks between chunks: a sample on a chunk border has its owner's float bits in every
// chunk that holds it, and every chunk quantizes POSITION on one grid, whose origin and range
// come from the bounds of the whole surface (found by a first, evaluation-only pass), so such a
// sample decodes to the same position in every chunk.
//
// Each primitive's accessors describe the decoded data, as the extension requires: counts, and
// POSITION min/max of the decoded positions (each chunk is decoded once after encoding for
// them, which also checks its counts). The accessors have no bufferView: a reader without Draco
// cannot read the file, so KHR_draco_mesh_compression is in extensionsUsed and
// extensionsRequired. Attributes: POSITION and NORMAL, and TEXCOORD_0 (as 1 - v, glTF's
// convention) when the tessellation has texture coordinates, quantized to uv_bits on one grid
// for all chunks, like POSITION, from the texture coordinates of the whole surface.
//
// Layout: GLB, one buffer; its JSON has fixed-width numbers, rewritten at the end on a seekable
// file. .gltf: the chunks in NAME.bin (NAME-1.bin, ... past WriteOptions::max_buffer_bytes),
// the JSON last. To a pipe or device, where nothing can be rewritten, the compressed chunks go
// to a temporary file first (a few percent of the uncompressed size), then out behind the JSON
// (GLB) or as base64 data URIs (.gltf).
#include <cstdint>

namespace fdtess {

struct DracoOptions {
  int position_bits = 14;  // quantization bits, as gltf-transform's and gltfpack's defaults
  int normal_bits = 10;
  int uv_bits = 12;
  int level = 7;  // compression level 0..10, draco_encoder's -cl: speed = 10 - level
  std::uint64_t chunk_vertices = std::uint64_t{1} << 20;  // at most this many vertices a chunk
};

// Limits of the options, checked by write_tessellation (UsageError).
inline constexpr int kMaxDracoQuantizationBits = 30;  // Draco's own limit
inline constexpr int kMaxDracoLevel = 10;

class Tessellator;
struct WriteOptions;
struct WriteResult;

// options.draco must be set; options.format glb or gltf. Throws as write_tessellation.
WriteResult write_draco_glb(const Tessellator& tessellator, const WriteOptions& options);
WriteResult write_draco_gltf(const Tessellator& tessellator, const WriteOptions& options);

}  // namespace fdtess
