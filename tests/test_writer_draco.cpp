// Draco output (src/out/draco_writer.h), checked against the uncompressed GLB of the same
// tessellation and by real clients: the Draco decoder on every chunk, the Khronos
// glTF-Validator, and glTF Transform with the draco3dgltf decoder (tests/draco/read_draco.js).
#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <unordered_map>
#include <vector>

#include "io/tinygltf_config.h"

#include "out/mesh_writer.h"
#include "file_test_support.h"
#include "tess_test_support.h"
#include "util/error.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;
using testing::load_mesh;
using testing::slurp;
using testing::source_path;
using testing::TempDir;
using Vec3f = std::array<float, 3>;

// Runs a node script with `args` (shell words); returns its exit code and what it printed.
std::pair<int, std::string> run_node(const std::string& script, const std::string& args,
                                     const fs::path& log) {
  const std::string command =
      "node '" + source_path(script) + "' " + args + " >'" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::string text = slurp(log);
  fs::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

// Runs a node script on `file`.
std::pair<int, std::string> run_node(const std::string& script, const fs::path& file) {
  return run_node(script, "'" + file.string() + "'", file.string() + ".log");
}

WriteResult write(const Tessellator& t, const fs::path& path, OutputFormat format,
                  std::optional<DracoOptions> draco) {
  WriteOptions o;
  o.path = path.string();
  o.format = format;
  o.draco = draco;
  return write_tessellation(t, o);
}

DracoOptions chunked(std::uint64_t chunk_vertices) {
  DracoOptions d;
  d.chunk_vertices = chunk_vertices;
  return d;
}

// The uncompressed GLB as read back by tinygltf: positions, normals, triangles, bounds.
struct Plain {
  std::vector<Vec3f> positions, normals;
  std::vector<std::uint32_t> indices;
  Vec3f min{}, max{};
};

Plain read_plain(const fs::path& file) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&m, &err, &warn, file.string())) throw std::runtime_error(err);
  const tinygltf::Primitive& p = m.meshes.at(0).primitives.at(0);
  auto floats = [&](int accessor) {
    const tinygltf::Accessor& a = m.accessors[accessor];
    const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
    std::vector<Vec3f> out(a.count);
    for (std::size_t k = 0; k < a.count; ++k)
      std::memcpy(out[k].data(), m.buffers[0].data.data() + v.byteOffset + a.byteOffset + k * a.ByteStride(v), 12);
    return out;
  };
  Plain r;
  r.positions = floats(p.attributes.at("POSITION"));
  r.normals = floats(p.attributes.at("NORMAL"));
  const tinygltf::Accessor& pa = m.accessors[p.attributes.at("POSITION")];
  for (int a = 0; a < 3; ++a) r.min[a] = float(pa.minValues[a]), r.max[a] = float(pa.maxValues[a]);
  const tinygltf::Accessor& ia = m.accessors[p.indices];
  const tinygltf::BufferView& iv = m.bufferViews[ia.bufferView];
  const unsigned char* base = m.buffers[0].data.data() + iv.byteOffset + ia.byteOffset;
  for (std::size_t k = 0; k < ia.count; ++k) {
    if (ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
      std::uint16_t v;
      std::memcpy(&v, base + 2 * k, 2);
      r.indices.push_back(v);
    } else {
      std::uint32_t v;
      std::memcpy(&v, base + 4 * k, 4);
      r.indices.push_back(v);
    }
  }
  return r;
}

// One Draco primitive of a GLB, decoded with the Draco library, beside what its JSON says.
struct DecodedChunk {
  std::vector<Vec3f> positions, normals;
  std::vector<std::uint32_t> indices;
  nlohmann::json position_accessor, index_accessor;
};

struct DracoGlb {
  nlohmann::json json;
  std::vector<DecodedChunk> chunks;
};

DracoGlb read_draco_glb(const fs::path& file) {
  const std::string bytes = slurp(file);
  auto word = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  if (bytes.size() < 28 || word(0) != 0x46546C67 || word(8) != bytes.size())
    throw std::runtime_error("not a whole GLB");
  const std::uint32_t json_bytes = word(12);
  DracoGlb glb;
  glb.json = nlohmann::json::parse(bytes.substr(20, json_bytes));
  const std::size_t bin = 20 + json_bytes + 8;
  for (const auto& p : glb.json["meshes"][0]["primitives"]) {
    const auto& ext = p["extensions"]["KHR_draco_mesh_compression"];
    const auto& view = glb.json["bufferViews"][ext["bufferView"].get<int>()];
    draco::DecoderBuffer buffer;
    buffer.Init(bytes.data() + bin + view["byteOffset"].get<std::size_t>(), view["byteLength"].get<std::size_t>());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) throw std::runtime_error("Draco: " + decoded.status().error_msg_string());
    const draco::Mesh& mesh = *decoded.value();
    const draco::PointAttribute* pos = mesh.GetAttributeByUniqueId(ext["attributes"]["POSITION"].get<int>());
    const draco::PointAttribute* nor = mesh.GetAttributeByUniqueId(ext["attributes"]["NORMAL"].get<int>());
    if (!pos || !nor) throw std::runtime_error("a Draco attribute is missing");
    DecodedChunk c;
    for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
      Vec3f x, n;
      pos->GetMappedValue(i, x.data());
      nor->GetMappedValue(i, n.data());
      c.positions.push_back(x);
      c.normals.push_back(n);
    }
    for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) c.indices.push_back(mesh.face(f)[k].value());
    c.position_accessor = glb.json["accessors"][p["attributes"]["POSITION"].get<int>()];
    c.index_accessor = glb.json["accessors"][p["indices"].get<int>()];
    glb.chunks.push_back(std::move(c));
  }
  return glb;
}

// Finds the uncompressed vertex nearest to a decoded position, on a hash grid of cells of the
// quantization step: the samples of these tests lie much farther apart than a step, so the
// nearest one is the sample that was quantized.
class NearestVertex {
 public:
  NearestVertex(const std::vector<Vec3f>& points, const Vec3f& origin, double step)
      : points_(points), origin_(origin), step_(step) {
    for (std::uint32_t k = 0; k < points.size(); ++k) cells_[key(cell(points[k]))].push_back(k);
  }
  std::uint32_t find(const Vec3f& p) const {
    const auto c = cell(p);
    std::uint32_t best = ~0u;
    double best_d = 1e300;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (std::uint32_t k : it->second) {
            double d = 0;
            for (int a = 0; a < 3; ++a) d = std::max(d, std::abs(double(points_[k][a]) - p[a]));
            if (d < best_d) best_d = d, best = k;
          }
        }
    return best;
  }

 private:
  std::array<std::int64_t, 3> cell(const Vec3f& p) const {
    std::array<std::int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = std::int64_t(std::floor((double(p[a]) - origin_[a]) / step_));
    return c;
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    return (std::uint64_t(c[0] + 1) * 1000003u + std::uint64_t(c[1] + 1)) * 1000033u + std::uint64_t(c[2] + 1);
  }
  const std::vector<Vec3f>& points_;
  Vec3f origin_;
  double step_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// A triangle as its corners rotated to start at the smallest: orientation is kept.
std::array<std::uint32_t, 3> canonical(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

struct Case {
  std::string mesh;
  int depth;
  std::uint64_t chunk;  // small, so that the output has many chunks
  bool bands;           // a face's lattice is larger than a chunk
};

const Case kCases[] = {
    {"data/cube.obj", 3, 100, false},        // whole faces, one a chunk
    {"data/torus_4x4.obj", 2, 40, false},    // closed, every chunk borders others on all sides
    {"data/open_grid.obj", 3, 300, false},   // boundary
    {"data/tri_ngon.obj", 3, 150, false},    // refined first
    {"data/cube.obj", 5, 200, true},         // bands of 5 rows, 7 a face
    {"data/open_grid.obj", 5, 500, true},
};

// Decodes every chunk and compares it with the uncompressed GLB of the same tessellation:
// the same triangles over the same samples (every sample in some chunk), every position within half a quantization step (Draco rounds to the nearest grid
// point; plus float rounding of the dequantization, 1e-6 of the range), normals within the
// 10-bit octahedral grid's error, the very same triangles, and border samples bit-identical in
// every chunk that holds them.
TEST(WriterDraco, DecodedChunksMatchTheUncompressedOutput) {
  TempDir dir;
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.mesh + " depth " + std::to_string(c.depth) + " chunk " + std::to_string(c.chunk));
    const Tessellator t(load_mesh(c.mesh), {c.depth, BoundaryMode::kEdgeAndCorner, true});
    write(t, dir / "plain.glb", OutputFormat::kGlb, std::nullopt);
    const WriteResult w = write(t, dir / "draco.glb", OutputFormat::kGlb, chunked(c.chunk));
    EXPECT_EQ(w.bytes, fs::file_size(dir / "draco.glb"));
    const Plain plain = read_plain(dir / "plain.glb");
    const DracoGlb glb = read_draco_glb(dir / "draco.glb");
    ASSERT_GE(glb.chunks.size(), 3u);

    float range = 0;
    for (int a = 0; a < 3; ++a) range = std::max(range, plain.max[a] - plain.min[a]);
    const double step = double(range) / ((1 << 14) - 1);
    const double tolerance = 0.5 * step + 1e-6 * range;
    const NearestVertex nearest(plain.positions, plain.min, step);

    std::vector<std::vector<Vec3f>> decoded_at(plain.positions.size());  // per uncompressed vertex
    std::map<std::array<std::uint32_t, 3>, int> triangles;
    std::size_t decoded_vertices = 0, decoded_triangles = 0, worst_normal = 0, bowtie_copies = 0;
    double worst = 0, worst_angle = 0;
    for (const DecodedChunk& chunk : glb.chunks) {
      EXPECT_LE(chunk.positions.size(), c.chunk);
      EXPECT_EQ(chunk.position_accessor["count"].get<std::size_t>(), chunk.positions.size());
      EXPECT_EQ(chunk.index_accessor["count"].get<std::size_t>(), chunk.indices.size());
      EXPECT_FALSE(chunk.position_accessor.contains("bufferView"));
      std::vector<std::uint32_t> match(chunk.positions.size());
      Vec3f lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
      for (std::size_t k = 0; k < chunk.positions.size(); ++k) {
        const Vec3f& p = chunk.positions[k];
        match[k] = nearest.find(p);
        ASSERT_NE(match[k], ~0u) << "decoded vertex " << k << " is near no sample";
        for (int a = 0; a < 3; ++a) {
          worst = std::max(worst, std::abs(double(p[a]) - plain.positions[match[k]][a]));
          lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
        }
        const Vec3f& n = chunk.normals[k];
        const Vec3f& m = plain.normals[match[k]];
        const double dot = double(n[0]) * m[0] + double(n[1]) * m[1] + double(n[2]) * m[2];
        const double len = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
        const double angle = std::acos(std::clamp(dot / len, -1.0, 1.0));
        if (angle > worst_angle) worst_angle = angle, worst_normal = k;
        decoded_at[match[k]].push_back(p);
      }
      // The accessor's min/max are those of the decoded positions, as the extension requires.
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(chunk.position_accessor["min"][a].get<float>(), lo[a]);
        EXPECT_EQ(chunk.position_accessor["max"][a].get<float>(), hi[a]);
      }
      // Two decoded vertices of one chunk for one sample: only the copies edgebreaker makes of
      // a vertex where the chunk's triangles meet in two fans, so at the same position.
      std::map<std::uint32_t, std::size_t> first_decoded;
      for (std::size_t k = 0; k < match.size(); ++k) {
        const auto [it, fresh] = first_decoded.emplace(match[k], k);
        if (!fresh) {
          ++bowtie_copies;
          EXPECT_EQ(chunk.positions[k], chunk.positions[it->second]);
        }
      }
      for (std::size_t k = 0; k + 2 < chunk.indices.size(); k += 3)
        ++triangles[canonical(match[chunk.indices[k]], match[chunk.indices[k + 1]], match[chunk.indices[k + 2]])];
      decoded_vertices += chunk.positions.size();
      decoded_triangles += chunk.indices.size() / 3;
    }
    EXPECT_LE(worst, tolerance) << "step " << step;
    // 10-bit octahedral normals: a grid step of 2/1023 in each octahedral coordinate moves a
    // unit vector by under 0.005 rad.
    EXPECT_LT(worst_angle, 0.005) << "decoded normal " << worst_normal;

    EXPECT_EQ(decoded_triangles, plain.indices.size() / 3);
    EXPECT_EQ(w.triangles, decoded_triangles);
    std::map<std::array<std::uint32_t, 3>, int> plain_triangles;
    for (std::size_t k = 0; k + 2 < plain.indices.size(); k += 3)
      ++plain_triangles[canonical(plain.indices[k], plain.indices[k + 1], plain.indices[k + 2])];
    EXPECT_TRUE(triangles == plain_triangles) << "the chunks' triangles differ from the uncompressed ones";

    std::size_t border = 0, cracked = 0, missing = 0;
    for (const std::vector<Vec3f>& copies : decoded_at) {
      if (copies.empty()) ++missing;
      if (copies.size() > 1) ++border;
      for (const Vec3f& p : copies)
        if (std::memcmp(p.data(), copies[0].data(), sizeof p) != 0) ++cracked;
    }
    EXPECT_EQ(missing, 0u);
    EXPECT_GT(border, 0u);
    EXPECT_EQ(cracked, 0u) << "border samples decode differently in different chunks";
    std::size_t copies = 0;
    for (const auto& d : decoded_at) copies += d.size();
    EXPECT_EQ(copies, decoded_vertices);
    EXPECT_EQ(w.vertices, decoded_vertices);
    EXPECT_LE(bowtie_copies, decoded_vertices / 100);
  }
}

// The glTF-Validator reports no error on GLB and .gltf, one chunk or many, to a file or a pipe.
TEST(WriterDraco, ValidatorReportsNoErrors) {
  TempDir dir;
  for (const Case& c : {kCases[0], kCases[2], kCases[3], kCases[4]}) {
    SCOPED_TRACE(c.mesh + " depth " + std::to_string(c.depth));
    const Tessellator t(load_mesh(c.mesh), {c.depth, BoundaryMode::kEdgeAndCorner, true});
    for (const std::uint64_t chunk : {DracoOptions{}.chunk_vertices, c.chunk}) {
      for (const char* name : {"out.glb", "out.gltf"}) {
        const fs::path file = dir / name;
        write(t, file, fs::path(name).extension() == ".glb" ? OutputFormat::kGlb : OutputFormat::kGltf, chunked(chunk));
        const auto [code, report] = run_node("tests/validator/validate.js", file);
        EXPECT_LT(code, 101) << report;
        EXPECT_NE(report.find("errors 0 "), std::string::npos) << name << ":\n" << report;
        const nlohmann::json json = nlohmann::json::parse(
            fs::path(name).extension() == ".glb" ? read_draco_glb(file).json.dump() : slurp(file));
        EXPECT_EQ(json["extensionsUsed"], nlohmann::json::array({"KHR_draco_mesh_compression"}));
        EXPECT_EQ(json["extensionsRequired"], nlohmann::json::array({"KHR_draco_mesh_compression"}));
      }
    }
  }
}

// Reads everything written into a FIFO, as a pipe's reader would.
std::string write_through_fifo(const Tessellator& t, const fs::path& fifo, OutputFormat format,
                               const DracoOptions& draco) {
  if (::mkfifo(fifo.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
  std::string got;
  std::thread reader([&] { got = slurp(fifo); });
  write(t, fifo, format, draco);
  reader.join();
  fs::remove(fifo);
  return got;
}

// To a pipe the chunks wait in a temporary file; the GLB is byte-identical to the one written
// to a file, and a .gltf (data URIs) decodes to the same counts.
TEST(WriterDraco, PipeOutputEqualsFileOutput) {
  TempDir dir;
  const Case& c = kCases[4];
  const Tessellator t(load_mesh(c.mesh), {c.depth, BoundaryMode::kEdgeAndCorner, true});
  write(t, dir / "file.glb", OutputFormat::kGlb, chunked(c.chunk));
  EXPECT_EQ(write_through_fifo(t, dir / "fifo", OutputFormat::kGlb, chunked(c.chunk)), slurp(dir / "file.glb"));

  const std::string gltf = write_through_fifo(t, dir / "fifo", OutputFormat::kGltf, chunked(c.chunk));
  EXPECT_NE(gltf.find("data:application/octet-stream;base64,"), std::string::npos);
  std::ofstream(dir / "embedded.gltf", std::ios::binary) << gltf;
  const auto [code, report] = run_node("tests/validator/validate.js", dir / "embedded.gltf");
  EXPECT_NE(report.find("errors 0 "), std::string::npos) << report;
  const auto [c1, a] = run_node("tests/draco/read_draco.js", dir / "embedded.gltf");
  const auto [c2, b] = run_node("tests/draco/read_draco.js", dir / "file.glb");
  EXPECT_EQ(c1, 0) << a;
  EXPECT_EQ(a, b);
}

// glTF Transform with its own Draco decoder (draco3dgltf) reads the file: vertex and triangle
// counts as written, and the decoded positions' bounds are the accessors' min/max; and the
// `gltf-transform inspect` command lists the mesh with that vertex count.
TEST(WriterDraco, GltfTransformReadsTheFile) {
  TempDir dir;
  const Case& c = kCases[3];
  const Tessellator t(load_mesh(c.mesh), {c.depth, BoundaryMode::kEdgeAndCorner, true});
  for (const char* name : {"out.glb", "out.gltf"}) {
    SCOPED_TRACE(name);
    const fs::path file = dir / name;
    const WriteResult w = write(t, file, std::string(name) == "out.glb" ? OutputFormat::kGlb : OutputFormat::kGltf, chunked(c.chunk));
    const auto [code, text] = run_node("tests/draco/read_draco.js", file);
    ASSERT_EQ(code, 0) << text << "(exit 127: node not found; run scripts/setup for tests/gltf-transform)";
    const nlohmann::json r = nlohmann::json::parse(text);
    EXPECT_GT(r["primitives"].get<std::size_t>(), 1u);
    EXPECT_EQ(r["vertices"].get<std::uint64_t>(), w.vertices);
    EXPECT_EQ(r["triangles"].get<std::uint64_t>(), w.triangles);
    if (std::string(name) != "out.glb") continue;
    const DracoGlb glb = read_draco_glb(file);
    for (int a = 0; a < 3; ++a) {
      float lo = 1e30f, hi = -1e30f;
      for (const DecodedChunk& d : glb.chunks)
        lo = std::min(lo, d.position_accessor["min"][a].get<float>()),
        hi = std::max(hi, d.position_accessor["max"][a].get<float>());
      EXPECT_EQ(r["min"][a].get<float>(), lo);
      EXPECT_EQ(r["max"][a].get<float>(), hi);
    }
  }
  // `gltf-transform inspect --format csv`: its MESHES table has a row
  // "#,name,mode,meshPrimitives,glPrimitives,vertices,...", here for mesh 0.
  const fs::path file = dir / "out.glb";
  const WriteResult w = write(t, file, OutputFormat::kGlb, chunked(c.chunk));
  const auto [code, listing] = run_node("tests/gltf-transform/node_modules/@gltf-transform/cli/bin/cli.js",
                                        "inspect '" + file.string() + "' --format csv",
                                        dir / "inspect.log");
  ASSERT_EQ(code, 0) << listing;
  const std::size_t table = listing.find("MESHES");
  ASSERT_NE(table, std::string::npos) << listing;
  const std::size_t row = listing.find("\n0,", table);
  ASSERT_NE(row, std::string::npos) << listing;
  std::vector<std::string> fields(1);
  for (std::size_t k = row + 1; k < listing.size() && listing[k] != '\n' && fields.size() < 7; ++k)
    if (listing[k] == ',')
      fields.emplace_back();
    else
      fields.back().push_back(listing[k]);
  ASSERT_EQ(fields.size(), 7u) << listing;
  EXPECT_EQ(fields[2], "TRIANGLES");
  EXPECT_EQ(std::stoull(fields[3]), read_draco_glb(file).chunks.size());  // primitives
  EXPECT_EQ(std::stoull(fields[4]), w.triangles);
  EXPECT_EQ(std::stoull(fields[5]), w.vertices);
}

TEST(WriterDraco, OptionsOutOfRangeAreUsageErrors) {
  TempDir dir;
  const Tessellator t(load_mesh("data/cube.obj"), {3, BoundaryMode::kEdgeAndCorner, true});
  DracoOptions bits;
  bits.position_bits = 31;
  EXPECT_THROW(write(t, dir / "a.glb", OutputFormat::kGlb, bits), UsageError);
  DracoOptions level;
  level.level = 11;
  EXPECT_THROW(write(t, dir / "a.glb", OutputFormat::kGlb, level), UsageError);
  EXPECT_THROW(write(t, dir / "a.glb", OutputFormat::kGlb, chunked(17)), UsageError);  // < 2 rows of 9
  EXPECT_THROW(write(t, dir / "a.obj", OutputFormat::kObj, DracoOptions{}), UsageError);
  EXPECT_FALSE(fs::exists(dir / "a.glb"));
}

}  // namespace
}  // namespace fdtess
