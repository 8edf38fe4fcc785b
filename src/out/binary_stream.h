#pragma once
// The binary data of the glTF writers, the single mesh's and the asset's: a byte stream into
// the file or into base64 text, the vertex pass as interleaved little-endian records with their
// bounds, and the index pass as triangles, on one thread or several.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "out/lattice_numbering.h"
#include "out/output_file.h"
#include "out/vertex_stream.h"

namespace fdtess {

// Where binary data goes.
class ByteStream {
 public:
  virtual ~ByteStream() = default;
  virtual void write(const void* data, std::size_t bytes) = 0;
  // Room for `bytes` (at most OutputFile::kBufferBytes) at the end of the stream, which the
  // caller fills before its next call: data encoded in place instead of copied.
  virtual unsigned char* extend(std::size_t bytes) = 0;
};

// The output file itself.
class FileStream final : public ByteStream {
 public:
  explicit FileStream(OutputFile& out) : out_(out) {}
  void write(const void* data, std::size_t bytes) override { out_.write(data, bytes); }
  unsigned char* extend(std::size_t bytes) override { return out_.extend(bytes); }

 private:
  OutputFile& out_;
};

// Writes `count` items of `item_bytes` each (at most OutputFile::kBufferBytes) into `out`,
// encoded in place by encode(p, begin, end), which puts items [begin, end) at p. In pieces that
// extend() takes, so that a run of any length is written without a scratch copy.
template <class Encode>
void extend_in_pieces(ByteStream& out, std::size_t count, std::size_t item_bytes, Encode&& encode) {
  const std::size_t piece = OutputFile::kBufferBytes / item_bytes;
  for (std::size_t at = 0; at < count; at += piece) {
    const std::size_t end = std::min(count, at + piece);
    encode(out.extend((end - at) * item_bytes), at, end);
  }
}

// RFC 4648 base64 into the file, streamed: 3 bytes in, 4 characters out. finish() ends it.
class Base64Stream final : public ByteStream {
 public:
  explicit Base64Stream(OutputFile& out) : out_(out) {}
  void write(const void* data, std::size_t bytes) override;
  unsigned char* extend(std::size_t bytes) override;
  void finish();
  static std::uint64_t encoded_size(std::uint64_t bytes) { return 4 * ((bytes + 2) / 3); }

 private:
  void encode(const unsigned char* p, std::size_t bytes);
  void encode_extended();
  void emit(int n);
  OutputFile& out_;
  unsigned char carry_[3] = {};
  int held_ = 0;
  std::unique_ptr<unsigned char[]> extended_;  // OutputFile::kBufferBytes, made on the first extend()
  std::size_t extended_bytes_ = 0;             // of them, the last extend()'s, not yet encoded
};

// A run of vertices as vertex_bytes(uvs) little-endian records each (store_vertex_le), at out.
void encode_vertex_records(std::span<const FloatVertex> run, bool uvs, unsigned char* out);

// The same records written to `out`, encoded in place.
void write_vertex_records(ByteStream& out, std::span<const FloatVertex> run, bool uvs);

// The vertex pass into a stream (or nowhere: a bounds pass), as 24-byte records, 32 with
// texture coordinates; finds the bounds of what it writes on the way.
class BinaryVertexWriter final : public VertexWriter {
 public:
  BinaryVertexWriter(ByteStream* out, bool uvs) : out_(out), uvs_(uvs) {}
  void vertices(std::span<const FloatVertex> run) override;
  UvOrigin uv_origin() const override { return UvOrigin::kTop; }
  std::size_t record_bytes() const override { return out_ ? vertex_bytes(uvs_) : 0; }
  void encode_records(std::span<const FloatVertex> run, unsigned char* out, Bounds& chunk) const override;
  void records(const Bounds& chunk, std::span<const unsigned char> bytes) override;
  Bounds bounds;

 private:
  ByteStream* out_;  // null: bounds only
  bool uvs_;
};

// The corners of lattice quad (i, j) as the index pass writes them: the indices of samples
// a = (i, j), b = (i + 1, j), c = (i + 1, j + 1), d = (i, j + 1), counter-clockwise like the face.
struct QuadCorners {
  std::uint64_t a, b, c, d;
  // The corners `quads` quads further along a run whose a and b step by below_step and c and
  // d by above_step (modulo 2^64).
  QuadCorners stepped(std::uint64_t quads, std::uint64_t below_step, std::uint64_t above_step) const {
    return {a + quads * below_step, b + quads * below_step, c + quads * above_step, d + quads * above_step};
  }
};

// Encodes quads [begin, end) of a row of n lattice quads, between index rows `below` and
// `above`, at p, a fixed number of bytes each; returns the end. Called on any thread.
using QuadRowEncoder = unsigned char* (*)(unsigned char* p, const LatticeNumbering::IndexRow& below,
                                          const LatticeNumbering::IndexRow& above, int n, int begin, int end);

// A QuadRowEncoder made of put_run(p, q, below_step, above_step, count), which encodes `count`
// quads at p and returns the end: the first with corners q, each next one with a and b greater
// by below_step and c and d by above_step (modulo 2^64). A row is three such runs: its first
// and its last quad, which touch the row's ends, each alone, and the quads between, which step
// evenly. put_run is inlined into each, so that a quad alone costs no loop.
template <auto put_run>
unsigned char* encode_quad_row(unsigned char* p, const LatticeNumbering::IndexRow& below,
                               const LatticeNumbering::IndexRow& above, int n, int begin, int end) {
  const std::uint64_t lo = below.step, hi = above.step;
  if (n == 1) return begin < end ? put_run(p, {below.start, below.end, above.end, above.start}, lo, hi, 1) : p;
  if (begin == 0) p = put_run(p, {below.start, below.inner, above.inner, above.start}, lo, hi, 1);
  const int run_begin = std::max(begin, 1), run_end = std::min(end, n - 1);
  if (run_begin < run_end) {
    const auto i = static_cast<std::uint64_t>(run_begin - 1);
    const std::uint64_t a = below.inner + i * lo, d = above.inner + i * hi;
    p = put_run(p, {a, a + lo, d + hi, d}, lo, hi, run_end - run_begin);
  }
  if (end == n) {
    const auto i = static_cast<std::uint64_t>(n - 2);
    p = put_run(p, {below.inner + i * lo, below.end, above.end, above.inner + i * hi}, lo, hi, 1);
  }
  return p;
}

// The lattice quads of the numbering's range, a row at a time as encode_row puts them,
// quad_bytes each: the index passes of every binary format. With threads > 1, blocks of rows
// are encoded in parallel and written in order: the same bytes.
void write_quad_rows(const LatticeNumbering& numbering, std::size_t quad_bytes, QuadRowEncoder encode_row,
                     ByteStream& out, const std::function<bool()>& cancelled, int threads);

// The index pass: the two counter-clockwise triangles (a, b, c), (a, c, d) of every lattice
// quad, as little-endian indices of `index_bytes` (2 or 4) each. With threads > 1, blocks are
// encoded in parallel and written in order: the same bytes.
void write_triangle_indices(const LatticeNumbering& numbering, int index_bytes, ByteStream& out,
                            const std::function<bool()>& cancelled, int threads);

}  // namespace fdtess
