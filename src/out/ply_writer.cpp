#include "out/ply_writer.h"

#include <string>
#include <vector>

#include "fdtess/version.h"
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
  PlyVertexWriter(OutputFile& out, bool uvs) : out_(out), uvs_(uvs) {}
  void vertices(std::span<const FloatVertex> run) override {
    const std::size_t stride = vertex_bytes(uvs_);
    bytes_.resize(run.size() * stride);
    for (std::size_t k = 0; k < run.size(); ++k) store_vertex_le(bytes_.data() + stride * k, run[k], uvs_);
    out_.write(bytes_.data(), bytes_.size());
  }

 private:
  OutputFile& out_;
  bool uvs_;
  std::vector<unsigned char> bytes_;
};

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

WriteResult write_ply(const Tessellator& tessellator, const WriteOptions& options) {
  const LatticeNumbering numbering(tessellator.welding_mesh(), tessellator.lattice_size());
  const bool uvs = tessellator.has_uvs();
  if (numbering.vertex_count() > kMaxPlyVertices)
    throw UsageError("the output has " + std::to_string(numbering.vertex_count()) +
                     " vertices, more than PLY's 32-bit indices can name: use a lower depth, or .obj");
  const std::uint64_t quads = numbering.triangle_count() / 2;
  OutputFile out(options.path);
  out.write(ply_header(numbering.vertex_count(), options.triangles ? 2 * quads : quads, uvs));
  PlyVertexWriter vertices(out, uvs);
  WorkMeter meter(options, vertex_pass_faces(numbering) + numbering.range().size());
  run_vertex_pass(tessellator, numbering, vertices, meter.options().cancelled);

  constexpr std::size_t kChunk = 1 << 16;
  std::vector<unsigned char> chunk(kChunk + 2 * 13);
  std::size_t used = 0;
  auto face = [&](std::initializer_list<std::uint64_t> corners) {
    chunk[used++] = static_cast<unsigned char>(corners.size());
    for (std::uint64_t c : corners) {
      store_le32(chunk.data() + used, static_cast<std::uint32_t>(c));
      used += 4;
    }
  };
  for_each_quad(numbering, meter.options().cancelled,
                [&](std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
                  if (options.triangles) {
                    face({a, b, c});
                    face({a, c, d});
                  } else {
                    face({a, b, c, d});
                  }
                  if (used >= kChunk) {
                    out.write(chunk.data(), used);
                    used = 0;
                  }
                });
  out.write(chunk.data(), used);
  meter.finish();
  out.commit();
  WriteResult result;
  result.vertices = numbering.vertex_count();
  result.triangles = numbering.triangle_count();
  result.bytes = out.size();
  return result;
}

}  // namespace fdtess
