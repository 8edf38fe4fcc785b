// The glTF writers (src/out/gltf_writer.h), checked by real clients: the Khronos glTF-Validator
// (tests/validator, installed by scripts/setup) must report no error and no warning, and
// tinygltf reads the files back for counts, bounds, watertightness and the sample values.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/tinygltf_config.h"

#include "out/lattice_numbering.h"
#include "out/mesh_writer.h"
#include "file_test_support.h"
#include "tess_test_support.h"
#include "util/error.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;
using testing::CollectingSink;
using testing::load_mesh;
using testing::source_path;
using testing::slurp;
using testing::TempDir;

struct Validation {
  int exit_code = -1;
  std::string report;
};

// Runs tests/validator/validate.js on `file`: exit code 0 means no error and no warning.
Validation validate(const fs::path& file) {
  const fs::path log = file.string() + ".validation";
  const std::string command = "node '" + source_path("tests/validator/validate.js") + "' '" +
                              file.string() + "' >'" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  Validation v;
  v.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  v.report = slurp(log);
  fs::remove(log);
  return v;
}

#define EXPECT_VALID(file)                                                                   \
  do {                                                                                       \
    const Validation v_ = validate(file);                                                    \
    EXPECT_EQ(v_.exit_code, 0) << "glTF-Validator on " << (file) << " (exit 127: node not "  \
                               << "found; 101: validator not installed, run scripts/setup):\n" \
                               << v_.report;                                                 \
    EXPECT_NE(v_.report.find("errors 0 warnings 0"), std::string::npos) << v_.report;        \
  } while (0)

// A triangle mesh as read back: float positions and normals, indices widened.
struct ReadMesh {
  std::vector<std::array<float, 3>> positions, normals;
  std::vector<std::uint32_t> indices;
  std::array<double, 3> min{}, max{};
  int index_component = 0;
  std::size_t primitives = 0;
};

template <class T>
const T* element(const tinygltf::Model& m, int accessor_index, std::size_t k) {
  const tinygltf::Accessor& a = m.accessors[accessor_index];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  const std::size_t stride = a.ByteStride(v);
  return reinterpret_cast<const T*>(m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset +
                                    k * stride);
}

// Reads a .glb or .gltf with tinygltf; all primitives are appended into one mesh.
ReadMesh read_gltf(const fs::path& file) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok = file.extension() == ".glb"
                      ? loader.LoadBinaryFromFile(&model, &err, &warn, file.string())
                      : loader.LoadASCIIFromFile(&model, &err, &warn, file.string());
  if (!ok) throw std::runtime_error("tinygltf: " + err);
  ReadMesh r;
  if (model.meshes.size() != 1) throw std::runtime_error("expected one mesh");
  for (const tinygltf::Primitive& p : model.meshes[0].primitives) {
    const int pos = p.attributes.at("POSITION"), nor = p.attributes.at("NORMAL");
    const tinygltf::Accessor& pa = model.accessors[pos];
    const std::uint32_t base = static_cast<std::uint32_t>(r.positions.size());
    for (std::size_t k = 0; k < pa.count; ++k) {
      const float* x = element<float>(model, pos, k);
      const float* n = element<float>(model, nor, k);
      r.positions.push_back({x[0], x[1], x[2]});
      r.normals.push_back({n[0], n[1], n[2]});
    }
    if (r.primitives == 0)
      for (int a = 0; a < 3; ++a) r.min[a] = pa.minValues[a], r.max[a] = pa.maxValues[a];
    const tinygltf::Accessor& ia = model.accessors[p.indices];
    r.index_component = ia.componentType;
    for (std::size_t k = 0; k < ia.count; ++k) {
      const std::uint32_t i = ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
                                  ? *element<std::uint16_t>(model, p.indices, k)
                                  : *element<std::uint32_t>(model, p.indices, k);
      r.indices.push_back(base + i);
    }
    ++r.primitives;
  }
  return r;
}

struct EdgeCheck {
  std::size_t boundary = 0, shared_twice_same_way = 0, over_two = 0;
};

// Every undirected edge's uses; a watertight oriented surface uses each once in each direction.
EdgeCheck check_edges(const std::vector<std::uint32_t>& indices) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) ++directed[{indices[t + k], indices[t + (k + 1) % 3]}];
  EdgeCheck c;
  for (const auto& [e, count] : directed) {
    const auto back = directed.find({e.second, e.first});
    const int reverse = back == directed.end() ? 0 : back->second;
    if (count > 1) ++c.shared_twice_same_way;
    if (count + reverse > 2) ++c.over_two;
    if (reverse == 0) ++c.boundary;
  }
  return c;
}

std::size_t duplicate_positions(std::vector<std::array<float, 3>> p) {
  std::sort(p.begin(), p.end());
  return static_cast<std::size_t>(p.end() - std::unique(p.begin(), p.end())) ;
}

struct MeshCase {
  std::string mesh;
  bool closed;
  int low_depth;  // 0 for an all-quad mesh, else 1
};

const MeshCase kCases[] = {{"data/cube.obj", true, 0},
                           {"data/torus_4x4.obj", true, 0},
                           {"data/tri_ngon.obj", true, 1},
                           {"data/open_grid.obj", false, 0}};

WriteResult write(const Tessellator& t, const fs::path& path, OutputFormat format,
                  std::uint64_t max_buffer = kMaxGltfBufferBytes) {
  WriteOptions o;
  o.path = path.string();
  o.format = format;
  o.max_buffer_bytes = max_buffer;
  return write_tessellation(t, o);
}

TEST(WriterGltf, BundledMeshesAreValidAtSeveralDepths) {
  TempDir dir;
  for (const MeshCase& c : kCases) {
    const ControlMesh control = load_mesh(c.mesh);
    for (int depth : {c.low_depth, 2, 4}) {
      SCOPED_TRACE(c.mesh + " depth " + std::to_string(depth));
      const Tessellator t(control, {depth, BoundaryMode::kEdgeAndCorner, true});
      const std::string stem = fs::path(c.mesh).stem().string() + "_" + std::to_string(depth);
      write(t, dir / (stem + ".glb"), OutputFormat::kGlb);
      write(t, dir / (stem + ".gltf"), OutputFormat::kGltf);
      EXPECT_TRUE(fs::exists(dir / (stem + ".bin")));
      EXPECT_VALID(dir / (stem + ".glb"));
      EXPECT_VALID(dir / (stem + ".gltf"));
    }
  }
}

// Counts V + E(N-1) + F(N-1)^2 and 2 F N^2, exact bounds, closed and 2-manifold output.
TEST(WriterGlb, ReadsBackWatertightWithTheTopologysCounts) {
  TempDir dir;
  for (const MeshCase& c : kCases) {
    const ControlMesh control = load_mesh(c.mesh);
    for (int depth : {c.low_depth, 1, 3}) {
      SCOPED_TRACE(c.mesh + " depth " + std::to_string(depth));
      const Tessellator t(control, {depth, BoundaryMode::kEdgeAndCorner, true});
      const fs::path file = dir / "out.glb";
      const WriteResult w = write(t, file, OutputFormat::kGlb);
      EXPECT_EQ(w.bytes, fs::file_size(file));
      EXPECT_EQ(w.bytes, predicted_glb_bytes(t));
      EXPECT_FALSE(w.bounds_pass);  // a regular file: bounds patched in
      const ReadMesh r = read_gltf(file);

      const SurfaceMesh& q = t.quad_mesh().mesh;
      const std::uint64_t n = t.lattice_size(), m = n - 1;
      EXPECT_EQ(r.positions.size(), q.num_vertices() + q.num_edges() * m + q.num_faces() * m * m);
      EXPECT_EQ(r.indices.size(), 3 * 2 * q.num_faces() * n * n);
      EXPECT_EQ(w.vertices, r.positions.size());
      EXPECT_EQ(w.triangles * 3, r.indices.size());

      std::array<float, 3> lo = r.positions[0], hi = r.positions[0];
      for (const auto& p : r.positions)
        for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(static_cast<float>(r.min[a]), lo[a]);
        EXPECT_EQ(static_cast<float>(r.max[a]), hi[a]);
      }
      for (const auto& nrm : r.normals)
        EXPECT_NEAR(std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]), 1.0, 1e-6);

      EXPECT_EQ(duplicate_positions(r.positions), 0u);
      const EdgeCheck e = check_edges(r.indices);
      EXPECT_EQ(e.over_two, 0u);
      EXPECT_EQ(e.shared_twice_same_way, 0u) << "inconsistent winding";
      if (c.closed) {
        EXPECT_EQ(e.boundary, 0u);
      } else {
        // The open grid's boundary: 12 control edges of N lattice edges each.
        EXPECT_EQ(e.boundary, 12 * n);
      }
    }
  }
}

// Every vertex written is the float32 of its owner's sample; shared samples agree with the
// other faces' samples to rounding.
TEST(WriterGlb, PositionsAreTheTessellatorsSamples) {
  TempDir dir;
  for (const MeshCase& c : kCases) {
    SCOPED_TRACE(c.mesh);
    const ControlMesh control = load_mesh(c.mesh);
    const Tessellator t(control, {2, BoundaryMode::kEdgeAndCorner, true});
    write(t, dir / "out.glb", OutputFormat::kGlb);
    const ReadMesh r = read_gltf(dir / "out.glb");
    CollectingSink sink;
    t.run(sink);
    const int n = t.lattice_size();
    const LatticeNumbering numbering(t.quad_mesh(), n);
    for (std::uint32_t f = 0; f < t.faces(); ++f) {
      const LatticeNumbering::FaceIndices face(numbering, f);
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          const Vec3r s = sink.all().at({f, i, j}).position, sn = sink.all().at({f, i, j}).normal;
          const auto& p = r.positions.at(face.index(i, j));
          const auto& pn = r.normals.at(face.index(i, j));
          if (numbering.owns(f, i, j)) {
            EXPECT_EQ(p[0], float(s.x));
            EXPECT_EQ(p[1], float(s.y));
            EXPECT_EQ(p[2], float(s.z));
            EXPECT_EQ(pn[0], float(sn.x));
          } else {
            constexpr double kSharedTolerance = 1e-6;  // float32 rounding of values near 1
            EXPECT_NEAR(p[0], s.x, kSharedTolerance);
            EXPECT_NEAR(p[1], s.y, kSharedTolerance);
            EXPECT_NEAR(p[2], s.z, kSharedTolerance);
          }
        }
    }
  }
}

TEST(WriterGlb, IndicesAreUint16WhereTheyFit) {
  TempDir dir;
  const ControlMesh control = load_mesh("data/torus_4x4.obj");
  // 16 faces of 64 x 64 quads: 65536 vertices, one more than uint16 can index.
  for (auto [depth, component] : {std::pair{5, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                  std::pair{6, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT}}) {
    const Tessellator t(control, {depth, BoundaryMode::kEdgeAndCorner, true});
    write(t, dir / "out.glb", OutputFormat::kGlb);
    EXPECT_EQ(read_gltf(dir / "out.glb").index_component, component) << "depth " << depth;
    EXPECT_VALID(dir / "out.glb");
  }
}

TEST(WriterGlb, OutputIsByteIdenticalFromRunToRun) {
  TempDir dir;
  const ControlMesh control = load_mesh("data/tri_ngon.obj");
  const Tessellator t(control, {3, BoundaryMode::kEdgeAndCorner, true});
  write(t, dir / "a.glb", OutputFormat::kGlb);
  write(t, dir / "b.glb", OutputFormat::kGlb);
  EXPECT_EQ(slurp(dir / "a.glb"), slurp(dir / "b.glb"));
  const std::string glb = slurp(dir / "a.glb");
  EXPECT_NE(glb.find("\"generator\":\"fdtess "), std::string::npos);
  EXPECT_EQ(glb.size() % 4, 0u);
}

TEST(WriterGlb, AGlbPastFourGiBIsRefusedBeforeAnyWork) {
  TempDir dir;
  const ControlMesh control = load_mesh("data/torus_4x4.obj");
  const Tessellator t(control, {12, BoundaryMode::kEdgeAndCorner, true});
  EXPECT_GT(predicted_glb_bytes(t), kMaxGlbBytes);
  try {
    write(t, dir / "big.glb", OutputFormat::kGlb);
    FAIL() << "a GLB over 4 GiB was not refused";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(".gltf"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

// A .gltf whose buffer would pass the limit is cut into parts: one primitive and one .bin each,
// every part valid and the whole still the full tessellation.
TEST(WriterGltf, LargeOutputsAreSplitIntoSeveralBuffers) {
  TempDir dir;
  const ControlMesh control = load_mesh("data/torus_4x4.obj");
  const Tessellator t(control, {4, BoundaryMode::kEdgeAndCorner, true});
  const std::uint64_t limit = 40000;
  const WriteResult w = write(t, dir / "split.gltf", OutputFormat::kGltf, limit);
  EXPECT_GT(w.buffers, 2u);
  for (std::size_t p = 0; p < w.buffers; ++p) {
    const fs::path bin = dir / (p ? "split-" + std::to_string(p) + ".bin" : "split.bin");
    ASSERT_TRUE(fs::exists(bin)) << bin;
    EXPECT_LE(fs::file_size(bin), limit);
  }
  EXPECT_VALID(dir / "split.gltf");
  const ReadMesh r = read_gltf(dir / "split.gltf");
  EXPECT_EQ(r.primitives, w.buffers);
  EXPECT_EQ(r.indices.size(), 3 * 2 * 16 * 16 * 16u);
  EXPECT_EQ(w.triangles, 2 * 16 * 16 * 16u);
}

TEST(WriterGltf, ABinNameWithSpacesIsPercentEncodedInTheUri) {
  TempDir dir;
  const ControlMesh control = load_mesh("data/cube.obj");
  const Tessellator t(control, {1, BoundaryMode::kEdgeAndCorner, true});
  write(t, dir / "my cube.gltf", OutputFormat::kGltf);
  EXPECT_TRUE(fs::exists(dir / "my cube.bin"));
  EXPECT_NE(slurp(dir / "my cube.gltf").find("\"uri\":\"my%20cube.bin\""), std::string::npos);
  EXPECT_VALID(dir / "my cube.gltf");
}

TEST(WriterGltf, AFailedWriteLeavesTheTargetAndNoTemporary) {
  TempDir dir;
  const ControlMesh control = load_mesh("data/cube.obj");
  const Tessellator t(control, {1, BoundaryMode::kEdgeAndCorner, true});
  fs::create_directory(dir / "out.bin");  // the .bin cannot be created where it must go
  { std::ofstream(dir / "out.gltf") << "previous"; }
  EXPECT_THROW(write(t, dir / "out.gltf", OutputFormat::kGltf), OutputError);
  EXPECT_EQ(slurp(dir / "out.gltf"), "previous");
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

}  // namespace
}  // namespace fdtess
