#include "out/draco_writer.h"

#include "out/glb_format.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fdtess/version.h"
#include "out/draco_chunks.h"
#include "out/draco_encode.h"
#include "out/float_text.h"
#include "out/mesh_writer.h"
#include "out/output_file.h"
#include "out/position_bounds.h"
#include "out/vertex_stream.h"
#include "util/error.h"

namespace fdtess {
namespace {

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125, kTriangles = 4;
// Wide enough for any std::uint64_t: numbers that are rewritten later take this many
// characters, blank-padded (JSON allows the blanks), so the JSON's length never changes.
constexpr std::size_t kIntegerWidth = 20;

std::uint64_t pad4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

// One primitive: a chunk, where its compressed bytes are, and what they decode to (the counts
// are the plan's until then).
struct ChunkRecord {
  std::uint64_t vertices = 0, triangles = 0;
  Bounds bounds;
  std::size_t buffer = 0;
  std::uint64_t offset = 0, length = 0;
};

template <class... Pieces>
void append(std::string& s, const Pieces&... pieces) {
  (s.append(pieces), ...);
}

std::string fixed_integer(std::uint64_t v) {
  std::string s = std::to_string(v);
  s.resize(kIntegerWidth, ' ');
  return s;
}

std::string fixed_vec3(const std::array<float, 3>& v) {
  std::string s;
  append(s, "[", float_text_fixed_width(v[0]), ",", float_text_fixed_width(v[1]), ",",
         float_text_fixed_width(v[2]), "]");
  return s;
}

// The JSON up to and including `"buffers":[`. Its length depends on the number of chunks (and
// whether there are texture coordinates) alone, not on their counts, bounds, offsets or
// lengths. Accessors per chunk: POSITION, NORMAL, the indices, then TEXCOORD_0 with `uvs`.
std::string json_head(const std::vector<ChunkRecord>& chunks, bool uvs) {
  using std::to_string;
  std::string j;
  append(j, "{\"asset\":{\"generator\":\"fdtess ", kVersion,
         "\",\"version\":\"2.0\"},\"extensionsUsed\":[\"KHR_draco_mesh_compression\"],"
         "\"extensionsRequired\":[\"KHR_draco_mesh_compression\"],\"scene\":0,"
         "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[");
  const std::size_t per_chunk = uvs ? 4 : 3;
  for (std::size_t p = 0; p < chunks.size(); ++p) {
    const std::size_t a = per_chunk * p;
    append(j, p ? "," : "", "{\"attributes\":{\"NORMAL\":", to_string(a + 1),
           ",\"POSITION\":", to_string(a));
    if (uvs) append(j, ",\"TEXCOORD_0\":", to_string(a + 3));
    append(j, "},\"indices\":", to_string(a + 2), ",\"mode\":", to_string(kTriangles),
           ",\"extensions\":{\"KHR_draco_mesh_compression\":{\"bufferView\":", to_string(p),
           ",\"attributes\":{\"NORMAL\":", to_string(kDracoNormalId),
           ",\"POSITION\":", to_string(kDracoPositionId));
    if (uvs) append(j, ",\"TEXCOORD_0\":", to_string(kDracoTexcoordId));
    j += "}}}}";
  }
  j += "]}],\"accessors\":[";
  for (std::size_t p = 0; p < chunks.size(); ++p) {
    const ChunkRecord& c = chunks[p];
    const std::string count = fixed_integer(c.vertices);
    const int index_type = c.vertices <= glb::kMaxUint16Vertices ? kUnsignedShort : kUnsignedInt;
    append(j, p ? "," : "", "{\"componentType\":", to_string(kFloat), ",\"count\":", count,
           ",\"type\":\"VEC3\",\"max\":", fixed_vec3(c.bounds.max), ",\"min\":",
           fixed_vec3(c.bounds.min), "},{\"componentType\":", to_string(kFloat),
           ",\"count\":", count, ",\"type\":\"VEC3\"},{\"componentType\":",
           to_string(index_type), ",\"count\":", fixed_integer(3 * c.triangles),
           ",\"type\":\"SCALAR\"}");
    if (uvs)
      append(j, ",{\"componentType\":", to_string(kFloat), ",\"count\":", count,
             ",\"type\":\"VEC2\"}");
  }
  j += "],\"bufferViews\":[";
  for (std::size_t p = 0; p < chunks.size(); ++p) {
    append(j, p ? "," : "", "{\"buffer\":", to_string(chunks[p].buffer),
           ",\"byteOffset\":", fixed_integer(chunks[p].offset),
           ",\"byteLength\":", fixed_integer(chunks[p].length), "}");
  }
  j += "],\"buffers\":[";
  return j;
}

void check_options(const DracoOptions& o, int lattice_size) {
  auto in = [](int v, int lo, int hi) { return v >= lo && v <= hi; };
  if (!in(o.position_bits, 1, kMaxDracoQuantizationBits) ||
      !in(o.normal_bits, 1, kMaxDracoQuantizationBits) || !in(o.uv_bits, 1, kMaxDracoQuantizationBits))
    throw UsageError("Draco quantization bits must be 1 to " + std::to_string(kMaxDracoQuantizationBits));
  if (!in(o.level, 0, kMaxDracoLevel))
    throw UsageError("the Draco compression level must be 0 to " + std::to_string(kMaxDracoLevel));
  // Two lattice rows: the smallest band of a face (kMinChunkVertices at any depth).
  const std::uint64_t least = 2 * (static_cast<std::uint64_t>(lattice_size) + 1);
  if (o.chunk_vertices < least || o.chunk_vertices > glb::kMaxUint32Vertices)
    throw UsageError("the Draco chunk size must be " + std::to_string(least) + " to " +
                     std::to_string(glb::kMaxUint32Vertices) + " vertices at this depth");
}

class BoundsWriter : public VertexWriter {
 public:
  void vertices(std::span<const FloatVertex> run) override { bounds.add(run); }
  UvOrigin uv_origin() const override { return UvOrigin::kTop; }
  Bounds bounds;
};

// The whole surface's bounds (texture coordinates as glTF has them), by one evaluation pass
// that stores nothing; without texture coordinates, from the faces that reach the extremes.
Bounds surface_bounds(const Tessellator& tessellator, const std::function<bool()>& cancelled) {
  const LatticeNumbering numbering(tessellator.welding_mesh(), tessellator.lattice_size());
  if (!tessellator.has_uvs()) return position_bounds(tessellator, numbering, cancelled);
  BoundsWriter writer;
  run_vertex_pass(tessellator, numbering, writer, cancelled);
  return writer.bounds;
}

// What every Draco output starts from: the options checked, the chunks planned, the grid.
struct Job {
  const DracoOptions& draco;
  bool uvs = false;  // the primitives have TEXCOORD_0
  std::vector<ChunkPlan> plans;
  std::vector<ChunkRecord> records;  // counts from the plans; the rest filled as encoded
  DracoGrid grid;
};

Job start_job(const Tessellator& tessellator, const WriteOptions& options) {
  if (!options.draco) throw std::logic_error("Draco writer without Draco options");
  check_options(*options.draco, tessellator.lattice_size());
  Job job{*options.draco, tessellator.has_uvs(),
          plan_chunks(tessellator, options.draco->chunk_vertices), {}, {}};
  for (const ChunkPlan& p : job.plans) {
    ChunkRecord r;
    r.vertices = p.vertices, r.triangles = p.triangles;
    job.records.push_back(r);
  }
  return job;
}

// Evaluates and encodes every chunk in turn; `put` writes one and says where it went.
void encode_chunks(const Tessellator& tessellator, const WriteOptions& options, Job& job,
                   const std::function<void(const std::vector<char>&, ChunkRecord&)>& put) {
  job.grid = draco_grid(surface_bounds(tessellator, options.cancelled));
  ChunkMesh mesh;
  EncodedChunk encoded;
  for (std::size_t c = 0; c < job.plans.size(); ++c) {
    build_chunk(tessellator, job.plans[c], mesh, options.cancelled);
    encode_chunk(mesh, job.grid, job.draco, encoded);
    ChunkRecord& r = job.records[c];
    // Draco's edgebreaker gives a vertex where a chunk's faces meet in two fans (a bowtie)
    // one point per fan, so a chunk may decode to a few more vertices than it has.
    if (encoded.vertices < r.vertices || encoded.triangles != r.triangles)
      throw std::logic_error("a Draco chunk differs from its plan");
    r.vertices = encoded.vertices;
    r.bounds = encoded.bounds;
    r.length = encoded.bytes.size();
    put(encoded.bytes, r);
  }
}

// Compressed chunks held on disk until the JSON before them can be written (pipes, devices).
class SpillFile {
 public:
  SpillFile() : file_(std::tmpfile()) {
    if (!file_) fail("cannot be created");
  }
  ~SpillFile() { std::fclose(file_); }
  SpillFile(const SpillFile&) = delete;
  SpillFile& operator=(const SpillFile&) = delete;
  std::uint64_t size() const { return size_; }
  void write(const void* data, std::size_t bytes) {
    if (std::fwrite(data, 1, bytes, file_) != bytes) fail("cannot be written");
    size_ += bytes;
  }
  // Hands bytes [offset, offset + length) to `out` in blocks.
  template <class Out>
  void read(std::uint64_t offset, std::uint64_t length, Out&& out) {
    if (std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0) fail("cannot be read");
    std::vector<char> block(OutputFile::kBufferBytes);
    while (length > 0) {
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(length, block.size()));
      if (std::fread(block.data(), 1, n, file_) != n) fail("cannot be read");
      out(block.data(), n);
      length -= n;
    }
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw OutputError(std::string("the temporary file for the Draco chunks ") + what + ": " +
                      std::strerror(errno));
  }
  std::FILE* file_;
  std::uint64_t size_ = 0;
};

// Writes the chunk, padded to 4 bytes, at the end of a single-buffer stream of `size` bytes.
template <class Stream>
void put_padded(Stream& stream, std::uint64_t start, const std::vector<char>& bytes, ChunkRecord& r) {
  static const char kZeros[4] = {};
  r.buffer = 0;
  r.offset = stream.size() - start;
  stream.write(bytes.data(), bytes.size());
  stream.write(kZeros, pad4(bytes.size()) - bytes.size());
  if (stream.size() - start + glb::kHeaderBytes > kMaxGlbBytes)
    throw UsageError("the Draco GLB would pass the format's 4 GiB limit: write .gltf (any size) "
                     "or use a lower depth");
}

void write_words(OutputFile& out, std::initializer_list<std::uint32_t> words) {
  for (std::uint32_t w : words) {
    unsigned char b[4];
    store_le32(b, w);
    out.write(b, 4);
  }
}

std::string glb_json(const Job& job, std::uint64_t bin_bytes) {
  std::string json = json_head(job.records, job.uvs);
  append(json, "{\"byteLength\":", fixed_integer(bin_bytes), "}]}");
  json.resize(pad4(json.size()), ' ');
  return json;
}

WriteResult result_of(const Job& job, std::uint64_t bytes, std::size_t buffers) {
  WriteResult r;
  for (const ChunkRecord& c : job.records) r.vertices += c.vertices, r.triangles += c.triangles;
  r.bytes = bytes;
  r.buffers = buffers;
  r.bounds_pass = true;
  return r;
}

// Assigns chunks to buffers of at most `max_bytes` (a chunk alone may be larger).
class BufferCutter {
 public:
  explicit BufferCutter(std::uint64_t max_bytes) : max_(max_bytes) {}
  // Whether the chunk starts a new buffer; fills the record's buffer and offset.
  bool place(ChunkRecord& r) {
    const bool fresh = count_ == 0 || (used_ > 0 && used_ + r.length > max_);
    if (fresh) ++count_, used_ = 0;
    r.buffer = count_ - 1;
    r.offset = used_;
    used_ += pad4(r.length);
    return fresh;
  }
  std::size_t buffers() const { return count_; }

 private:
  std::uint64_t max_;
  std::size_t count_ = 0;
  std::uint64_t used_ = 0;
};

// RFC 4648 base64 of a byte stream given in pieces.
class Base64Writer {
 public:
  explicit Base64Writer(OutputFile& out) : out_(out) {}
  void write(const char* data, std::size_t bytes) {
    for (std::size_t k = 0; k < bytes; ++k) {
      held_[count_++] = static_cast<unsigned char>(data[k]);
      if (count_ == 3) emit();
    }
  }
  void finish() {
    if (count_) emit();
  }

 private:
  void emit() {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const std::uint32_t v = (std::uint32_t(held_[0]) << 16) |
                            (count_ > 1 ? std::uint32_t(held_[1]) << 8 : 0) |
                            (count_ > 2 ? held_[2] : 0);
    const char text[4] = {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63],
                          count_ > 1 ? kAlphabet[(v >> 6) & 63] : '=',
                          count_ > 2 ? kAlphabet[v & 63] : '='};
    out_.write(text, 4);
    count_ = 0;
  }
  OutputFile& out_;
  unsigned char held_[3] = {};
  int count_ = 0;
};

std::string bin_path(const std::string& gltf_path, std::size_t part, std::string& uri) {
  namespace fs = std::filesystem;
  const fs::path path(gltf_path);
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string name = ext == ".gltf" ? path.stem().string() : path.filename().string();
  if (part) append(name, "-", std::to_string(part));
  name += ".bin";
  uri.clear();
  for (unsigned char c : name) {  // percent-encoded where a URI needs it
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      uri += static_cast<char>(c);
    } else {
      static constexpr char kHex[] = "0123456789ABCDEF";
      append(uri, "%", std::string(1, kHex[c >> 4]), std::string(1, kHex[c & 15]));
    }
  }
  return (path.parent_path() / name).string();
}

}  // namespace

WriteResult write_draco_glb(const Tessellator& tessellator, const WriteOptions& options) {
  Job job = start_job(tessellator, options);
  OutputFile out(options.path);
  const std::string placeholder = glb_json(job, 0);
  const std::uint64_t json_at = glb::kHeaderBytes + glb::kChunkHeaderBytes;
  const std::uint64_t bin_at = json_at + placeholder.size() + glb::kChunkHeaderBytes;
  std::uint64_t bin_bytes = 0;
  if (out.seekable()) {
    // Written in place as the chunks come; the JSON and the lengths are rewritten at the end.
    write_words(out,
                {glb::kMagic, glb::kVersion, 0, static_cast<std::uint32_t>(placeholder.size()), glb::kChunkJson});
    out.write(placeholder);
    write_words(out, {0, glb::kChunkBin});
    encode_chunks(tessellator, options, job, [&](const std::vector<char>& bytes, ChunkRecord& r) {
      put_padded(out, bin_at, bytes, r);
    });
    bin_bytes = out.size() - bin_at;
    const std::string json = glb_json(job, bin_bytes);
    if (json.size() != placeholder.size()) throw std::logic_error("Draco GLB JSON changed length");
    unsigned char word[4];
    store_le32(word, static_cast<std::uint32_t>(out.size()));
    out.patch(8, word, 4);
    out.patch(json_at, json.data(), json.size());
    store_le32(word, static_cast<std::uint32_t>(bin_bytes));
    out.patch(bin_at - glb::kChunkHeaderBytes, word, 4);
  } else {
    SpillFile spill;
    encode_chunks(tessellator, options, job, [&](const std::vector<char>& bytes, ChunkRecord& r) {
      put_padded(spill, 0, bytes, r);
    });
    bin_bytes = spill.size();
    const std::string json = glb_json(job, bin_bytes);
    write_words(out, {glb::kMagic, glb::kVersion, static_cast<std::uint32_t>(bin_at + bin_bytes),
                      static_cast<std::uint32_t>(json.size()), glb::kChunkJson});
    out.write(json);
    write_words(out, {static_cast<std::uint32_t>(bin_bytes), glb::kChunkBin});
    spill.read(0, bin_bytes, [&](const char* data, std::size_t n) { out.write(data, n); });
  }
  if (out.size() != bin_at + bin_bytes) throw std::logic_error("Draco GLB size differs from its layout");
  const std::uint64_t total = out.size();
  out.commit();
  return result_of(job, total, 1);
}

WriteResult write_draco_gltf(const Tessellator& tessellator, const WriteOptions& options) {
  Job job = start_job(tessellator, options);
  OutputFile out(options.path);
  BufferCutter cutter(options.max_buffer_bytes);
  std::string buffers;
  std::uint64_t bytes = 0;
  static const char kZeros[4] = {};
  if (out.seekable()) {
    std::vector<std::unique_ptr<OutputFile>> bins;
    std::string uri;
    encode_chunks(tessellator, options, job, [&](const std::vector<char>& data, ChunkRecord& r) {
      if (cutter.place(r)) {
        if (!bins.empty()) append(buffers, bins.size() > 1 ? "," : "", "{\"byteLength\":", std::to_string(bins.back()->size()), ",\"uri\":\"", uri, "\"}");
        bins.push_back(std::make_unique<OutputFile>(bin_path(options.path, bins.size(), uri)));
      }
      bins.back()->write(data.data(), data.size());
      bins.back()->write(kZeros, pad4(data.size()) - data.size());
    });
    append(buffers, bins.size() > 1 ? "," : "", "{\"byteLength\":", std::to_string(bins.back()->size()),
           ",\"uri\":\"", uri, "\"}");
    out.write(json_head(job.records, job.uvs) + buffers + "]}\n");
    for (auto& bin : bins) bytes += bin->size(), bin->commit();
  } else {
    SpillFile spill;
    std::vector<std::uint64_t> starts, sizes;  // of each buffer, in the spill file
    encode_chunks(tessellator, options, job, [&](const std::vector<char>& data, ChunkRecord& r) {
      if (cutter.place(r)) starts.push_back(spill.size()), sizes.push_back(0);
      spill.write(data.data(), data.size());
      spill.write(kZeros, pad4(data.size()) - data.size());
      sizes.back() = spill.size() - starts.back();
    });
    out.write(json_head(job.records, job.uvs));
    for (std::size_t b = 0; b < starts.size(); ++b) {
      append(buffers, b ? "," : "", "{\"byteLength\":", std::to_string(sizes[b]),
             ",\"uri\":\"data:application/octet-stream;base64,");
      out.write(buffers);
      buffers.clear();
      Base64Writer base64(out);
      spill.read(starts[b], sizes[b], [&](const char* data, std::size_t n) { base64.write(data, n); });
      base64.finish();
      out.write(std::string_view("\"}"));
    }
    out.write(std::string_view("]}\n"));
  }
  bytes += out.size();
  out.commit();
  return result_of(job, bytes, cutter.buffers());
}

}  // namespace fdtess
