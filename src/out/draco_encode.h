#pragma once
// One chunk through the Draco library: encoded with explicit position and texture coordinate
// quantization (the grids shared by every chunk of a surface), then decoded once, for the
// bounds of what a reader will get and to check that the chunk comes back whole.
#include <array>
#include <cstdint>
#include <vector>

#include "out/draco_chunks.h"
#include "out/draco_writer.h"
#include "out/vertex_stream.h"

namespace fdtess {

// Draco unique attribute ids, as named by the extension's "attributes".
inline constexpr int kDracoPositionId = 0;
inline constexpr int kDracoNormalId = 1;
inline constexpr int kDracoTexcoordId = 2;  // present when ChunkMesh::uvs

// Quantization grids: positions map to integers over [origin, origin + range] in each axis,
// texture coordinates over [uv_origin, uv_origin + uv_range].
struct DracoGrid {
  std::array<float, 3> origin{};
  float range = 1;
  std::array<float, 2> uv_origin{};
  float uv_range = 1;
};

// The grids of the whole surface: its bounds' minimum, and their largest extent (1 when the
// surface is a single point, or all its texture coordinates are one, or there are none).
DracoGrid draco_grid(const Bounds& surface);

struct EncodedChunk {
  std::vector<char> bytes;
  std::uint64_t vertices = 0, triangles = 0;  // decoded
  Bounds bounds;                              // of the decoded positions
};

// Encodes `mesh` into `out`. Throws OutputError when Draco fails, or when the decoded chunk
// lacks triangles or vertices. It may have a few more vertices: edgebreaker gives a vertex
// where the chunk's triangles meet in several fans (a bowtie) a point per fan, all at the same
// position.
void encode_chunk(const ChunkMesh& mesh, const DracoGrid& grid, const DracoOptions& options,
                  EncodedChunk& out);

}  // namespace fdtess
