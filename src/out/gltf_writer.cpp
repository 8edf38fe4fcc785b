#include "out/gltf_writer.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fdtess/version.h"
#include "out/binary_stream.h"
#include "out/float_text.h"
#include "out/glb_format.h"
#include "out/lattice_numbering.h"
#include "out/output_file.h"
#include "out/position_bounds.h"
#include "out/vertex_stream.h"
#include "util/error.h"
#include "util/percent_coding.h"

namespace fdtess {
namespace {

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

std::uint64_t pad4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

// One primitive: a range of faces welded by itself, with its two buffer views in one buffer.
// Accessors: POSITION, NORMAL, the indices, then TEXCOORD_0 when there are texture coordinates
// (interleaved after the normal, stride 32), so that without them the numbering is 3 a part.
struct Part {
  FaceRange faces;
  std::uint64_t vertices = 0, indices = 0;
  int index_bytes = 4;
  std::size_t buffer = 0;
  bool uvs = false;
  int accessors() const { return uvs ? 4 : 3; }
  std::uint64_t vertex_stride() const { return vertex_bytes(uvs); }
  std::uint64_t vertex_view_bytes() const { return vertex_stride() * vertices; }
  std::uint64_t index_view_bytes() const { return indices * static_cast<std::uint64_t>(index_bytes); }
  std::uint64_t data_bytes() const { return vertex_view_bytes() + index_view_bytes(); }
};

Part make_part(const LatticeNumbering& numbering, std::size_t buffer, bool uvs) {
  Part p;
  p.uvs = uvs;
  p.faces = numbering.range();
  p.vertices = numbering.vertex_count();
  p.indices = 3 * numbering.triangle_count();
  p.buffer = buffer;
  if (p.vertices > glb::kMaxUint32Vertices)
    throw UsageError("the output has " + std::to_string(p.vertices) +
                     " vertices, more than glTF's 32-bit indices can name: use a lower depth, or "
                     ".obj");
  p.index_bytes = p.vertices <= glb::kMaxUint16Vertices ? 2 : 4;
  return p;
}

// Appends every piece to `s` (one append each: no temporaries).
template <class... Pieces>
void append(std::string& s, const Pieces&... pieces) {
  (s.append(pieces), ...);
}

std::string bounds_text(const std::array<float, 3>& v) {
  std::string s;
  append(s, "[", float_text_fixed_width(v[0]), ",", float_text_fixed_width(v[1]), ",",
         float_text_fixed_width(v[2]), "]");
  return s;
}
const std::string kBoundsPlaceholder = bounds_text({0, 0, 0});

// The JSON up to and including `"buffers":[`; the caller writes the buffer objects. Where each
// part's "max" and "min" arrays start is stored in `bounds_at` (2 per part), so they can be
// filled in later: every number has a fixed width.
std::string json_head(const std::vector<Part>& parts, const std::vector<Bounds>* bounds,
                      std::vector<std::size_t>& bounds_at) {
  using std::to_string;
  std::string j;
  append(j, "{\"asset\":{\"generator\":\"fdtess ", kVersion,
         "\",\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
         "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[");
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const std::size_t a = parts[p].accessors() * p;
    append(j, p ? "," : "", "{\"attributes\":{\"NORMAL\":", to_string(a + 1),
           ",\"POSITION\":", to_string(a));
    if (parts[p].uvs) append(j, ",\"TEXCOORD_0\":", to_string(a + 3));
    append(j, "},\"indices\":", to_string(a + 2), ",\"mode\":", to_string(kTriangles), "}");
  }
  j += "]}],\"accessors\":[";
  bounds_at.clear();
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const Part& part = parts[p];
    const std::string view = to_string(2 * p), count = to_string(part.vertices);
    append(j, p ? "," : "", "{\"bufferView\":", view, ",\"byteOffset\":0,\"componentType\":",
           to_string(kFloat), ",\"count\":", count, ",\"type\":\"VEC3\",\"max\":");
    bounds_at.push_back(j.size());
    j += bounds ? bounds_text((*bounds)[p].max) : kBoundsPlaceholder;
    j += ",\"min\":";
    bounds_at.push_back(j.size());
    j += bounds ? bounds_text((*bounds)[p].min) : kBoundsPlaceholder;
    append(j, "},{\"bufferView\":", view, ",\"byteOffset\":12,\"componentType\":",
           to_string(kFloat), ",\"count\":", count, ",\"type\":\"VEC3\"}");
    append(j, ",{\"bufferView\":", to_string(2 * p + 1), ",\"byteOffset\":0,\"componentType\":",
           to_string(part.index_bytes == 2 ? kUnsignedShort : kUnsignedInt), ",\"count\":",
           to_string(part.indices), ",\"type\":\"SCALAR\"}");
    if (part.uvs)
      append(j, ",{\"bufferView\":", view, ",\"byteOffset\":", to_string(kVertexBytes),
             ",\"componentType\":", to_string(kFloat), ",\"count\":", count, ",\"type\":\"VEC2\"}");
  }
  j += "],\"bufferViews\":[";
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const Part& part = parts[p];
    const std::string buffer = to_string(part.buffer);
    append(j, p ? "," : "", "{\"buffer\":", buffer, ",\"byteOffset\":0,\"byteLength\":",
           to_string(part.vertex_view_bytes()), ",\"byteStride\":", to_string(part.vertex_stride()),
           ",\"target\":",
           to_string(kArrayBuffer), "},{\"buffer\":", buffer, ",\"byteOffset\":",
           to_string(part.vertex_view_bytes()), ",\"byteLength\":",
           to_string(part.index_view_bytes()), ",\"target\":", to_string(kElementArrayBuffer),
           "}");
  }
  j += "],\"buffers\":[";
  return j;
}

void write_part_data(const Tessellator& tessellator, const LatticeNumbering& numbering,
                     const Part& part, ByteStream& out, const std::function<bool()>& cancelled,
                     Bounds& bounds) {
  BinaryVertexWriter vertices(&out, part.uvs);
  run_vertex_pass(tessellator, numbering, vertices, cancelled);
  write_triangle_indices(numbering, part.index_bytes, out, cancelled, tessellator.threads());
  bounds = vertices.bounds;
}

struct GlbLayout {
  Part part;
  std::string json;  // with placeholder bounds
  std::vector<std::size_t> bounds_at;
  std::uint64_t json_chunk = 0, bin_chunk = 0, total = 0;
};

std::string glb_buffers(std::uint64_t bin_chunk) {
  std::string s;
  append(s, "{\"byteLength\":", std::to_string(bin_chunk), "}]}");
  return s;
}

GlbLayout glb_layout(const LatticeNumbering& numbering, bool uvs) {
  GlbLayout l;
  l.part = make_part(numbering, 0, uvs);
  l.bin_chunk = pad4(l.part.data_bytes());
  l.json = json_head({l.part}, nullptr, l.bounds_at);
  l.json += glb_buffers(l.bin_chunk);
  l.json_chunk = pad4(l.json.size());
  l.total = glb::kHeaderBytes + 2 * glb::kChunkHeaderBytes + l.json_chunk + l.bin_chunk;
  return l;
}

void write_header_words(OutputFile& out, std::initializer_list<std::uint32_t> words) {
  for (std::uint32_t w : words) {
    unsigned char b[4];
    store_le32(b, w);
    out.write(b, 4);
  }
}

}  // namespace

std::uint64_t predicted_glb_bytes(const Tessellator& tessellator) {
  return predicted_glb_bytes(LatticeNumbering(tessellator.welding_mesh(), tessellator.lattice_size()),
                             tessellator.has_uvs());
}

std::uint64_t predicted_glb_bytes(const LatticeNumbering& whole, bool uvs) {
  return glb_layout(whole, uvs).total;
}

WriteResult write_glb(const Tessellator& tessellator, const WriteOptions& options) {
  return write_glb(tessellator, LatticeNumbering(tessellator.welding_mesh(), tessellator.lattice_size()), options);
}

WriteResult write_glb(const Tessellator& tessellator, const LatticeNumbering& numbering,
                      const WriteOptions& options) {
  GlbLayout l = glb_layout(numbering, tessellator.has_uvs());
  if (l.total > kMaxGlbBytes)
    throw UsageError(OutputFile::name_of(options.path) + ": the GLB would be " + std::to_string(l.total) +
                     " bytes, past the format's 4 GiB limit: write .gltf (any size) or use a "
                     "lower depth");
  OutputFile out(options.path);
  WriteResult result;
  result.bounds_pass = !out.seekable();
  WorkMeter meter(options, (result.bounds_pass ? 2 : 1) * vertex_pass_faces(numbering) +
                               numbering.range().size());
  std::vector<Bounds> first_pass;
  if (result.bounds_pass) {
    first_pass.push_back(position_bounds(tessellator, numbering, meter.options().cancelled));
    std::vector<std::size_t> unused;
    l.json = json_head({l.part}, &first_pass, unused);
    l.json += glb_buffers(l.bin_chunk);
  }
  l.json.resize(l.json_chunk, ' ');

  write_header_words(out, {glb::kMagic, glb::kVersion, static_cast<std::uint32_t>(l.total),
                           static_cast<std::uint32_t>(l.json_chunk), glb::kChunkJson});
  out.write(l.json);
  write_header_words(out, {static_cast<std::uint32_t>(l.bin_chunk), glb::kChunkBin});
  FileStream stream(out);
  Bounds bounds;
  write_part_data(tessellator, numbering, l.part, stream, meter.options().cancelled, bounds);
  meter.finish();
  static const char kZeros[4] = {};
  out.write(kZeros, l.bin_chunk - l.part.data_bytes());

  if (out.size() != l.total) throw std::logic_error("GLB size differs from its layout");
  const std::uint64_t json_at = glb::kHeaderBytes + glb::kChunkHeaderBytes;
  if (result.bounds_pass) {
    if (bounds.min != first_pass[0].min || bounds.max != first_pass[0].max)
      throw std::logic_error("the two evaluation passes disagree on the bounds");
  } else {
    const std::string max = bounds_text(bounds.max), min = bounds_text(bounds.min);
    out.patch(json_at + l.bounds_at[0], max.data(), max.size());
    out.patch(json_at + l.bounds_at[1], min.data(), min.size());
  }
  out.commit();
  result.vertices = l.part.vertices;
  result.triangles = numbering.triangle_count();
  result.bytes = l.total;
  result.buffers = 1;
  return result;
}

GltfBinName gltf_bin_name(const std::string& gltf_path, std::size_t part) {
  namespace fs = std::filesystem;
  const fs::path path(gltf_path);
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string name = ext == ".gltf" ? path.stem().string() : path.filename().string();
  if (part) append(name, "-", std::to_string(part));
  name += ".bin";
  return {(path.parent_path() / name).string(), percent_encode_segment(name)};
}

namespace {

std::vector<FaceRange> gltf_parts(const Tessellator& tessellator, std::uint64_t max_bytes) {
  const std::uint64_t stride = vertex_bytes(tessellator.has_uvs());
  return split_faces(tessellator.welding_mesh(), tessellator.lattice_size(),
                     [max_bytes, stride](std::uint64_t vertices, std::uint64_t triangles) {
                       return stride * vertices + 12 * triangles <= max_bytes;  // uint32 indices
                     });
}

// The numbering of one part: the tessellation's own where the part is the whole mesh, which
// saves numbering it again (35M instructions at 200k faces), else the part's.
class PartNumbering {
 public:
  PartNumbering(const Tessellator& tessellator, const LatticeNumbering& whole, FaceRange part) {
    if (part.first == whole.range().first && part.last == whole.range().last) {
      numbering_ = &whole;
    } else {
      own_.emplace(tessellator.welding_mesh(), tessellator.lattice_size(), part);
      numbering_ = &*own_;
    }
  }
  const LatticeNumbering& operator*() const { return *numbering_; }

 private:
  std::optional<LatticeNumbering> own_;
  const LatticeNumbering* numbering_ = nullptr;
};

// Binary data in NAME.bin files; the JSON last, when the bounds are known.
WriteResult write_gltf_external(const Tessellator& tessellator, const LatticeNumbering& whole, WorkMeter& meter,
                                const std::vector<FaceRange>& ranges, OutputFile& json_out) {
  const WriteOptions& options = meter.options();
  std::vector<Part> parts;
  std::vector<Bounds> bounds(ranges.size());
  std::vector<std::unique_ptr<OutputFile>> bins;
  std::string buffers;
  WriteResult result;
  for (std::size_t p = 0; p < ranges.size(); ++p) {
    const PartNumbering part(tessellator, whole, ranges[p]);
    const LatticeNumbering& numbering = *part;
    parts.push_back(make_part(numbering, p, tessellator.has_uvs()));
    const GltfBinName name = gltf_bin_name(options.path, p);
    bins.push_back(std::make_unique<OutputFile>(name.path));
    FileStream stream(*bins.back());
    write_part_data(tessellator, numbering, parts.back(), stream, options.cancelled, bounds[p]);
    append(buffers, p ? "," : "", "{\"byteLength\":", std::to_string(parts.back().data_bytes()),
           ",\"uri\":\"", name.uri, "\"}");
    result.vertices += parts.back().vertices;
    result.triangles += numbering.triangle_count();
    result.bytes += bins.back()->size();
  }
  std::vector<std::size_t> unused;
  std::string json = json_head(parts, &bounds, unused);
  append(json, buffers, "]}\n");
  meter.finish();
  json_out.write(json);
  result.bytes += json_out.size();
  for (auto& bin : bins) bin->commit();
  json_out.commit();
  return result;
}

// Everything in the one stream: the buffers as base64 data URIs at the end of the JSON.
WriteResult write_gltf_embedded(const Tessellator& tessellator, const LatticeNumbering& whole, WorkMeter& meter,
                                const std::vector<FaceRange>& ranges, OutputFile& out) {
  const WriteOptions& options = meter.options();
  std::vector<Part> parts;
  std::vector<Bounds> bounds;
  for (std::size_t p = 0; p < ranges.size(); ++p) {
    const PartNumbering part(tessellator, whole, ranges[p]);
    const LatticeNumbering& numbering = *part;
    parts.push_back(make_part(numbering, p, tessellator.has_uvs()));
    bounds.push_back(position_bounds(tessellator, numbering, options.cancelled));
  }
  std::vector<std::size_t> unused;
  out.write(json_head(parts, &bounds, unused));
  WriteResult result;
  result.bounds_pass = true;
  for (std::size_t p = 0; p < ranges.size(); ++p) {
    const PartNumbering part(tessellator, whole, ranges[p]);
    const LatticeNumbering& numbering = *part;
    std::string buffer;
    append(buffer, p ? "," : "", "{\"byteLength\":", std::to_string(parts[p].data_bytes()),
           ",\"uri\":\"data:application/octet-stream;base64,");
    out.write(buffer);
    Base64Stream stream(out);
    Bounds again;
    write_part_data(tessellator, numbering, parts[p], stream, options.cancelled, again);
    stream.finish();
    if (again.min != bounds[p].min || again.max != bounds[p].max)
      throw std::logic_error("the two evaluation passes disagree on the bounds");
    out.write(std::string_view("\"}"));
    result.vertices += parts[p].vertices;
    result.triangles += numbering.triangle_count();
  }
  meter.finish();
  out.write(std::string_view("]}\n"));
  result.bytes = out.size();
  out.commit();
  return result;
}

}  // namespace

WriteResult write_gltf(const Tessellator& tessellator, const WriteOptions& options) {
  return write_gltf(tessellator, LatticeNumbering(tessellator.welding_mesh(), tessellator.lattice_size()), options);
}

WriteResult write_gltf(const Tessellator& tessellator, const LatticeNumbering& whole, const WriteOptions& options) {
  const std::vector<FaceRange> ranges = gltf_parts(tessellator, options.max_buffer_bytes);
  std::uint64_t vertex_faces = 0, index_faces = 0;
  for (const FaceRange& r : ranges) {  // the index-width check, before any work
    const PartNumbering part(tessellator, whole, r);
    make_part(*part, 0, tessellator.has_uvs());
    vertex_faces += vertex_pass_faces(*part);
    index_faces += r.size();
  }
  OutputFile out(options.path);
  WorkMeter meter(options, (out.seekable() ? vertex_faces : 2 * vertex_faces) + index_faces);
  WriteResult result = out.seekable()
                           ? write_gltf_external(tessellator, whole, meter, ranges, out)
                           : write_gltf_embedded(tessellator, whole, meter, ranges, out);
  result.buffers = ranges.size();
  return result;
}

}  // namespace fdtess
