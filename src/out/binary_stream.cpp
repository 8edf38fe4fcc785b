#include "out/binary_stream.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <stdexcept>

#include "util/cache_line.h"
#include "util/cpu_features.h"
#include "util/ordered_pipeline.h"

#if FDTESS_X86_SIMD
#include <immintrin.h>
#endif

namespace fdtess {

void Base64Stream::write(const void* data, std::size_t bytes) {
  encode_extended();
  encode(static_cast<const unsigned char*>(data), bytes);
}

unsigned char* Base64Stream::extend(std::size_t bytes) {
  // ByteStream's limit, held here as the file holds it, so that a writer is right on both.
  if (bytes > OutputFile::kBufferBytes) throw std::logic_error("Base64Stream::extend past the buffer");
  encode_extended();
  // Not a resized vector: that would zero every byte before the caller writes it.
  if (!extended_) extended_ = std::make_unique_for_overwrite<unsigned char[]>(OutputFile::kBufferBytes);
  extended_bytes_ = bytes;
  return extended_.get();
}

void Base64Stream::finish() {
  encode_extended();
  if (held_) emit(held_);
}

void Base64Stream::encode_extended() {
  encode(extended_.get(), extended_bytes_);
  extended_bytes_ = 0;
}

namespace {

constexpr char kBase64Alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// The two characters of every 12 bits: a triple of bytes is two lookups.
constexpr std::array<std::array<char, 2>, 4096> base64_pairs() {
  std::array<std::array<char, 2>, 4096> t{};
  for (int v = 0; v < 4096; ++v) t[v] = {kBase64Alphabet[v >> 6], kBase64Alphabet[v & 63]};
  return t;
}
constexpr std::array<std::array<char, 2>, 4096> kBase64Pairs = base64_pairs();

// `triples` whole triples of bytes from p as 4 characters each at out. Two triples at a time
// from one 8-byte load while 8 bytes remain (4 instructions a byte instead of 6).
void encode_triples(const unsigned char* p, std::size_t triples, unsigned char* out) {
  std::size_t t = 0;
  for (; t + 3 <= triples; t += 2, p += 6, out += 8) {  // reads p[0..7]: within the 3 triples
    std::uint64_t w;
    std::memcpy(&w, p, 8);
    if constexpr (std::endian::native == std::endian::little) w = __builtin_bswap64(w);
    std::memcpy(out, kBase64Pairs[(w >> 52) & 4095].data(), 2);
    std::memcpy(out + 2, kBase64Pairs[(w >> 40) & 4095].data(), 2);
    std::memcpy(out + 4, kBase64Pairs[(w >> 28) & 4095].data(), 2);
    std::memcpy(out + 6, kBase64Pairs[(w >> 16) & 4095].data(), 2);
  }
  for (; t < triples; ++t, p += 3, out += 4) {
    const std::uint32_t v = (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
    std::memcpy(out, kBase64Pairs[v >> 12].data(), 2);
    std::memcpy(out + 2, kBase64Pairs[v & 4095].data(), 2);
  }
}

}  // namespace

void Base64Stream::encode(const unsigned char* p, std::size_t bytes) {
  if (held_) {  // the triple a write before began
    for (; held_ < 3 && bytes; --bytes) carry_[held_++] = *p++;
    if (held_ < 3) return;
    encode_triples(carry_, 1, out_.extend(4));
    held_ = 0;
  }
  // Whole triples straight into the file's buffer, a piece at a time: a write(4) per triple
  // cost 30 instructions a byte.
  constexpr std::size_t kPieceTriples = OutputFile::kBufferBytes / 4;
  while (bytes >= 3) {
    const std::size_t triples = std::min(bytes / 3, kPieceTriples);
    encode_triples(p, triples, out_.extend(4 * triples));
    p += 3 * triples;
    bytes -= 3 * triples;
  }
  for (; bytes; --bytes) carry_[held_++] = *p++;
}

// The last, partial triple of n < 3 bytes, padded with "=".
void Base64Stream::emit(int n) {
  for (int k = n; k < 3; ++k) carry_[k] = 0;
  const std::uint32_t v = (std::uint32_t(carry_[0]) << 16) | (std::uint32_t(carry_[1]) << 8) | carry_[2];
  char text[4] = {kBase64Alphabet[(v >> 18) & 63], kBase64Alphabet[(v >> 12) & 63],
                  n > 1 ? kBase64Alphabet[(v >> 6) & 63] : '=', n > 2 ? kBase64Alphabet[v & 63] : '='};
  out_.write(text, 4);
  held_ = 0;
}

namespace {

#if FDTESS_X86_SIMD
// Records without texture coordinates, each but the last copied as its whole FloatVertex in
// one 32-byte move: the last 8 bytes (the texture coordinate) fall on the next record, which
// overwrites them. Little-endian, as x86 is. A third of the instructions of a 16- and an
// 8-byte copy per vertex. With `bounds`, Bounds::add of the run from the same loads: the same
// min and max as add_to_bounds (vertex_stream.cpp), since minps gives (v < lo ? v : lo) and
// maxps (v > hi ? v : hi).
template <bool kBounds>
__attribute__((target("avx2"))) void encode_records_by_overlap(std::span<const FloatVertex> run, unsigned char* p,
                                                               Bounds* bounds) {
  alignas(32) float lanes_lo[8], lanes_hi[8];
  __m256 lo, hi;
  if constexpr (kBounds) {
    bounds->to_lanes(lanes_lo, lanes_hi);
    lo = _mm256_load_ps(lanes_lo);
    hi = _mm256_load_ps(lanes_hi);
  }
  const FloatVertex* vertex = run.data();
  const FloatVertex* const last = vertex + run.size() - 1;
#pragma GCC unroll 4
  for (; vertex != last; ++vertex, p += kVertexBytes) {
    const __m256 v = _mm256_loadu_ps(reinterpret_cast<const float*>(vertex));
    if constexpr (kBounds) {
      lo = _mm256_min_ps(v, lo);
      hi = _mm256_max_ps(v, hi);
    }
    _mm256_storeu_ps(reinterpret_cast<float*>(p), v);
  }
  store_vertex_le(p, *last, false);
  if constexpr (kBounds) {
    const __m256 v = _mm256_loadu_ps(reinterpret_cast<const float*>(last));
    lo = _mm256_min_ps(v, lo);
    hi = _mm256_max_ps(v, hi);
    _mm256_store_ps(lanes_lo, lo);
    _mm256_store_ps(lanes_hi, hi);
    bounds->from_lanes(lanes_lo, lanes_hi);
  }
}
#endif

}  // namespace

void encode_vertex_records(std::span<const FloatVertex> run, bool uvs, unsigned char* p) {
#if FDTESS_X86_SIMD
  if (!uvs && !run.empty() && has_avx2()) return encode_records_by_overlap<false>(run, p, nullptr);
#endif
  // One loop per record layout: a layout tested per vertex keeps the stores apart (about twice
  // the instructions per vertex).
  if (uvs) {
    for (const FloatVertex& v : run) {
      store_vertex_le(p, v, true);
      p += kVertexUvBytes;
    }
  } else {
    for (const FloatVertex& v : run) {
      store_vertex_le(p, v, false);
      p += kVertexBytes;
    }
  }
}

void write_vertex_records(ByteStream& out, std::span<const FloatVertex> run, bool uvs) {
  // Captured by value: the byte stores may alias anything read through a reference.
  extend_in_pieces(out, run.size(), vertex_bytes(uvs), [run, uvs](unsigned char* p, std::size_t begin, std::size_t end) {
    encode_vertex_records(run.subspan(begin, end - begin), uvs, p);
  });
}

void BinaryVertexWriter::vertices(std::span<const FloatVertex> run) {
  if (!out_) return bounds.add(run);
  // Encoded piece by piece in place, as the workers of a parallel pass encode a chunk; bounds
  // added piece by piece are those of the whole run. Captured by value: the byte stores may
  // alias anything read through a reference.
  const BinaryVertexWriter* writer = this;
  Bounds* b = &bounds;
  extend_in_pieces(*out_, run.size(), vertex_bytes(uvs_), [run, writer, b](unsigned char* p, std::size_t begin, std::size_t end) {
    writer->encode_records(run.subspan(begin, end - begin), p, *b);
  });
}

void BinaryVertexWriter::encode_records(std::span<const FloatVertex> run, unsigned char* out, Bounds& chunk) const {
#if FDTESS_X86_SIMD
  if (!uvs_ && !run.empty() && has_avx2()) return encode_records_by_overlap<true>(run, out, &chunk);
#endif
  encode_vertex_records(run, uvs_, out);
  chunk.add(run);
}

void BinaryVertexWriter::records(const Bounds& chunk, std::span<const unsigned char> bytes) {
  bounds.add(chunk);
  out_->write(bytes.data(), bytes.size());
}

namespace {

// The triangles (a, b, c), (a, c, d) of one quad at p, index by index.
template <class Index>
unsigned char* put_triangles(unsigned char* p, const QuadCorners& q) {
  for (const std::uint64_t v : {q.a, q.b, q.c, q.a, q.c, q.d}) {
    if constexpr (sizeof(Index) == 2)
      store_le16(p, static_cast<Index>(v));
    else
      store_le32(p, static_cast<Index>(v));
    p += sizeof(Index);
  }
  return p;
}

// GCC and Clang generic vectors: 16 bytes of indices, one register.
template <class Index>
struct IndexVector;
template <>
struct IndexVector<std::uint16_t> {
  typedef std::uint16_t type __attribute__((vector_size(16)));
};
template <>
struct IndexVector<std::uint32_t> {
  typedef std::uint32_t type __attribute__((vector_size(16)));
};

// The triangles of a run of quads (encode_quad_row's put_run). On a little-endian host, groups of quads
// whose indices fill three vectors exactly (two quads of 32-bit indices, four of 16-bit) are
// written as three stores, each vector stepping by a constant from one group to the next; the
// rest quad by quad.
template <class Index>
unsigned char* put_triangle_run(unsigned char* p, QuadCorners q, std::uint64_t below_step, std::uint64_t above_step,
                                int count) {
  if constexpr (std::endian::native == std::endian::little) {
    using Vector = typename IndexVector<Index>::type;
    constexpr int kGroupQuads = 16 / (2 * sizeof(Index));
    constexpr int kGroupLanes = 6 * kGroupQuads;  // = three vectors
    if (count >= kGroupQuads) {
      const std::uint64_t corner[6] = {q.a, q.b, q.c, q.a, q.c, q.d};
      const std::uint64_t step[6] = {below_step, below_step, above_step, below_step, above_step, above_step};
      Index lanes[kGroupLanes], steps[kGroupLanes];
      for (int l = 0; l < kGroupLanes; ++l) {
        lanes[l] = static_cast<Index>(corner[l % 6] + static_cast<std::uint64_t>(l / 6) * step[l % 6]);
        steps[l] = static_cast<Index>(kGroupQuads * step[l % 6]);
      }
      // Three named vectors rather than an array, so that they stay in registers.
      Vector v0, v1, v2, d0, d1, d2;
      std::memcpy(&v0, lanes, 16);
      std::memcpy(&v1, lanes + kGroupLanes / 3, 16);
      std::memcpy(&v2, lanes + 2 * kGroupLanes / 3, 16);
      std::memcpy(&d0, steps, 16);
      std::memcpy(&d1, steps + kGroupLanes / 3, 16);
      std::memcpy(&d2, steps + 2 * kGroupLanes / 3, 16);
      const int groups = count / kGroupQuads;
#pragma GCC unroll 2
      for (int g = 0; g < groups; ++g) {
        std::memcpy(p, &v0, 16);
        std::memcpy(p + 16, &v1, 16);
        std::memcpy(p + 32, &v2, 16);
        v0 += d0;
        v1 += d1;
        v2 += d2;
        p += 48;
      }
      q = q.stepped(static_cast<std::uint64_t>(groups) * kGroupQuads, below_step, above_step);
      count -= groups * kGroupQuads;
    }
  }
  for (int k = 0; k < count; ++k) {
    p = put_triangles<Index>(p, q);
    q = q.stepped(1, below_step, above_step);
  }
  return p;
}

// The pass on one thread, a row at a time straight into the stream (a row longer than the
// output's buffer, not at the supported depths, in pieces).
void write_quad_rows_serially(const LatticeNumbering& numbering, std::size_t quad_bytes, QuadRowEncoder encode_row,
                              ByteStream& out, const std::function<bool()>& cancelled) {
  const int n = numbering.size();
  const FaceRange range = numbering.range();
  for (std::uint32_t f = range.first; f < range.last; ++f) {
    check_cancelled(cancelled);
    for_each_index_row(numbering, f, 0, n,
                       [&](const LatticeNumbering::IndexRow& below, const LatticeNumbering::IndexRow& above) {
                         extend_in_pieces(out, static_cast<std::size_t>(n), quad_bytes,
                                          [&](unsigned char* p, std::size_t begin, std::size_t end) {
                                            encode_row(p, below, above, n, static_cast<int>(begin),
                                                            static_cast<int>(end));
                                          });
                       });
  }
}

// A block of the pass: rows of consecutive faces, encoded on a worker thread.
struct QuadBlock {
  struct Rows {
    std::uint32_t face;
    int begin, end;
  };
  CacheLineVector<Rows> rows;
  CacheLineVector<unsigned char> bytes;
  int faces_begun = 0;
};

// The pass on `threads` threads: blocks of about kBlockQuads quads are encoded in parallel and
// written in order, so the bytes are those of the serial pass. Blocks of at most about 400 KiB
// stay in a core's cache until written, and are large enough to be written without a copy
// (OutputFile::kDirectBytes).
void write_quad_rows_in_parallel(const LatticeNumbering& numbering, std::size_t quad_bytes,
                                 QuadRowEncoder encode_row, ByteStream& out,
                                 const std::function<bool()>& cancelled, int threads) {
  constexpr std::size_t kBlockQuads = std::size_t{1} << 14;
  const int n = numbering.size();
  const std::size_t rows_per_block = std::max<std::size_t>(1, kBlockQuads / static_cast<std::size_t>(n));
  std::uint32_t face = numbering.range().first;
  int row = 0;
  ordered_pipeline<QuadBlock>(
      threads,
      [&](QuadBlock& block) {
        block.rows.clear();
        block.faces_begun = 0;
        std::size_t rows = 0;
        while (face < numbering.range().last && rows < rows_per_block) {
          if (numbering.is_hole(face)) {  // no quads, but a face of the count all the same
            ++block.faces_begun;
            ++face;
            continue;
          }
          const int take = static_cast<int>(std::min<std::size_t>(rows_per_block - rows, static_cast<std::size_t>(n - row)));
          block.rows.push_back({face, row, row + take});
          if (row == 0) ++block.faces_begun;
          rows += static_cast<std::size_t>(take);
          row += take;
          if (row == n) {
            row = 0;
            ++face;
          }
        }
        return !block.rows.empty() || block.faces_begun > 0;
      },
      [&](QuadBlock& block) {
        std::size_t rows = 0;
        for (const QuadBlock::Rows& r : block.rows) rows += static_cast<std::size_t>(r.end - r.begin);
        block.bytes.resize(rows * static_cast<std::size_t>(n) * quad_bytes);
        unsigned char* p = block.bytes.data();
        for (const QuadBlock::Rows& r : block.rows)
          for_each_index_row(numbering, r.face, r.begin, r.end,
                             [&](const LatticeNumbering::IndexRow& below, const LatticeNumbering::IndexRow& above) {
                               p = encode_row(p, below, above, n, 0, n);
                             });
      },
      [&](QuadBlock& block) {
        for (int f = 0; f < block.faces_begun; ++f) check_cancelled(cancelled);
        out.write(block.bytes.data(), block.bytes.size());
      });
}

}  // namespace

void write_quad_rows(const LatticeNumbering& numbering, std::size_t quad_bytes, QuadRowEncoder encode_row,
                     ByteStream& out, const std::function<bool()>& cancelled, int threads) {
  if (threads > 1)
    write_quad_rows_in_parallel(numbering, quad_bytes, encode_row, out, cancelled, threads);
  else
    write_quad_rows_serially(numbering, quad_bytes, encode_row, out, cancelled);
}

void write_triangle_indices(const LatticeNumbering& numbering, int index_bytes, ByteStream& out,
                            const std::function<bool()>& cancelled, int threads) {
  const std::size_t quad_bytes = std::size_t{6} * static_cast<std::size_t>(index_bytes);
  if (index_bytes == 2)
    write_quad_rows(numbering, quad_bytes, encode_quad_row<put_triangle_run<std::uint16_t>>, out, cancelled, threads);
  else
    write_quad_rows(numbering, quad_bytes, encode_quad_row<put_triangle_run<std::uint32_t>>, out, cancelled, threads);
}

}  // namespace fdtess
