#pragma once
// Writing a tessellation: the samples the tessellator emits go straight to the output, welded
// by the lattice numbering (out/lattice_numbering.h) of Tessellator::welding_mesh() (so that,
// with texture coordinates, a sample on a UV seam is a vertex per side), and nothing
// proportional to the output is held in memory. Each format's writer has its own file; this
// header is what callers use.
//
// Every writer makes two streaming passes over the topology: the vertex pass runs the
// tessellator and writes each sample once, by its owner, in index order; the index pass writes
// the faces by formula, evaluating nothing. Counts (and so headers) are known from the topology
// before any evaluation. glTF's POSITION bounds are the exception: to a seekable file they are
// patched into fixed-width fields at the end; to a pipe or device a first pass evaluates the
// surface without storing it to find them, then the file is written. The bytes are the same
// either way.
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "out/draco_writer.h"
#include "tess/tessellator.h"

namespace fdtess {

enum class OutputFormat { kGlb, kGltf, kObj, kPly };

// "glb", "gltf", "obj" or "ply" in any case; throws UsageError otherwise.
OutputFormat parse_output_format(const std::string& name);
// The format named by the path's extension (any case), if it names one.
std::optional<OutputFormat> output_format_from_path(const std::string& path);
const char* output_format_name(OutputFormat format);

// GLB stores its lengths in 32 bits (glTF 2.0, 4.4.3).
inline constexpr std::uint64_t kMaxGlbBytes = 0xFFFFFFFFull;
// Largest .bin buffer of a .gltf: 2 GiB is what readers that index buffers with 32-bit signed
// offsets (and JavaScript's older ArrayBuffer limit) accept. A larger output is cut into parts,
// each a primitive with its own buffer.
inline constexpr std::uint64_t kMaxGltfBufferBytes = std::uint64_t{1} << 31;

// Default for WriteOptions::max_output_bytes: a depth typed one too high must not fill a disk.
inline constexpr std::uint64_t kDefaultMaxOutputBytes = std::uint64_t{16} << 30;

struct WriteOptions {
  std::string path;  // "-" for standard output
  OutputFormat format = OutputFormat::kGlb;
  bool triangles = false;  // OBJ and PLY: two triangles per quad instead of the quad
  std::uint64_t max_buffer_bytes = kMaxGltfBufferBytes;  // .gltf parts (tests use less)
  std::function<bool()> cancelled;  // polled once per face; true stops with Interrupted
  // glb and gltf: compress with KHR_draco_mesh_compression, in chunks (out/draco_writer.h).
  std::optional<DracoOptions> draco;
  // Called once per face of every pass the writer makes over the faces (two, or three when the
  // bounds must be found first), with the faces done and the total over all passes; the last
  // call has done == total, at the end.
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
  // Refuse, before any work, an output predicted to be larger (predicted_output_bytes).
  std::uint64_t max_output_bytes = kDefaultMaxOutputBytes;
};

struct WriteResult {
  std::uint64_t vertices = 0;   // welded samples written
  std::uint64_t triangles = 0;  // 2 per lattice quad, whether written as quads or not
  std::uint64_t bytes = 0;      // over every file written
  std::size_t buffers = 0;      // glTF buffers (parts); 0 for OBJ and PLY
  bool bounds_pass = false;     // the surface was evaluated once more to find the bounds first
};

// WriteOptions::cancelled said stop. Nothing is left behind.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

// The size of a GLB of this tessellation, exact, from the topology alone.
std::uint64_t predicted_glb_bytes(const Tessellator& tessellator);

// The size of the output these options would write, from the topology alone: exact for GLB
// and PLY, the .bin files plus a JSON of similar size for .gltf, an upper bound for OBJ (every
// number at its longest) and for Draco (quantized attributes and indices uncompressed).
std::uint64_t predicted_output_bytes(const Tessellator& tessellator, const WriteOptions& options);

// Writes the tessellation. Throws UsageError before any work when the prediction exceeds
// options.max_output_bytes or the format cannot hold the
// output (a GLB over kMaxGlbBytes, more vertices than 32-bit indices can name), OutputError when
// the output cannot be written (the target is then untouched), Interrupted.
WriteResult write_tessellation(const Tessellator& tessellator, const WriteOptions& options);

}  // namespace fdtess
