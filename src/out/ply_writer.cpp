#include "out/ply_writer.h"

#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "fdtess/version.h"
#include "out/binary_stream.h"
#include "out/lattice_numbering.h"
#include "out/output_file.h"
#include "out/vertex_stream.h"
#include "util/error.h"

namespace fdtess {
namespace {

// The face list's `uint` indices name at most 2^32 vertices.
constexpr std::uint64_t kMaxPlyVertices = std::uint64_t{1} << 32;

class PlyVertexWriter : public VertexWriter {
 public:
  PlyVertexWriter(ByteStream& out, bool uvs) : out_(out), uvs_(uvs) {}
  void vertices(std::span<const FloatVertex> run) override { write_vertex_records(out_, run, uvs_); }
  std::size_t record_bytes() const override { return vertex_bytes(uvs_); }
  void encode_records(std::span<const FloatVertex> run, unsigned char* out, Bounds&) const override {
    encode_vertex_records(run, uvs_, out);  // PLY has no bounds to keep
  }
  void records(const Bounds&, std::span<const unsigned char> bytes) override {
    out_.write(bytes.data(), bytes.size());
  }

 private:
  ByteStream& out_;
  bool uvs_;
};

// One face of the face list: the corner count, then the corners as little-endian uints.
unsigned char* put_face(unsigned char* p, std::initializer_list<std::uint64_t> corners) {
  *p++ = static_cast<unsigned char>(corners.size());
  for (const std::uint64_t c : corners) {
    store_le32(p, static_cast<std::uint32_t>(c));
    p += 4;
  }
  return p;
}

constexpr std::size_t kQuadFaceBytes = 1 + 4 * 4, kTriangleFacesBytes = 2 * (1 + 3 * 4);

// GCC and Clang generic vectors: four indices, one register.
typedef std::uint32_t Indices4 __attribute__((vector_size(16)));

// A run of quads as quad faces (encode_quad_row's put_run). On a little-endian host each face is its count
// and one 16-byte store of its corners, which step by a constant vector from face to face.
unsigned char* put_quad_faces(unsigned char* p, QuadCorners q, std::uint64_t below_step, std::uint64_t above_step,
                              int count) {
  if constexpr (std::endian::native == std::endian::little) {
    const auto lo = static_cast<std::uint32_t>(below_step), hi = static_cast<std::uint32_t>(above_step);
    Indices4 corners = {static_cast<std::uint32_t>(q.a), static_cast<std::uint32_t>(q.b),
                        static_cast<std::uint32_t>(q.c), static_cast<std::uint32_t>(q.d)};
    const Indices4 step = {lo, lo, hi, hi};
#pragma GCC unroll 4
    for (int k = 0; k < count; ++k) {
      p[0] = 4;
      std::memcpy(p + 1, &corners, sizeof corners);
      corners += step;
      p += kQuadFaceBytes;
    }
    return p;
  }
  for (int k = 0; k < count; ++k) {
    p = put_face(p, {q.a, q.b, q.c, q.d});
    q = q.stepped(1, below_step, above_step);
  }
  return p;
}

// A run of quads as two triangle faces each, (a, b, c) and (a, c, d) (encode_quad_row's put_run). On a
// little-endian host each face is its count and a 16-byte store of its corners whose last lane
// spills into the next face, overwritten when that face is written; the run's last quad has
// exact stores.
unsigned char* put_triangle_faces(unsigned char* p, QuadCorners q, std::uint64_t below_step,
                                  std::uint64_t above_step, int count) {
  if constexpr (std::endian::native == std::endian::little) {
    const auto lo = static_cast<std::uint32_t>(below_step), hi = static_cast<std::uint32_t>(above_step);
    const auto a = static_cast<std::uint32_t>(q.a), b = static_cast<std::uint32_t>(q.b);
    const auto c = static_cast<std::uint32_t>(q.c), d = static_cast<std::uint32_t>(q.d);
    Indices4 first = {a, b, c, 0}, second = {a, c, d, 0};
    const Indices4 first_step = {lo, lo, hi, 0}, second_step = {lo, hi, hi, 0};
    for (int k = 0; k + 1 < count; ++k) {
      p[0] = 3;
      std::memcpy(p + 1, &first, sizeof first);
      p[13] = 3;
      std::memcpy(p + 14, &second, sizeof second);
      first += first_step;
      second += second_step;
      p += kTriangleFacesBytes;
    }
    if (count > 0) {
      p[0] = 3;
      std::memcpy(p + 1, &first, 12);
      p[13] = 3;
      std::memcpy(p + 14, &second, 12);
      p += kTriangleFacesBytes;
    }
    return p;
  }
  for (int k = 0; k < count; ++k) {
    p = put_face(p, {q.a, q.b, q.c});
    p = put_face(p, {q.a, q.c, q.d});
    q = q.stepped(1, below_step, above_step);
  }
  return p;
}

std::string ply_header(std::uint64_t vertices, std::uint64_t faces, bool uvs) {
  return std::string("ply\nformat binary_little_endian 1.0\ncomment fdtess ") + kVersion +
         "\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z"
         "\nproperty float nx\nproperty float ny\nproperty float nz" +
         (uvs ? "\nproperty float s\nproperty float t" : "") +
         "\nelement face " + std::to_string(faces) +
         "\nproperty list uchar uint vertex_indices\nend_header\n";
}

}  // namespace

void write_ply_faces(const LatticeNumbering& numbering, bool triangles, ByteStream& out,
                     const std::function<bool()>& cancelled, int threads) {
  if (triangles)
    write_quad_rows(numbering, kTriangleFacesBytes, encode_quad_row<put_triangle_faces>, out, cancelled, threads);
  else
    write_quad_rows(numbering, kQuadFaceBytes, encode_quad_row<put_quad_faces>, out, cancelled, threads);
}

WriteResult write_ply(const Tessellator& tessellator, const WriteOptions& options) {
  return write_ply(tessellator, LatticeNumbering(tessellator.welding_mesh(), tessellator.lattice_size()), options);
}

WriteResult write_ply(const Tessellator& tessellator, const LatticeNumbering& numbering,
                      const WriteOptions& options) {
  const bool uvs = tessellator.has_uvs();
  if (numbering.vertex_count() > kMaxPlyVertices)
    throw UsageError("the output has " + std::to_string(numbering.vertex_count()) +
                     " vertices, more than PLY's 32-bit indices can name: use a lower depth, or .obj");
  const std::uint64_t quads = numbering.triangle_count() / 2;
  OutputFile out(options.path);
  out.write(ply_header(numbering.vertex_count(), options.triangles ? 2 * quads : quads, uvs));
  FileStream stream(out);
  PlyVertexWriter vertices(stream, uvs);
  WorkMeter meter(options, vertex_pass_faces(numbering) + numbering.range().size());
  run_vertex_pass(tessellator, numbering, vertices, meter.options().cancelled);
  write_ply_faces(numbering, options.triangles, stream, meter.options().cancelled, tessellator.threads());
  meter.finish();
  out.commit();
  WriteResult result;
  result.vertices = numbering.vertex_count();
  result.triangles = numbering.triangle_count();
  result.bytes = out.size();
  return result;
}

}  // namespace fdtess
