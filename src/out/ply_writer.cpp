#include "out/ply_writer.h"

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
  void encode_records(std::span<const FloatVertex> run, unsigned char* out) const override {
    encode_vertex_records(run, uvs_, out);
  }
  void records(std::span<const FloatVertex>, std::span<const unsigned char> bytes) override {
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
  // One loop per face layout: tested per quad, the choice keeps the stores apart.
  const auto put_quads = [](unsigned char* p, const std::uint64_t* lo, const std::uint64_t* hi, int n) {
    for (int i = 0; i < n; ++i) p = put_face(p, {lo[i], lo[i + 1], hi[i + 1], hi[i]});
    return p;
  };
  const auto put_triangles = [](unsigned char* p, const std::uint64_t* lo, const std::uint64_t* hi, int n) {
    for (int i = 0; i < n; ++i) {
      p = put_face(p, {lo[i], lo[i + 1], hi[i + 1]});
      p = put_face(p, {lo[i], hi[i + 1], hi[i]});
    }
    return p;
  };
  if (triangles)
    write_quad_rows(numbering, 2 * (1 + 3 * 4), put_triangles, out, cancelled, threads);
  else
    write_quad_rows(numbering, 1 + 4 * 4, put_quads, out, cancelled, threads);
}

WriteResult write_ply(const Tessellator& tessellator, const WriteOptions& options) {
  const LatticeNumbering numbering(tessellator.welding_mesh(), tessellator.lattice_size());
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
