#pragma once
// What every writer shares: the vertex pass (the tessellator's samples, filtered to those each
// face owns, rounded to float32, in index order) and the index pass (the lattice quads of every
// face, as global indices, by formula). Faces share samples as Tessellator::welding_mesh()
// says: with texture coordinates, a sample on a UV seam is a vertex per side.
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "out/lattice_numbering.h"
#include "out/mesh_writer.h"
#include "tess/sample_sink.h"
#include "tess/tessellator.h"

namespace fdtess {

// Which way a format's v runs: up the image (OBJ, PLY, and the tessellator's samples) or down
// it (glTF's TEXCOORD_0, which is 1 - v).
enum class UvOrigin { kBottom, kTop };

// One output vertex: position and normal, then the texture coordinate (0, 0 when the
// tessellation has none). The binary formats store the first 24 bytes, or all 32 with UVs.
struct FloatVertex {
  float position[3];
  float normal[3];
  float uv[2];
};
static_assert(sizeof(FloatVertex) == 32);
inline constexpr std::uint64_t kVertexBytes = 24, kVertexUvBytes = 32;
inline std::uint64_t vertex_bytes(bool uvs) { return uvs ? kVertexUvBytes : kVertexBytes; }

// Sample k of a span as a vertex: rounded to float; +Z where the normal is missing or zero (a
// degenerate point: the tessellator's normals are unit or zero, so this is where the rounded
// normal is zero), since glTF requires unit normals; v flipped for a kTop format, in double,
// so that 1 - v of a v read from glTF gives back its float exactly. The specification of
// float_vertices, which the writers use.
inline FloatVertex float_vertex(const SampleSpan& s, int k, UvOrigin origin) {
  const Vec3r& p = s.positions[k];
  FloatVertex v{{float(p.x), float(p.y), float(p.z)}, {0, 0, 1}, {0, 0}};
  if (s.normals) {
    const Vec3r& n = s.normals[k];
    const float rounded[3] = {float(n.x), float(n.y), float(n.z)};
    if (rounded[0] != 0 || rounded[1] != 0 || rounded[2] != 0) std::memcpy(v.normal, rounded, sizeof rounded);
  }
  if (s.uvs) {
    const Vec2r& uv = s.uvs[k];
    v.uv[0] = float(uv.x);
    v.uv[1] = float(origin == UvOrigin::kTop ? 1 - uv.y : uv.y);
  }
  return v;
}

// float_vertex of samples [k0, k1) of a span, into out[0, k1 - k0): the same values, converted
// a vector at a time (it runs for every written vertex).
void float_vertices(const SampleSpan& s, int k0, int k1, UvOrigin origin, FloatVertex* out);

// Exact bounds of float32 positions, as glTF's accessor min/max must be, and of the texture
// coordinates (Draco's quantization grid).
struct Bounds {
  std::array<float, 3> min{std::numeric_limits<float>::infinity(),
                           std::numeric_limits<float>::infinity(),
                           std::numeric_limits<float>::infinity()};
  std::array<float, 3> max{-std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity()};
  std::array<float, 2> uv_min{std::numeric_limits<float>::infinity(),
                              std::numeric_limits<float>::infinity()};
  std::array<float, 2> uv_max{-std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
  void add(std::span<const FloatVertex> run);
  // The bounds of both, as add() of this run and then of the other's would give: the min and
  // max of a coordinate keep the first of equal values (-0 before +0), and this run comes first.
  void add(const Bounds& later);
  // The bounds as the lanes of a whole FloatVertex (position, normal, uv; the normal's lanes
  // zero), for loops that take the min and max of all eight floats of each vertex at once; and
  // back, the normal's lanes dropped.
  void to_lanes(float lo[8], float hi[8]) const;
  void from_lanes(const float lo[8], const float hi[8]);
};

// Receives the vertices of the vertex pass, in index order, in runs.
class VertexWriter {
 public:
  virtual ~VertexWriter() = default;
  virtual void vertices(std::span<const FloatVertex> run) = 0;
  // How FloatVertex::uv is to be given to this writer.
  virtual UvOrigin uv_origin() const { return UvOrigin::kBottom; }
  // A writer that stores each vertex as a record of a fixed size can have the workers of a
  // parallel vertex pass encode them, so that its in-order part only writes bytes:
  // record_bytes() is that size (0, the default: vertices() gets every run). encode_records()
  // is then called on any thread, for a run at a time of one chunk of the pass; a writer that
  // keeps bounds adds the run to the chunk's `bounds` there. records() gets, in order, each
  // chunk's records and bounds. The workers keep no vertices beyond the run they encode, so a
  // chunk costs its records only.
  virtual std::size_t record_bytes() const { return 0; }
  virtual void encode_records(std::span<const FloatVertex>, unsigned char*, Bounds&) const {}
  virtual void records(const Bounds&, std::span<const unsigned char>) {
    throw std::logic_error("records() of a writer without record_bytes()");
  }
};

// Polls `cancelled` (which may be empty) and throws Interrupted when it says so.
void check_cancelled(const std::function<bool()>& cancelled);

// Counts the work of one write for WriteOptions::progress, a unit per face per pass, and polls
// WriteOptions::cancelled. A writer makes one when it knows its passes and hands options() to
// them: its `cancelled` counts a face, reports the faces done before it, then polls. finish()
// checks that the passes made `total` polls and reports done == total.
class WorkMeter {
 public:
  WorkMeter(const WriteOptions& options, std::uint64_t total);
  WorkMeter(const WorkMeter&) = delete;
  WorkMeter& operator=(const WorkMeter&) = delete;
  const WriteOptions& options() const { return counted_; }
  void finish();

 private:
  WriteOptions counted_;
  std::function<void(std::uint64_t, std::uint64_t)> progress_;
  std::function<bool()> cancelled_;
  std::uint64_t done_ = 0, total_;
};

// Faces a vertex pass over the numbering visits (those of its range and each importing owner);
// an index pass visits those of the range.
inline std::uint64_t vertex_pass_faces(const LatticeNumbering& numbering) {
  return numbering.range().size() + numbering.imports().size();
}

// Runs the tessellator over the numbering's faces and hands the owned samples to `out`.
// Returns the number of vertices written, which is numbering.vertex_count().
std::uint64_t run_vertex_pass(const Tessellator& tessellator, const LatticeNumbering& numbering,
                              VertexWriter& out, const std::function<bool()>& cancelled);

// Calls row(below, above) for each row j in [row_begin, row_end) of `face` (none for a hole):
// below and above are the IndexRows of lattice rows j and j + 1, relative to the numbering. The
// unit the index writers encode: a row of quads at a time, without a lookup per sample.
template <class Row>
void for_each_index_row(const LatticeNumbering& numbering, std::uint32_t face, int row_begin, int row_end,
                        Row&& row) {
  if (numbering.is_hole(face)) return;  // a hole has no quads
  const LatticeNumbering::FaceIndices indices(numbering, face);
  LatticeNumbering::IndexRow below = indices.row(row_begin);
  for (int j = row_begin; j < row_end; ++j) {
    const LatticeNumbering::IndexRow above = indices.row(j + 1);
    row(static_cast<const LatticeNumbering::IndexRow&>(below), above);
    below = above;
  }
}

// Calls quad(a, b, c, d) for every lattice quad of the numbering's faces, in face order, each
// face row-major: the corners (i, j), (i+1, j), (i+1, j+1), (i, j+1), counter-clockwise like
// the face (none for a hole).
template <class Quad>
void for_each_quad(const LatticeNumbering& numbering, const std::function<bool()>& cancelled,
                   Quad&& quad) {
  const int n = numbering.size();
  const FaceRange range = numbering.range();
  for (std::uint32_t f = range.first; f < range.last; ++f) {
    check_cancelled(cancelled);
    for_each_index_row(numbering, f, 0, n,
                       [&](const LatticeNumbering::IndexRow& below, const LatticeNumbering::IndexRow& above) {
                         for (int i = 0; i < n; ++i)
                           quad(below.at(i, n), below.at(i + 1, n), above.at(i + 1, n), above.at(i, n));
                       });
  }
}

// Little-endian stores, whatever the host (a plain copy on a little-endian one).
inline void store_le32(unsigned char* p, std::uint32_t v) {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(p, &v, 4);
  } else {
    for (int k = 0; k < 4; ++k) p[k] = static_cast<unsigned char>(v >> (8 * k));
  }
}
inline void store_le16(unsigned char* p, std::uint16_t v) {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(p, &v, 2);
  } else {
    p[0] = static_cast<unsigned char>(v);
    p[1] = static_cast<unsigned char>(v >> 8);
  }
}
// FloatVertex as 24 little-endian bytes (position, normal), or 32 with `uvs` (then u, v):
// FloatVertex's own layout, so a little-endian host copies it.
inline void store_vertex_le(unsigned char* p, const FloatVertex& v, bool uvs) {
  if constexpr (std::endian::native == std::endian::little) {
    // Two fixed sizes, so that each is an inlined copy rather than a call to memcpy.
    if (uvs)
      std::memcpy(p, &v, kVertexUvBytes);
    else
      std::memcpy(p, &v, kVertexBytes);
  } else {
    const float f[8] = {v.position[0], v.position[1], v.position[2], v.normal[0],
                        v.normal[1],   v.normal[2],   v.uv[0],       v.uv[1]};
    const int floats = uvs ? 8 : 6;
    for (int a = 0; a < floats; ++a) {
      std::uint32_t bits;
      std::memcpy(&bits, &f[a], 4);
      store_le32(p + 4 * a, bits);
    }
  }
}

}  // namespace fdtess
