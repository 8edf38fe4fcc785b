#pragma once
// Cutting a tessellation into chunks that are meshes of their own, for encoders that need a
// whole mesh in memory (Draco): each chunk holds at most a given number of vertices, so the
// memory a chunk needs is bounded by that number, whatever the depth or the output size.
//
// A chunk is either a run of whole faces, welded as a part of out/lattice_numbering.h (over
// Tessellator::welding_mesh(), so a UV seam splits its samples), or,
// where one face's lattice alone is larger than a chunk (deep levels), a band of rows of one
// face. Either way every sample a chunk holds carries its owner's value, bit for bit: a sample
// on a face border that the chunk's face does not own is taken from the owning face's own
// evaluation (of the rows that hold it), never re-evaluated from the chunk's face. So a sample
// on a border between chunks has the same float bits in every chunk that holds it, and an
// encoder that quantizes every chunk on the same grid gives it the same decoded value: no
// cracks between chunks.
//
// Triangles: two per lattice quad, (a, b, c) and (a, c, d), counter-clockwise like the face, as
// the uncompressed glTF writer writes them.
#include <cstdint>
#include <functional>
#include <vector>

#include "out/lattice_numbering.h"
#include "out/vertex_stream.h"
#include "tess/tessellator.h"

namespace fdtess {

// The smallest chunk that holds two rows of the deepest lattice (2^12 + 1 samples a row), so
// that a chunk of this size works at any depth; plan_chunks needs two rows of its own lattice.
inline constexpr std::uint64_t kMinChunkVertices = 2 * ((std::uint64_t{1} << 12) + 1);

struct ChunkPlan {
  FaceRange faces;        // whole faces; a band when it is one face and rows_last > 0
  int rows_first = 0;     // a band: the lattice quad rows [rows_first, rows_last) of the face
  int rows_last = 0;
  std::uint64_t vertices = 0;   // exact, from the topology
  std::uint64_t triangles = 0;
  bool band() const { return rows_last > 0; }
};

// Cuts the tessellation into chunks of at most `max_vertices` vertices each (at least two
// lattice rows, 2 (N + 1), checked by the caller), in face order. From the topology alone.
std::vector<ChunkPlan> plan_chunks(const Tessellator& tessellator, std::uint64_t max_vertices);

// One chunk as a mesh: vertices and triangle corner indices into them. FloatVertex::uv is in
// glTF's convention (1 - v) and meaningful when `uvs` (the tessellation has texture coordinates).
struct ChunkMesh {
  std::vector<FloatVertex> vertices;
  std::vector<std::uint32_t> indices;
  bool uvs = false;
};

// Evaluates one chunk into `out` (its buffers are reused). `cancelled` as in WriteOptions.
void build_chunk(const Tessellator& tessellator, const ChunkPlan& plan, ChunkMesh& out,
                 const std::function<bool()>& cancelled);

}  // namespace fdtess
