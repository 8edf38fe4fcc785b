// The OBJ and PLY writers (src/out/obj_writer.h, ply_writer.h), read back: OBJ through
// fdtess's own OBJ reader and control-mesh builder (so the output must be a 2-manifold surface),
// PLY through a small binary reader here.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/obj_reader.h"
#include "mesh/control_mesh.h"
#include "out/mesh_writer.h"
#include "file_test_support.h"
#include "tess_test_support.h"

namespace fdtess {
namespace {

namespace fs = std::filesystem;
using testing::load_mesh;
using testing::slurp;
using testing::TempDir;

WriteResult write(const Tessellator& t, const fs::path& path, OutputFormat format,
                  bool triangles = false) {
  WriteOptions o;
  o.path = path.string();
  o.format = format;
  o.triangles = triangles;
  return write_tessellation(t, o);
}

struct Case {
  std::string mesh;
  bool closed;
};
const Case kCases[] = {{"data/cube.obj", true},
                       {"data/torus_4x4.obj", true},
                       {"data/tri_ngon.obj", true},
                       {"data/open_grid.obj", false}};

TEST(WriterObj, ReadsBackAsAManifoldMeshWithTheRightCounts) {
  TempDir dir;
  for (const Case& c : kCases) {
    for (bool triangles : {false, true}) {
      SCOPED_TRACE(c.mesh + (triangles ? " triangles" : " quads"));
      const ControlMesh control = load_mesh(c.mesh);
      const Tessellator t(control, {2, BoundaryMode::kEdgeAndCorner, true});
      const WriteResult w = write(t, dir / "out.obj", OutputFormat::kObj, triangles);
      EXPECT_EQ(w.bytes, fs::file_size(dir / "out.obj"));
      const PolygonSoup soup = read_obj_file((dir / "out.obj").string());
      const std::uint64_t n = t.lattice_size(), quads = t.faces() * n * n;
      EXPECT_EQ(soup.positions.size(), w.vertices);
      EXPECT_EQ(soup.faces(), triangles ? 2 * quads : quads);
      for (std::size_t f = 0; f < soup.faces(); ++f) ASSERT_EQ(soup.face_size(f), triangles ? 3u : 4u);

      const SoupTopology topology = analyse_soup_topology(soup);
      EXPECT_TRUE(topology.manifold());
      EXPECT_EQ(topology.misoriented_faces, 0u);
      EXPECT_EQ(topology.unreferenced_vertices, 0u);
      EXPECT_EQ(topology.boundary_edges, c.closed ? 0u : 12 * n);
      EXPECT_EQ(topology.components, 1u);
    }
  }
}

// The OBJ's numbers are the GLB's float32 values, written exactly.
TEST(WriterObj, NumbersReadBackAsTheSameFloats) {
  TempDir dir;
  const ControlMesh control = load_mesh("data/tri_ngon.obj");
  const Tessellator t(control, {3, BoundaryMode::kEdgeAndCorner, true});
  write(t, dir / "out.obj", OutputFormat::kObj);
  write(t, dir / "out.ply", OutputFormat::kPly);
  const PolygonSoup soup = read_obj_file((dir / "out.obj").string());
  const std::string ply = slurp(dir / "out.ply");
  const std::size_t body = ply.find("end_header\n") + 11;
  ASSERT_EQ(ply.size() - body >= soup.positions.size() * 24, true);
  for (std::size_t v = 0; v < soup.positions.size(); ++v) {
    float p[3];
    std::memcpy(p, ply.data() + body + 24 * v, 12);
    for (int a = 0; a < 3; ++a) ASSERT_EQ(static_cast<float>(soup.positions[v][a]), p[a]) << v;
  }
  // Each vertex is a `v` line and its `vn` line, so the two share their index.
  const std::string obj = slurp(dir / "out.obj");
  const std::size_t second = obj.find('\n') + 1, third = obj.find('\n', second) + 1;
  EXPECT_EQ(obj.compare(second, 2, "v "), 0);
  EXPECT_EQ(obj.compare(third, 3, "vn "), 0);
}

// A minimal reader of fdtess's PLY: the header, then vertices and face lists.
struct Ply {
  std::uint64_t vertices = 0, faces = 0;
  std::vector<std::array<float, 6>> vertex;
  std::vector<std::vector<std::uint32_t>> face;
};

Ply read_ply(const std::string& bytes) {
  Ply p;
  const std::size_t end = bytes.find("end_header\n");
  if (bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0) != 0 || end == std::string::npos)
    throw std::runtime_error("not a binary little-endian PLY");
  std::istringstream header(bytes.substr(0, end));
  std::string line;
  while (std::getline(header, line)) {
    if (line.rfind("element vertex ", 0) == 0) p.vertices = std::stoull(line.substr(15));
    if (line.rfind("element face ", 0) == 0) p.faces = std::stoull(line.substr(13));
  }
  std::size_t at = end + 11;
  for (std::uint64_t v = 0; v < p.vertices; ++v, at += 24) {
    std::array<float, 6> x;
    std::memcpy(x.data(), bytes.data() + at, 24);
    p.vertex.push_back(x);
  }
  for (std::uint64_t f = 0; f < p.faces; ++f) {
    const int count = static_cast<unsigned char>(bytes.at(at++));
    std::vector<std::uint32_t> corners(count);
    std::memcpy(corners.data(), bytes.data() + at, 4 * count);
    at += 4 * count;
    p.face.push_back(corners);
  }
  if (at != bytes.size()) throw std::runtime_error("PLY size does not match its header");
  return p;
}

TEST(WriterPly, ReadsBackWithTheRightCountsAndIndices) {
  TempDir dir;
  for (const Case& c : kCases) {
    for (bool triangles : {false, true}) {
      SCOPED_TRACE(c.mesh + (triangles ? " triangles" : " quads"));
      const ControlMesh control = load_mesh(c.mesh);
      const Tessellator t(control, {3, BoundaryMode::kEdgeAndCorner, true});
      const WriteResult w = write(t, dir / "out.ply", OutputFormat::kPly, triangles);
      const Ply ply = read_ply(slurp(dir / "out.ply"));
      const std::uint64_t n = t.lattice_size(), quads = t.faces() * n * n;
      EXPECT_EQ(ply.vertices, w.vertices);
      EXPECT_EQ(ply.faces, triangles ? 2 * quads : quads);
      std::vector<bool> used(ply.vertices, false);
      for (const auto& face : ply.face) {
        ASSERT_EQ(face.size(), triangles ? 3u : 4u);
        for (std::uint32_t v : face) {
          ASSERT_LT(v, ply.vertices);
          used[v] = true;
        }
      }
      for (bool u : used) EXPECT_TRUE(u);
      for (const auto& v : ply.vertex)
        EXPECT_NEAR(v[3] * v[3] + v[4] * v[4] + v[5] * v[5], 1.0, 1e-6);
    }
  }
}

// The same faces in PLY and OBJ, corner for corner (OBJ counts from 1).
TEST(WriterPly, FacesMatchTheObjOutput) {
  TempDir dir;
  const ControlMesh control = load_mesh("data/cube.obj");
  const Tessellator t(control, {2, BoundaryMode::kEdgeAndCorner, true});
  write(t, dir / "out.ply", OutputFormat::kPly);
  write(t, dir / "out.obj", OutputFormat::kObj);
  const Ply ply = read_ply(slurp(dir / "out.ply"));
  const PolygonSoup soup = read_obj_file((dir / "out.obj").string());
  ASSERT_EQ(ply.face.size(), soup.faces());
  for (std::size_t f = 0; f < soup.faces(); ++f)
    for (std::size_t k = 0; k < 4; ++k)
      ASSERT_EQ(ply.face[f][k], soup.face_vertices[soup.face_offsets[f] + k]) << f;
}

}  // namespace
}  // namespace fdtess
