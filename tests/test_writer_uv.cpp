// Texture coordinates in every output format: one per vertex, a vertex per side of a UV seam
// at bit-identical positions, glTF's v flipped (1 - v) and valid, Draco's within half a
// quantization step; none written for a mesh without them or under --uv none.
#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/tinygltf_config.h"

#include "io/obj_reader.h"
#include "io/read_input.h"
#include "out/draco_encode.h"
#include "out/lattice_numbering.h"
#include "out/mesh_writer.h"
#include "out/vertex_stream.h"
#include "test_cli_support.h"
#include "tess_test_support.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::CliTest;
using testing::load_mesh;
using testing::slurp;
using testing::source_path;
using testing::TempDir;

// The glTF-Validator (tests/validator): exit 0 and "errors 0" in its report.
std::pair<int, std::string> validate(const fs::path& file) {
  const fs::path log = file.string() + ".validation";
  const std::string command = "node '" + source_path("tests/validator/validate.js") + "' '" +
                              file.string() + "' >'" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::string report = slurp(log);
  fs::remove(log);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, report};
}

WriteResult write(const Tessellator& t, const fs::path& path, OutputFormat format,
                  std::optional<DracoOptions> draco = std::nullopt) {
  WriteOptions o;
  o.path = path.string();
  o.format = format;
  o.draco = draco;
  return write_tessellation(t, o);
}

using Vec3f = std::array<float, 3>;
using Vec2f = std::array<float, 2>;

// Vertices as a file gives them back: positions and texture coordinates (empty: none).
struct UvMesh {
  std::vector<Vec3f> positions;
  std::vector<Vec2f> uvs;
};

// A .glb or .gltf through tinygltf, all primitives appended; TEXCOORD_0 as stored (v down).
UvMesh read_gltf_uvs(const fs::path& file) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader([](tinygltf::Image*, int, std::string*, std::string*, int, int,
                           const unsigned char*, int, void*) { return true; },  // not needed
                        nullptr);
  tinygltf::Model m;
  std::string err, warn;
  const bool ok = file.extension() == ".glb"
                      ? loader.LoadBinaryFromFile(&m, &err, &warn, file.string())
                      : loader.LoadASCIIFromFile(&m, &err, &warn, file.string());
  if (!ok) throw std::runtime_error("tinygltf: " + err);
  auto element = [&](int accessor, std::size_t k) {
    const tinygltf::Accessor& a = m.accessors[accessor];
    const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
    return m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset + k * a.ByteStride(v);
  };
  UvMesh r;
  for (const tinygltf::Primitive& p : m.meshes.at(0).primitives) {
    const int pos = p.attributes.at("POSITION");
    const auto uv = p.attributes.find("TEXCOORD_0");
    for (std::size_t k = 0; k < m.accessors[pos].count; ++k) {
      Vec3f x;
      std::memcpy(x.data(), element(pos, k), 12);
      r.positions.push_back(x);
    }
    if (uv == p.attributes.end()) continue;
    const tinygltf::Accessor& a = m.accessors[uv->second];
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    EXPECT_EQ(a.type, TINYGLTF_TYPE_VEC2);
    EXPECT_EQ(a.count, m.accessors[pos].count) << "one TEXCOORD_0 per vertex";
    for (std::size_t k = 0; k < a.count; ++k) {
      Vec2f t;
      std::memcpy(t.data(), element(uv->second, k), 8);
      r.uvs.push_back(t);
    }
  }
  return r;
}

// An OBJ as fdtess writes it: `v`, `vt` and `vn` lines, and whether every face corner names
// one index for all three (or for v and vn, without texture coordinates).
struct ObjText {
  UvMesh mesh;
  std::size_t normals = 0, faces = 0, corners_as_expected = 0, corners = 0;
};

ObjText read_obj_text(const fs::path& file) {
  std::istringstream in(slurp(file));
  ObjText r;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    if (tag == "v") {
      Vec3f x;
      words >> x[0] >> x[1] >> x[2];
      r.mesh.positions.push_back(x);
    } else if (tag == "vt") {
      Vec2f t;
      words >> t[0] >> t[1];
      r.mesh.uvs.push_back(t);
    } else if (tag == "vn") {
      ++r.normals;
    } else if (tag == "f") {
      ++r.faces;
      for (std::string corner; words >> corner;) {
        ++r.corners;
        const std::string a = corner.substr(0, corner.find('/'));
        const std::string uv = a + "/" + a + "/" + a, plain = a + "//" + a;
        r.corners_as_expected += corner == (r.mesh.uvs.empty() ? plain : uv);
      }
    }
  }
  return r;
}

// A binary PLY as fdtess writes it: the header's vertex properties and the vertices.
struct PlyData {
  std::vector<std::string> properties;  // of element vertex
  UvMesh mesh;
};

PlyData read_ply(const fs::path& file) {
  const std::string bytes = slurp(file);
  const std::size_t end = bytes.find("end_header\n");
  if (end == std::string::npos) throw std::runtime_error("no PLY header");
  std::istringstream header(bytes.substr(0, end));
  PlyData r;
  std::size_t vertices = 0;
  bool in_vertex = false;
  for (std::string line; std::getline(header, line);) {
    std::istringstream words(line);
    std::string a, b, c;
    words >> a >> b >> c;
    if (a == "element") in_vertex = b == "vertex", vertices = in_vertex ? std::stoull(c) : vertices;
    if (a == "property" && in_vertex) r.properties.push_back(c);
  }
  const std::size_t stride = 4 * r.properties.size();
  const char* data = bytes.data() + end + 11;
  for (std::size_t k = 0; k < vertices; ++k) {
    Vec3f x;
    std::memcpy(x.data(), data + k * stride, 12);
    r.mesh.positions.push_back(x);
    if (r.properties.size() == 8) {
      Vec2f t;
      std::memcpy(t.data(), data + k * stride + 24, 8);
      r.mesh.uvs.push_back(t);
    }
  }
  return r;
}

// Every Draco primitive of a GLB decoded: positions and TEXCOORD_0 (empty when absent), and
// the grid step of each as the attribute's quantization says.
struct DracoUvs {
  UvMesh mesh;
  nlohmann::json json;
  bool every_chunk_has_uvs = true;
};

DracoUvs read_draco_glb(const fs::path& file) {
  const std::string bytes = slurp(file);
  std::uint32_t json_bytes;
  std::memcpy(&json_bytes, bytes.data() + 12, 4);
  DracoUvs r;
  r.json = nlohmann::json::parse(bytes.substr(20, json_bytes));
  const std::size_t bin = 20 + json_bytes + 8;
  for (const auto& p : r.json["meshes"][0]["primitives"]) {
    const auto& ext = p["extensions"]["KHR_draco_mesh_compression"];
    const auto& view = r.json["bufferViews"][ext["bufferView"].get<int>()];
    draco::DecoderBuffer buffer;
    buffer.Init(bytes.data() + bin + view["byteOffset"].get<std::size_t>(),
                view["byteLength"].get<std::size_t>());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) throw std::runtime_error("Draco: " + decoded.status().error_msg_string());
    const draco::Mesh& mesh = *decoded.value();
    const draco::PointAttribute* pos = mesh.GetAttributeByUniqueId(ext["attributes"]["POSITION"].get<int>());
    const draco::PointAttribute* uv =
        ext["attributes"].contains("TEXCOORD_0")
            ? mesh.GetAttributeByUniqueId(ext["attributes"]["TEXCOORD_0"].get<int>())
            : nullptr;
    r.every_chunk_has_uvs = r.every_chunk_has_uvs && uv && p["attributes"].contains("TEXCOORD_0");
    for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
      Vec3f x;
      pos->GetMappedValue(i, x.data());
      r.mesh.positions.push_back(x);
      if (uv) {
        Vec2f t;
        uv->GetMappedValue(i, t.data());
        r.mesh.uvs.push_back(t);
      }
    }
  }
  return r;
}

std::array<std::uint32_t, 3> bits(const Vec3f& p) {
  std::array<std::uint32_t, 3> b;
  std::memcpy(b.data(), p.data(), 12);
  return b;
}

// The seams of a mesh as written: vertices that share their position bits, the sides of a
// seam. Their texture coordinates differ, except where one UV value's faces at a control
// vertex form separate runs (a vertex per run, uv_mesh.h): a few groups at most.
struct SeamGroups {
  std::size_t extra = 0;          // vertices beyond one per position
  std::size_t groups = 0;         // positions held by more than one vertex
  std::size_t repeating_uv = 0;   // of those, groups where two vertices have one UV
};

SeamGroups seam_groups(const UvMesh& m) {
  std::map<std::array<std::uint32_t, 3>, std::vector<std::size_t>> at;
  for (std::size_t k = 0; k < m.positions.size(); ++k) at[bits(m.positions[k])].push_back(k);
  SeamGroups g;
  for (const auto& [p, ks] : at) {
    if (ks.size() == 1) continue;
    g.extra += ks.size() - 1;
    ++g.groups;
    std::set<std::pair<float, float>> distinct;
    for (std::size_t k : ks) distinct.insert({m.uvs[k][0], m.uvs[k][1]});
    g.repeating_uv += distinct.size() < ks.size();
  }
  return g;
}

// ---- The writers' own parts, on made-up data. ----

TEST(UvVertex, GltfGetsOneMinusVInDoubleAndObjTheValueItself) {
  const Vec3r p{1, 2, 3}, n{0, 0, 1};
  const float g = 0.3f;  // a glTF v as read: the soup holds 1 - g, exact in double
  const Vec2r uv{0.25, 1.0 - double(g)};
  SampleSpan s;
  s.count = 1, s.positions = &p, s.normals = &n, s.uvs = &uv;
  const FloatVertex bottom = float_vertex(s, 0, UvOrigin::kBottom);
  const FloatVertex top = float_vertex(s, 0, UvOrigin::kTop);
  EXPECT_EQ(bottom.uv[0], 0.25f);
  EXPECT_EQ(bottom.uv[1], float(1.0 - double(g)));
  EXPECT_EQ(top.uv[0], 0.25f);
  EXPECT_EQ(top.uv[1], g) << "1 - (1 - g) gives the float read back exactly";
  s.uvs = nullptr;
  const FloatVertex none = float_vertex(s, 0, UvOrigin::kTop);
  EXPECT_EQ(none.uv[0], 0.0f);
  EXPECT_EQ(none.uv[1], 0.0f);
}

TEST(UvVertex, StoresThirtyTwoBytesWithUvsAndTwentyFourWithout) {
  const FloatVertex v{{1, 2, 3}, {0, 1, 0}, {0.5f, 0.75f}};
  unsigned char with[32] = {}, without[32] = {};
  store_vertex_le(with, v, true);
  store_vertex_le(without, v, false);
  float f[8];
  std::memcpy(f, with, 32);  // the test hosts are little-endian
  EXPECT_EQ(f[6], 0.5f);
  EXPECT_EQ(f[7], 0.75f);
  EXPECT_EQ(std::memcmp(with, without, 24), 0);
  for (int k = 24; k < 32; ++k) EXPECT_EQ(without[k], 0) << "byte " << k << " untouched";
  EXPECT_EQ(vertex_bytes(true), 32u);
  EXPECT_EQ(vertex_bytes(false), 24u);
}

// A chunk of 9 x 9 vertices in the unit square, uv = position scaled into [0.25, 0.75].
ChunkMesh grid_chunk(bool uvs) {
  ChunkMesh c;
  c.uvs = uvs;
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 8; ++i)
      c.vertices.push_back({{i / 8.0f, j / 8.0f, 0}, {0, 0, 1}, {0.25f + i / 16.0f, 0.25f + j / 17.0f}});
  for (std::uint32_t j = 0; j < 8; ++j)
    for (std::uint32_t i = 0; i < 8; ++i) {
      const std::uint32_t a = 9 * j + i, b = a + 1, cc = a + 10, d = a + 9;
      c.indices.insert(c.indices.end(), {a, b, cc, a, cc, d});
    }
  return c;
}

TEST(UvDraco, TexcoordsDecodeWithinHalfAStepOfTheSharedGrid) {
  const ChunkMesh chunk = grid_chunk(true);
  Bounds bounds;
  bounds.add(chunk.vertices);
  const DracoGrid grid = draco_grid(bounds);
  EXPECT_EQ(grid.uv_origin[0], 0.25f);
  EXPECT_EQ(grid.uv_origin[1], 0.25f);
  EXPECT_EQ(grid.uv_range, 0.5f);
  DracoOptions options;
  options.uv_bits = 8;  // coarse, so that a wrong grid would show
  EncodedChunk encoded;
  encode_chunk(chunk, grid, options, encoded);
  draco::DecoderBuffer buffer;
  buffer.Init(encoded.bytes.data(), encoded.bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  ASSERT_TRUE(decoded.ok());
  const draco::Mesh& mesh = *decoded.value();
  const draco::PointAttribute* pos = mesh.GetAttributeByUniqueId(kDracoPositionId);
  const draco::PointAttribute* uv = mesh.GetAttributeByUniqueId(kDracoTexcoordId);
  ASSERT_TRUE(pos && uv);
  EXPECT_EQ(uv->attribute_type(), draco::GeometryAttribute::TEX_COORD);
  EXPECT_EQ(uv->num_components(), 2);
  // Half a step of the grid, and float rounding of the dequantized value.
  const double half_step = grid.uv_range / ((1 << options.uv_bits) - 1) / 2 + 1e-6;
  ASSERT_EQ(mesh.num_points(), chunk.vertices.size());
  for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
    float x[3], t[2];
    pos->GetMappedValue(i, x);
    uv->GetMappedValue(i, t);
    // Positions are far apart on the grid: the nearest input vertex is the one encoded.
    const int ii = int(std::lround(x[0] * 8)), jj = int(std::lround(x[1] * 8));
    const FloatVertex& v = chunk.vertices[9 * jj + ii];
    EXPECT_LE(std::abs(t[0] - v.uv[0]), half_step);
    EXPECT_LE(std::abs(t[1] - v.uv[1]), half_step);
  }
}

TEST(UvDraco, AChunkWithoutUvsHasNoTexcoordAttribute) {
  const ChunkMesh chunk = grid_chunk(false);
  Bounds bounds;
  bounds.add(chunk.vertices);
  EncodedChunk encoded;
  encode_chunk(chunk, draco_grid(bounds), DracoOptions{}, encoded);
  draco::DecoderBuffer buffer;
  buffer.Init(encoded.bytes.data(), encoded.bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded.value()->num_attributes(), 2);
  EXPECT_EQ(decoded.value()->GetNamedAttribute(draco::GeometryAttribute::TEX_COORD), nullptr);
}

TEST(UvDraco, GridWithoutTexcoordsIsHarmless) {
  Bounds bounds;  // empty texture coordinate bounds, as for a mesh without them
  bounds.min = {0, 0, 0};
  bounds.max = {1, 2, 3};
  const DracoGrid grid = draco_grid(bounds);
  EXPECT_EQ(grid.uv_origin[0], 0.0f);
  EXPECT_EQ(grid.uv_range, 1.0f);
}

// Every format of a mesh without texture coordinates: none written.
TEST(UvOutput, AMeshWithoutUvsWritesNone) {
  const ControlMesh cube = load_mesh("data/cube.obj");
  TessellationOptions o;
  o.depth = 2;
  const Tessellator t(cube, o);
  ASSERT_FALSE(t.has_uvs());
  TempDir dir;
  write(t, dir / "a.glb", OutputFormat::kGlb);
  EXPECT_EQ(slurp(dir / "a.glb").find("TEXCOORD_0"), std::string::npos);
  EXPECT_TRUE(read_gltf_uvs(dir / "a.glb").uvs.empty());
  EXPECT_EQ(fs::file_size(dir / "a.glb"), predicted_glb_bytes(t));
  write(t, dir / "b.glb", OutputFormat::kGlb, DracoOptions{});
  const DracoUvs draco = read_draco_glb(dir / "b.glb");
  EXPECT_TRUE(draco.mesh.uvs.empty());
  EXPECT_EQ(draco.json.dump().find("TEXCOORD_0"), std::string::npos);
  write(t, dir / "c.obj", OutputFormat::kObj);
  const ObjText obj = read_obj_text(dir / "c.obj");
  EXPECT_TRUE(obj.mesh.uvs.empty());
  EXPECT_EQ(obj.corners_as_expected, obj.corners) << "corners a//a";
  write(t, dir / "d.ply", OutputFormat::kPly);
  const PlyData ply = read_ply(dir / "d.ply");
  EXPECT_EQ(ply.properties, (std::vector<std::string>{"x", "y", "z", "nx", "ny", "nz"}));
}

// ---- Tessellations with texture coordinates. ----

// spot.obj (Keenan Crane's cow): a closed mesh with UV seams.
struct SeamedCase {
  ControlMesh mesh = load_mesh("data/spot.obj");
  Tessellator tessellator;
  explicit SeamedCase(UvMode uv = UvMode::kBoundaries, int threads = 1)
      : tessellator(mesh, options(uv, threads)) {}
  static TessellationOptions options(UvMode uv, int threads) {
    TessellationOptions o;
    o.depth = 2;
    o.uv = uv;
    o.threads = threads;
    return o;
  }
  std::uint64_t welded_vertices() const {
    return LatticeNumbering(tessellator.welding_mesh(), tessellator.lattice_size()).vertex_count();
  }
  std::uint64_t unseamed_vertices() const {
    return LatticeNumbering(tessellator.quad_mesh(), tessellator.lattice_size()).vertex_count();
  }
};

TEST(UvOutput, GlbHasATexcoordPerVertexAndASideOfEverySeamAndIsValid) {
  const SeamedCase c;
  ASSERT_TRUE(c.tessellator.has_uvs());
  TempDir dir;
  const WriteResult r = write(c.tessellator, dir / "spot.glb", OutputFormat::kGlb);
  EXPECT_EQ(fs::file_size(dir / "spot.glb"), predicted_glb_bytes(c.tessellator)) << "exact";
  EXPECT_EQ(r.bytes, fs::file_size(dir / "spot.glb"));
  const UvMesh m = read_gltf_uvs(dir / "spot.glb");
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  EXPECT_EQ(m.positions.size(), c.welded_vertices());
  EXPECT_GT(c.welded_vertices(), c.unseamed_vertices()) << "spot has seams";
  const SeamGroups seams = seam_groups(m);
  EXPECT_EQ(seams.extra, c.welded_vertices() - c.unseamed_vertices())
      << "a seam vertex per side, nothing else at one position";
  EXPECT_GT(seams.groups, 0u);
  EXPECT_LE(seams.repeating_uv, c.mesh.soup.positions.size()) << "only at control vertices";
  EXPECT_LT(10 * seams.repeating_uv, seams.groups);
  const auto [code, report] = validate(dir / "spot.glb");
  EXPECT_EQ(code, 0) << report;
  EXPECT_NE(report.find("errors 0"), std::string::npos) << report;
}

TEST(UvOutput, EveryModeGivesAValidGlbWithATexcoordPerVertex) {
  TempDir dir;
  for (UvMode mode : kAllUvModes) {
    if (mode == UvMode::kNone) continue;
    SCOPED_TRACE(uv_mode_name(mode));
    const SeamedCase c(mode);
    ASSERT_TRUE(c.tessellator.has_uvs());
    write(c.tessellator, dir / "a.glb", OutputFormat::kGlb);
    const UvMesh m = read_gltf_uvs(dir / "a.glb");
    EXPECT_EQ(m.uvs.size(), c.welded_vertices());
    EXPECT_EQ(seam_groups(m).extra, c.welded_vertices() - c.unseamed_vertices());
    const auto [code, report] = validate(dir / "a.glb");
    EXPECT_EQ(code, 0) << report;
  }
}

TEST(UvOutput, GltfPartsCarryTexcoordsAndAreValid) {
  const SeamedCase c;
  ASSERT_TRUE(c.tessellator.has_uvs());
  TempDir dir;
  WriteOptions o;
  o.path = (dir / "spot.gltf").string();
  o.format = OutputFormat::kGltf;
  o.max_buffer_bytes = 64 << 10;  // several parts
  const WriteResult r = write_tessellation(c.tessellator, o);
  EXPECT_GT(r.buffers, 1u);
  const UvMesh m = read_gltf_uvs(dir / "spot.gltf");
  EXPECT_EQ(m.uvs.size(), m.positions.size());
  const auto [code, report] = validate(dir / "spot.gltf");
  EXPECT_EQ(code, 0) << report;
  EXPECT_NE(report.find("errors 0"), std::string::npos) << report;
}

TEST(UvOutput, ObjAndPlyHaveOneUvPerVertexAndGltfOneMinusV) {
  const SeamedCase c;
  ASSERT_TRUE(c.tessellator.has_uvs());
  TempDir dir;
  write(c.tessellator, dir / "a.obj", OutputFormat::kObj);
  write(c.tessellator, dir / "a.ply", OutputFormat::kPly);
  write(c.tessellator, dir / "a.glb", OutputFormat::kGlb);
  const ObjText obj = read_obj_text(dir / "a.obj");
  const PlyData ply = read_ply(dir / "a.ply");
  const UvMesh glb = read_gltf_uvs(dir / "a.glb");
  EXPECT_EQ(ply.properties, (std::vector<std::string>{"x", "y", "z", "nx", "ny", "nz", "s", "t"}));
  ASSERT_EQ(obj.mesh.positions.size(), c.welded_vertices());
  EXPECT_EQ(obj.mesh.uvs.size(), obj.mesh.positions.size());
  EXPECT_EQ(obj.normals, obj.mesh.positions.size());
  EXPECT_EQ(obj.corners_as_expected, obj.corners) << "corners a/a/a";
  ASSERT_EQ(ply.mesh.positions.size(), obj.mesh.positions.size());
  ASSERT_EQ(glb.positions.size(), obj.mesh.positions.size());
  EXPECT_EQ(seam_groups(ply.mesh).extra, c.welded_vertices() - c.unseamed_vertices());
  for (std::size_t k = 0; k < obj.mesh.positions.size(); ++k) {
    // The shortest text of a float reads back as the float: OBJ and PLY agree bit for bit.
    ASSERT_EQ(obj.mesh.uvs[k], ply.mesh.uvs[k]) << k;
    ASSERT_EQ(bits(ply.mesh.positions[k]), bits(glb.positions[k])) << k;
    EXPECT_EQ(glb.uvs[k][0], ply.mesh.uvs[k][0]);
    // Each is the double 1 - v, or v, rounded once: they differ by float rounding only.
    EXPECT_NEAR(glb.uvs[k][1], 1 - double(ply.mesh.uvs[k][1]), 1e-7);
  }
  EXPECT_LE(fs::file_size(dir / "a.obj"), predicted_output_bytes(c.tessellator, [] {
              WriteOptions o;
              o.format = OutputFormat::kObj;
              return o;
            }()));
}

TEST(UvOutput, DracoTexcoordsDecodeWithinHalfAStepInEveryChunk) {
  const SeamedCase c;
  ASSERT_TRUE(c.tessellator.has_uvs());
  TempDir dir;
  write(c.tessellator, dir / "plain.glb", OutputFormat::kGlb);
  DracoOptions d;
  d.chunk_vertices = 2000;  // several chunks, so the shared grid matters
  write(c.tessellator, dir / "draco.glb", OutputFormat::kGlb, d);
  const UvMesh plain = read_gltf_uvs(dir / "plain.glb");
  const DracoUvs draco = read_draco_glb(dir / "draco.glb");
  EXPECT_GT(draco.json["meshes"][0]["primitives"].size(), 1u);
  EXPECT_TRUE(draco.every_chunk_has_uvs);
  ASSERT_EQ(draco.mesh.uvs.size(), draco.mesh.positions.size());
  Bounds b;  // the grids, as the writer makes them from the whole surface
  for (std::size_t k = 0; k < plain.positions.size(); ++k) {
    FloatVertex v{{plain.positions[k][0], plain.positions[k][1], plain.positions[k][2]},
                  {0, 0, 1},
                  {plain.uvs[k][0], plain.uvs[k][1]}};
    b.add(std::span(&v, 1));
  }
  const DracoGrid grid = draco_grid(b);
  // Half a step of each grid, and the float rounding of Draco's dequantization.
  const double position_half = grid.range / ((1 << d.position_bits) - 1) / 2 + 1e-6;
  const double uv_half = grid.uv_range / ((1 << d.uv_bits) - 1) / 2 + 1e-6;
  // Match each decoded point to the plain vertices at its quantized position (the sides of a
  // seam share it): one of them has a texture coordinate within half a step.
  std::map<std::array<std::int64_t, 3>, std::vector<std::size_t>> cells;
  auto cell = [&](const Vec3f& p) {
    std::array<std::int64_t, 3> k;
    for (int a = 0; a < 3; ++a) k[a] = std::llround((p[a] - grid.origin[a]) / (2 * position_half));
    return k;
  };
  for (std::size_t k = 0; k < plain.positions.size(); ++k) cells[cell(plain.positions[k])].push_back(k);
  std::size_t matched = 0;
  for (std::size_t k = 0; k < draco.mesh.positions.size(); ++k) {
    const auto q = cell(draco.mesh.positions[k]);
    double best = 1e9;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find({q[0] + dx, q[1] + dy, q[2] + dz});
          if (it == cells.end()) continue;
          for (std::size_t v : it->second) {
            double dp = 0;
            for (int a = 0; a < 3; ++a) dp = std::max(dp, std::abs(double(plain.positions[v][a]) - draco.mesh.positions[k][a]));
            if (dp > position_half) continue;
            best = std::min(best, std::max(std::abs(double(plain.uvs[v][0]) - draco.mesh.uvs[k][0]),
                                           std::abs(double(plain.uvs[v][1]) - draco.mesh.uvs[k][1])));
          }
        }
    matched += best <= uv_half;
  }
  EXPECT_EQ(matched, draco.mesh.positions.size());
  const auto [code, report] = validate(dir / "draco.glb");
  EXPECT_EQ(code, 0) << report;
  EXPECT_NE(report.find("errors 0"), std::string::npos) << report;
}

// data/cube.obj with each face on a UV square of its own, side by side: every edge a seam.
ControlMesh cube_of_islands() {
  std::ostringstream text;
  text << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n"
          "v -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n";
  const int faces[6][4] = {{1, 4, 3, 2}, {5, 6, 7, 8}, {1, 2, 6, 5},
                           {3, 4, 8, 7}, {1, 5, 8, 4}, {2, 3, 7, 6}};
  for (int f = 0; f < 6; ++f) {
    for (int k = 0; k < 4; ++k) text << "vt " << f + (k == 1 || k == 2) << " " << (k >= 2) << "\n";
    text << "f";
    for (int k = 0; k < 4; ++k) text << " " << faces[f][k] << "/" << 4 * f + k + 1;
    text << "\n";
  }
  std::istringstream in(text.str());
  return build_control_mesh(read_obj(in, "islands.obj"));
}

// Draco chunks that are bands of rows of one face take their border samples from the owner
// face of the welding mesh: with every edge a seam, each face owns its whole lattice.
TEST(UvOutput, DracoBandsOfACubeOfIslandsKeepEveryFaceWhole) {
  const ControlMesh cube = cube_of_islands();
  TessellationOptions o;
  o.depth = 4;
  o.uv = UvMode::kLinear;
  const Tessellator t(cube, o);
  ASSERT_TRUE(t.has_uvs());
  const int n = t.lattice_size();
  const std::uint64_t per_face = std::uint64_t(n + 1) * (n + 1);
  EXPECT_EQ(LatticeNumbering(t.welding_mesh(), n).vertex_count(), 6 * per_face);
  TempDir dir;
  write(t, dir / "plain.glb", OutputFormat::kGlb);
  const UvMesh plain = read_gltf_uvs(dir / "plain.glb");
  ASSERT_EQ(plain.positions.size(), 6 * per_face);
  const SeamGroups seams = seam_groups(plain);
  EXPECT_EQ(seams.extra, 6 * per_face - LatticeNumbering(t.quad_mesh(), n).vertex_count());
  EXPECT_EQ(seams.repeating_uv, 0u);
  DracoOptions d;
  d.chunk_vertices = 4 * (n + 1);  // bands of 3 rows
  write(t, dir / "draco.glb", OutputFormat::kGlb, d);
  const DracoUvs draco = read_draco_glb(dir / "draco.glb");
  EXPECT_TRUE(draco.every_chunk_has_uvs);
  EXPECT_GT(draco.json["meshes"][0]["primitives"].size(), 6u);
  // Linear UVs on the unit squares: each decoded (u, 1 - v) is within half a step of a lattice
  // point's, u = face + i / n and v = j / n.
  const double half = 6.0 / ((1 << d.uv_bits) - 1) / 2 + 1e-6;
  for (const Vec2f& uv : draco.mesh.uvs) {
    const double u = uv[0] * n, v = (1 - double(uv[1])) * n;
    EXPECT_LE(std::abs(u - std::round(u)) / n, half) << uv[0];
    EXPECT_LE(std::abs(v - std::round(v)) / n, half) << uv[1];
  }
  const auto [code, report] = validate(dir / "draco.glb");
  EXPECT_EQ(code, 0) << report;
}

// glTF in, glTF out: the reader's 1 - v and the writer's 1 - v cancel exactly, so where linear
// UVs keep the input's values (the control mesh's corners) the output has the input's floats.
TEST(UvOutput, GltfTexcoordsComeBackBitForBitThroughLinearMode) {
  const fs::path input = source_path("tests/data/io/gltf/BoxTextured.glb");
  const std::vector<Vec2f> in = read_gltf_uvs(input).uvs;  // the file's floats
  ASSERT_FALSE(in.empty());
  const ControlMesh box = build_control_mesh(read_input(input.string(), std::nullopt));
  TessellationOptions o;
  o.depth = 1;
  o.uv = UvMode::kLinear;
  const Tessellator t(box, o);
  ASSERT_TRUE(t.has_uvs());
  TempDir dir;
  write(t, dir / "box.glb", OutputFormat::kGlb);
  std::set<std::pair<float, float>> out;
  for (const Vec2f& uv : read_gltf_uvs(dir / "box.glb").uvs) out.insert({uv[0], uv[1]});
  for (const Vec2f& uv : in) EXPECT_TRUE(out.count({uv[0], uv[1]})) << uv[0] << " " << uv[1];
}

TEST(UvOutput, BytesAreTheSameForEveryThreadCount) {
  const SeamedCase one(UvMode::kBoundaries, 1), two(UvMode::kBoundaries, 2);
  ASSERT_TRUE(one.tessellator.has_uvs());
  TempDir dir;
  for (OutputFormat f : {OutputFormat::kGlb, OutputFormat::kObj, OutputFormat::kPly}) {
    const std::string ext = output_format_name(f);
    write(one.tessellator, dir / ("1." + ext), f);
    write(two.tessellator, dir / ("2." + ext), f);
    EXPECT_EQ(slurp(dir / ("1." + ext)), slurp(dir / ("2." + ext))) << ext;
  }
}

TEST(UvOutput, UvModeNoneDropsThem) {
  const SeamedCase c(UvMode::kNone);
  EXPECT_FALSE(c.tessellator.has_uvs());
  TempDir dir;
  write(c.tessellator, dir / "a.obj", OutputFormat::kObj);
  EXPECT_TRUE(read_obj_text(dir / "a.obj").mesh.uvs.empty());
}

// ---- The command line. ----

class UvCli : public CliTest {};

TEST_F(UvCli, EveryModeNameIsAccepted) {
  for (UvMode m : kAllUvModes) {
    const CliRun r = fdtess("tessellate " + testing::source_word("data/cube.obj") + " -d 1 -o a.glb --uv " + uv_mode_name(m));
    EXPECT_EQ(r.exit_code, 0) << uv_mode_name(m) << ": " << r.err;
  }
}

TEST_F(UvCli, AnUnknownModeIsAUsageErrorOnOneLine) {
  for (const char* command : {"tessellate", "batch"}) {
    const std::string out = std::string(command) == "batch" ? " --out-dir out" : " -o a.glb";
    const CliRun r = fdtess(std::string(command) + " " + testing::source_word("data/cube.obj") + out + " --uv bogus");
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_EQ(testing::lines_of(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find("--uv"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(file("a.glb")));
  }
}

TEST_F(UvCli, UvNoneWritesNoneAndStatsSaySo) {
  const std::string spot = testing::source_word("data/spot.obj");
  CliRun r = fdtess("tessellate " + spot + " -d 1 -o a.obj --uv none --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(file("a.obj")).find("\nvt "), std::string::npos);
  nlohmann::json stats = nlohmann::json::parse(testing::lines_of(r.err).back());
  EXPECT_EQ(stats["uv"], false);
  EXPECT_EQ(stats["uv_mode"], "none");
  r = fdtess("tessellate " + spot + " -d 1 -o a.glb --uv none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(file("a.glb")).find("TEXCOORD_0"), std::string::npos);
}

TEST_F(UvCli, StatsReportTheDefaultMode) {
  const CliRun r = fdtess("tessellate " + testing::source_word("data/cube.obj") + " -d 1 -o a.ply --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json stats = nlohmann::json::parse(testing::lines_of(r.err).back());
  EXPECT_EQ(stats["uv"], false) << "cube.obj has no vt";
  EXPECT_EQ(stats["uv_mode"], "boundaries");
}

TEST_F(UvCli, SpotWritesTexcoordsByDefault) {
  const std::string spot = testing::source_word("data/spot.obj");
  const CliRun r = fdtess("tessellate " + spot + " -d 1 -o a.obj --stats");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json stats = nlohmann::json::parse(testing::lines_of(r.err).back());
  EXPECT_EQ(stats["uv"], true);
  EXPECT_EQ(stats["uv_mode"], "boundaries");
  EXPECT_GT(stats["uv_seam_edges"].get<int>(), 0);
  EXPECT_NE(slurp(file("a.obj")).find("\nvt "), std::string::npos);
}

// To a pipe: .gltf with data URIs after a bounds pass, Draco through its spill file.
TEST_F(UvCli, PipedGltfAndDracoWithTexcoordsAreValid) {
  const std::string spot = testing::source_word("data/spot.obj");
  for (const char* options : {"--format gltf", "--draco", "--draco --format gltf"}) {
    SCOPED_TRACE(options);
    const CliRun r = sh(testing::fdtess_word() + " tessellate " + spot + " -d 2 -o - " + options + " > out");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const bool glb = std::string(options).find("gltf") == std::string::npos;
    fs::rename(file("out"), file(glb ? "out.glb" : "out.gltf"));
    const fs::path path = file(glb ? "out.glb" : "out.gltf");
    EXPECT_NE(slurp(path).find("TEXCOORD_0"), std::string::npos);
    const auto [code, report] = validate(path);
    EXPECT_EQ(code, 0) << report;
    EXPECT_NE(report.find("errors 0"), std::string::npos) << report;
    fs::remove(path);
  }
}

TEST_F(UvCli, InfoCountsTheSeamEdgesTheTessellatorCuts) {
  const std::string spot = testing::source_word("data/spot.obj");
  const CliRun info = fdtess("info --json " + spot);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["texture_coordinates"], true);
  const CliRun run = fdtess("tessellate " + spot + " -d 1 -o a.glb --stats");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json stats = nlohmann::json::parse(testing::lines_of(run.err).back());
  EXPECT_EQ(j["uv_seam_edges"], stats["uv_seam_edges"]);
  const CliRun cube = fdtess("info --json " + testing::source_word("data/cube.obj"));
  const nlohmann::json c = nlohmann::json::parse(cube.out);
  EXPECT_EQ(c["texture_coordinates"], false);
  EXPECT_TRUE(c["uv_seam_edges"].is_null());
}

}  // namespace
}  // namespace fdtess
