#include "out/mesh_writer.h"

#include <cctype>
#include <cstdio>
#include <filesystem>

#include "out/draco_writer.h"
#include "out/gltf_writer.h"
#include "out/lattice_numbering.h"
#include "out/obj_writer.h"
#include "out/output_file.h"
#include "out/ply_writer.h"
#include "util/error.h"

namespace fdtess {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::optional<OutputFormat> format_named(const std::string& name) {
  const std::string s = lower(name);
  if (s == "glb") return OutputFormat::kGlb;
  if (s == "gltf") return OutputFormat::kGltf;
  if (s == "obj") return OutputFormat::kObj;
  if (s == "ply") return OutputFormat::kPly;
  return std::nullopt;
}

std::uint64_t decimal_digits(std::uint64_t n) {
  std::uint64_t digits = 1;
  for (; n >= 10; n /= 10) ++digits;
  return digits;
}

// OBJ at its longest: every float as "-1.23456789e-38" (shortest round-trip text of a float is
// at most 15 characters), every index with as many digits as the largest.
std::uint64_t obj_bytes_bound(std::uint64_t vertices, std::uint64_t quads, bool triangles, bool uvs) {
  constexpr std::uint64_t kFloat = 15, kHeader = 128;
  const std::uint64_t vertex_lines = (1 + 3 * (1 + kFloat) + 1) + (2 + 3 * (1 + kFloat) + 1) +
                                     (uvs ? 2 + 2 * (1 + kFloat) + 1 : 0);
  const std::uint64_t corner = 1 + (uvs ? 3 : 2) * decimal_digits(vertices) + 2;
  const std::uint64_t faces = triangles ? 2 * quads * (2 + 3 * corner) : quads * (2 + 4 * corner);
  return kHeader + vertices * vertex_lines + faces;
}

std::uint64_t ply_bytes(std::uint64_t vertices, std::uint64_t quads, bool triangles, bool uvs) {
  constexpr std::uint64_t kHeader = 512;  // an upper bound of the fixed text header
  return kHeader + (uvs ? 32 : 24) * vertices + (triangles ? 2 * quads * (1 + 12) : quads * (1 + 16));
}

std::string gib(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GiB", static_cast<double>(bytes) / (1ull << 30));
  return text;
}

}  // namespace

OutputFormat parse_output_format(const std::string& name) {
  if (const auto f = format_named(name)) return *f;
  throw UsageError("unknown output format '" + name + "' (glb, gltf, obj or ply)");
}

std::optional<OutputFormat> output_format_from_path(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext.size() < 2) return std::nullopt;
  return format_named(ext.substr(1));
}

const char* output_format_name(OutputFormat format) {
  switch (format) {
    case OutputFormat::kGlb: return "glb";
    case OutputFormat::kGltf: return "gltf";
    case OutputFormat::kObj: return "obj";
    case OutputFormat::kPly: return "ply";
  }
  return "?";
}

// Draco at its largest: the quantized attributes stored raw and every triangle as three
// 32-bit indices (its entropy coding only shrinks them; measured outputs are 5x to 100x
// smaller), plus the JSON and chunk framing.
std::uint64_t draco_bytes_bound(std::uint64_t vertices, std::uint64_t triangles,
                                const DracoOptions& draco, bool uvs) {
  constexpr std::uint64_t kFraming = 64 << 10;
  const std::uint64_t bits = 3 * static_cast<std::uint64_t>(draco.position_bits) +
                             2 * static_cast<std::uint64_t>(draco.normal_bits) +
                             (uvs ? 2 * static_cast<std::uint64_t>(draco.uv_bits) : 0);
  return kFraming + vertices * ((bits + 7) / 8) + triangles * 12;
}

namespace {

// predicted_output_bytes from the tessellation's numbering.
std::uint64_t output_bytes(const Tessellator& tessellator, const LatticeNumbering& numbering,
                           const WriteOptions& options) {
  const bool gltf = options.format == OutputFormat::kGlb || options.format == OutputFormat::kGltf;
  const bool uvs = tessellator.has_uvs();
  if (gltf && !options.draco) return predicted_glb_bytes(numbering, uvs);
  if (gltf)
    return draco_bytes_bound(numbering.vertex_count(), numbering.triangle_count(), *options.draco, uvs);
  const std::uint64_t quads = numbering.triangle_count() / 2;
  return options.format == OutputFormat::kObj
             ? obj_bytes_bound(numbering.vertex_count(), quads, options.triangles, uvs)
             : ply_bytes(numbering.vertex_count(), quads, options.triangles, uvs);
}

}  // namespace

std::uint64_t predicted_output_bytes(const Tessellator& tessellator, const WriteOptions& options) {
  return output_bytes(tessellator, LatticeNumbering(tessellator.welding_mesh(), tessellator.lattice_size()),
                      options);
}

WriteResult write_tessellation(const Tessellator& tessellator, const WriteOptions& options) {
  // One numbering for the prediction and the writer, not one each: numbering 200k faces takes
  // 35M instructions, serially. The .gltf writer numbers parts of its own past its buffer limit,
  // the Draco writer its chunks.
  const LatticeNumbering numbering(tessellator.welding_mesh(), tessellator.lattice_size());
  const std::uint64_t predicted = output_bytes(tessellator, numbering, options);
  if (predicted > options.max_output_bytes)
    throw UsageError(OutputFile::name_of(options.path) + ": the output would be " + std::to_string(predicted) + " bytes (" +
                     gib(predicted) + ", predicted from the topology), over the limit of " +
                     std::to_string(options.max_output_bytes) +
                     " bytes: use a lower depth, or raise --max-output-bytes");
  if (options.draco) {
    if (options.format == OutputFormat::kGlb) return write_draco_glb(tessellator, options);
    if (options.format == OutputFormat::kGltf) return write_draco_gltf(tessellator, options);
    throw UsageError("Draco compression is for glb and gltf output");
  }
  switch (options.format) {
    case OutputFormat::kGlb: return write_glb(tessellator, numbering, options);
    case OutputFormat::kGltf: return write_gltf(tessellator, numbering, options);
    case OutputFormat::kObj: return write_obj(tessellator, numbering, options);
    case OutputFormat::kPly: return write_ply(tessellator, numbering, options);
  }
  throw std::logic_error("unknown output format");
}

}  // namespace fdtess
