// add_manifold_faces builds the mesh CGAL's add_face builds from the same faces, halfedge for
// halfedge, and refuses faces that are not an oriented manifold mesh.
#include <gtest/gtest.h>

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesh/manifold_builder.h"
#include "tess_test_support.h"
#include "util/error.h"

namespace fdtess {
namespace {

using testing::source_path;

struct Faces {
  std::vector<std::uint32_t> offsets{0}, corners;
  void add(std::initializer_list<std::uint32_t> face) {
    corners.insert(corners.end(), face.begin(), face.end());
    offsets.push_back(static_cast<std::uint32_t>(corners.size()));
  }
  FaceCorners view() const { return {offsets, corners}; }
  std::vector<std::vector<std::uint32_t>> polygons() const {
    std::vector<std::vector<std::uint32_t>> p;
    for (std::size_t f = 0; f + 1 < offsets.size(); ++f)
      p.emplace_back(corners.begin() + offsets[f], corners.begin() + offsets[f + 1]);
    return p;
  }
};

std::vector<Point3> points(std::size_t n) {
  std::vector<Point3> p;
  for (std::size_t i = 0; i < n; ++i) p.emplace_back(double(i), double(i % 7), double(i % 3));
  return p;
}

SurfaceMesh by_builder(const std::vector<Point3>& pts, const Faces& faces) {
  SurfaceMesh mesh;
  for (const Point3& p : pts) mesh.add_vertex(p);
  add_manifold_faces(mesh, faces.view());
  return mesh;
}

SurfaceMesh by_cgal(const std::vector<Point3>& pts, const Faces& faces) {
  SurfaceMesh mesh;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, faces.polygons(), mesh);
  return mesh;
}

Faces faces_of(const PolygonSoup& soup) { return {soup.face_offsets, soup.face_vertices}; }

// The soup's faces in a shuffled order: each vertex's fan then grows in pieces that add_face
// has to join, the case where its choice of halfedges is hardest to follow.
Faces shuffled(const Faces& faces, unsigned seed) {
  std::vector<std::size_t> order(faces.offsets.size() - 1);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  Faces out;
  for (std::size_t f : order) {
    out.corners.insert(out.corners.end(), faces.corners.begin() + faces.offsets[f],
                       faces.corners.begin() + faces.offsets[f + 1]);
    out.offsets.push_back(static_cast<std::uint32_t>(out.corners.size()));
  }
  return out;
}

// Every bundled OBJ mesh that builds (the non-manifold ones are refused before the builder).
std::vector<std::string> buildable_meshes() {
  std::vector<std::string> found;
  for (const char* dir : {"data", "tests/data/mesh", "tests/data/osd", "tests/data/holes"})
    for (const auto& entry : std::filesystem::directory_iterator(source_path(dir)))
      if (entry.path().extension() == ".obj") {
        try {
          build_control_mesh(read_obj_file(entry.path().string()));
          found.push_back(entry.path().string());
        } catch (const InputError&) {
        }
      }
  return found;
}

TEST(ManifoldBuilder, GivesCgalsMeshForEveryBundledMesh) {
  const auto meshes = buildable_meshes();
  ASSERT_GE(meshes.size(), 40u);
  for (const std::string& path : meshes) {
    SCOPED_TRACE(path);
    const ControlMesh cm = build_control_mesh(read_obj_file(path));
    std::vector<Point3> pts;
    for (VertexIndex v : cm.mesh.vertices()) pts.push_back(cm.mesh.point(v));
    EXPECT_TRUE(same_connectivity(cm.mesh, by_cgal(pts, faces_of(cm.soup))));
  }
}

TEST(ManifoldBuilder, GivesCgalsMeshWhateverTheFaceOrder) {
  for (const std::string& path : buildable_meshes()) {
    const ControlMesh cm = build_control_mesh(read_obj_file(path));
    const std::vector<Point3> pts = points(cm.soup.positions.size());
    for (unsigned seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(path + ", seed " + std::to_string(seed));
      const Faces faces = shuffled(faces_of(cm.soup), seed);
      EXPECT_TRUE(same_connectivity(by_builder(pts, faces), by_cgal(pts, faces)));
    }
  }
}

// Random halves of each mesh: open surfaces of every border shape, and fans that add_face
// joins from pieces. Halves that leave a vertex with two fans are refused before the builder.
TEST(ManifoldBuilder, GivesCgalsMeshForRandomHalvesOfEveryMesh) {
  std::size_t compared = 0;
  for (const std::string& path : buildable_meshes()) {
    const PolygonSoup whole = read_obj_file(path);
    for (unsigned seed = 1; seed <= 4; ++seed) {
      std::mt19937 random(seed);
      PolygonSoup half;
      half.source = whole.source;
      half.positions = whole.positions;
      for (std::size_t f = 0; f < whole.faces(); ++f) {
        if (random() % 2) continue;
        half.face_vertices.insert(half.face_vertices.end(), whole.face_vertices.begin() + whole.face_offsets[f],
                                  whole.face_vertices.begin() + whole.face_offsets[f + 1]);
        half.face_offsets.push_back(static_cast<std::uint32_t>(half.face_vertices.size()));
        half.face_origin.add_copy(whole.face_origin, f);
      }
      if (half.faces() == 0) continue;
      ControlMesh cm;
      try {
        cm = build_control_mesh(half);
      } catch (const InputError&) {
        continue;
      }
      SCOPED_TRACE(path + ", seed " + std::to_string(seed));
      std::vector<Point3> pts;
      for (VertexIndex v : cm.mesh.vertices()) pts.push_back(cm.mesh.point(v));
      EXPECT_TRUE(same_connectivity(cm.mesh, by_cgal(pts, faces_of(cm.soup))));
      ++compared;
    }
  }
  EXPECT_GE(compared, 60u);
}

// The control mesh is built straight from the soup, and the soup is analysed only when the
// builder refuses it (control_mesh.h). That is sound only if the builder refuses exactly the
// soups in which the analysis finds something to report or repair. Small meshes, open, closed and
// one-sided, are cut, flipped, doubled, glued at a vertex and given stray and degenerate faces at
// random; every outcome must be seen, and the two must agree on each.
struct SoupBase {
  std::uint32_t vertices;
  std::vector<std::vector<std::uint32_t>> faces;
};

std::vector<SoupBase> small_meshes() {
  SoupBase cube{8, {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}}};
  SoupBase octahedron{6, {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}}};
  SoupBase grid{16, {}};
  for (std::uint32_t j = 0; j < 3; ++j)
    for (std::uint32_t i = 0; i < 3; ++i)
      grid.faces.push_back({4 * j + i, 4 * j + i + 1, 4 * j + i + 5, 4 * j + i + 4});
  SoupBase moebius{10, {}};  // top edge 0..4, bottom 5..9, the last quad twisted
  for (std::uint32_t i = 0; i < 4; ++i) moebius.faces.push_back({i, i + 1, i + 6, i + 5});
  moebius.faces.push_back({4, 5, 0, 9});
  return {cube, octahedron, grid, moebius};
}

PolygonSoup mutated(const SoupBase& base, std::mt19937& random) {
  auto chance = [&](double p) { return std::uniform_real_distribution<double>(0, 1)(random) < p; };
  auto pick = [&](std::size_t n) { return static_cast<std::uint32_t>(random() % n); };
  std::vector<std::vector<std::uint32_t>> faces;
  std::uint32_t vertices = base.vertices;
  for (auto face : base.faces) {
    if (chance(0.1)) continue;
    if (chance(0.1)) std::reverse(face.begin(), face.end());
    if (chance(0.2)) std::rotate(face.begin(), face.begin() + 1, face.end());
    faces.push_back(face);
  }
  if (chance(0.15)) {  // a second copy sharing vertex 0 with the first
    for (auto face : base.faces) {
      for (std::uint32_t& v : face) v = v == 0 ? 0 : v + base.vertices;
      faces.push_back(face);
    }
    vertices += base.vertices;
  }
  if (!faces.empty() && chance(0.15)) {  // a face again, from any corner
    auto face = faces[pick(faces.size())];
    std::rotate(face.begin(), face.begin() + pick(face.size()), face.end());
    faces.push_back(face);
  }
  if (chance(0.1)) faces.push_back({pick(vertices), pick(vertices), pick(vertices)});  // stray
  if (chance(0.05)) faces.push_back({pick(vertices), pick(vertices)});
  std::shuffle(faces.begin(), faces.end(), random);
  PolygonSoup soup;
  soup.source = "random.obj";
  for (std::uint32_t v = 0; v < vertices; ++v) soup.positions.push_back({double(v), double(v % 3), 0});
  for (const auto& face : faces) {
    soup.face_vertices.insert(soup.face_vertices.end(), face.begin(), face.end());
    soup.face_offsets.push_back(static_cast<std::uint32_t>(soup.face_vertices.size()));
  }
  return soup;
}

TEST(ManifoldBuilder, RefusesExactlyTheSoupsTheAnalysisReportsOrRepairs) {
  std::map<std::string, int> seen;
  std::mt19937 random(2026);
  for (int trial = 0; trial < 4000; ++trial) {
    const std::vector<SoupBase> bases = small_meshes();
    const PolygonSoup soup = mutated(bases[trial % bases.size()], random);
    if (soup.faces() == 0) continue;
    const SoupTopology t = analyse_soup_topology(soup);
    const bool clean = t.manifold() && t.duplicate_faces.empty() && t.misoriented_faces == 0;
    SurfaceMesh mesh;
    for (const Point3& p : points(soup.positions.size())) mesh.add_vertex(p);
    const bool built = try_add_manifold_faces(mesh, {soup.face_offsets, soup.face_vertices});
    EXPECT_EQ(built, clean) << "trial " << trial;
    ++seen[built ? "built" : "refused"];
    if (!t.degenerate_faces.empty()) ++seen["degenerate"];
    if (!t.duplicate_faces.empty()) ++seen["duplicate"];
    if (t.misoriented_faces > 0) ++seen["misoriented"];
    if (!t.non_manifold_edges.empty()) ++seen["non-manifold edge"];
    if (!t.non_manifold_vertices.empty()) ++seen["non-manifold vertex"];
    if (!t.non_orientable_faces.empty()) ++seen["one-sided"];
  }
  for (const char* outcome : {"built", "refused", "degenerate", "duplicate", "misoriented",
                              "non-manifold edge", "non-manifold vertex", "one-sided"})
    EXPECT_GE(seen[outcome], 50) << outcome;
}

// The quad mesh of one global Catmull-Clark step: the child faces of each control face in
// corner order, each starting at its corner vertex.
TEST(ManifoldBuilder, BuildsTheRefinedQuadMeshAsCgalDoes) {
  for (const char* name : {"data/tri_ngon.obj", "data/spot.obj", "tests/data/mesh/catmark_nonquads.obj",
                           "tests/data/osd/catmark_pole64.obj", "tests/data/osd/catmark_val2_interior.obj"}) {
    SCOPED_TRACE(name);
    const ControlMesh cm = testing::load_mesh(name);
    const QuadMesh q = make_quad_mesh(cm, BoundaryMode::kEdgeOnly);
    ASSERT_TRUE(q.refined);
    Faces children;
    for (FaceIndex f : q.mesh.faces()) {
      const HalfedgeIndex h = q.first_halfedge[f.idx()];
      ASSERT_EQ(q.mesh.face(h), f);
      ASSERT_EQ(q.mesh.source(h).idx(),
                cm.soup.face_vertices[cm.soup.face_offsets[q.base_face[f.idx()]] + q.sub_face[f.idx()]]);
      children.add({q.mesh.source(h).idx(), q.mesh.target(h).idx(), q.mesh.target(q.mesh.next(h)).idx(),
                    q.mesh.source(q.mesh.prev(h)).idx()});
    }
    std::vector<Point3> pts;
    for (VertexIndex v : q.mesh.vertices()) pts.push_back(q.mesh.point(v));
    EXPECT_TRUE(same_connectivity(q.mesh, by_cgal(pts, children)));
  }
}

TEST(ManifoldBuilder, SameConnectivityTellsMeshesApart) {
  Faces two;  // a square cut along a diagonal, one way and the other
  two.add({0, 1, 2});
  two.add({0, 2, 3});
  Faces other;
  other.add({0, 1, 3});
  other.add({1, 2, 3});
  Faces reordered;
  reordered.add({0, 2, 3});
  reordered.add({0, 1, 2});
  const auto pts = points(4);
  EXPECT_TRUE(same_connectivity(by_builder(pts, two), by_builder(pts, two)));
  EXPECT_FALSE(same_connectivity(by_builder(pts, two), by_builder(pts, other)));
  EXPECT_FALSE(same_connectivity(by_builder(pts, two), by_builder(pts, reordered)));
}

void expect_refused(std::size_t vertices, const Faces& faces, const std::string& why) {
  SCOPED_TRACE(why);
  SurfaceMesh mesh;
  for (const Point3& p : points(vertices)) mesh.add_vertex(p);
  EXPECT_THROW(add_manifold_faces(mesh, faces.view()), std::logic_error);
}

TEST(ManifoldBuilder, RefusesWhatIsNotAnOrientedManifold) {
  Faces f;
  f.add({0, 1});
  expect_refused(3, f, "a face of two corners");
  f = {};
  f.add({0, 1, 2, 0, 3, 4});
  expect_refused(5, f, "a repeated vertex");
  f = {};
  f.add({0, 1, 5});
  expect_refused(3, f, "an index out of range");
  f = {};
  f.add({0, 1, 2});
  f.add({0, 1, 3});
  expect_refused(4, f, "an edge walked twice the same way");
  f = {};
  f.add({0, 1, 2});
  f.add({1, 0, 3});
  f.add({1, 0, 4});
  expect_refused(5, f, "an edge of three faces");
  f = {};
  f.add({0, 1, 2});
  f.add({0, 3, 4});
  expect_refused(5, f, "two triangles touching at a vertex (two gaps)");
  f = {};  // two closed tetrahedra sharing vertex 0: no border to give it away
  for (std::uint32_t base : {1u, 4u}) {
    const std::uint32_t a = base, b = base + 1, c = base + 2;
    f.add({0, b, a});
    f.add({0, c, b});
    f.add({0, a, c});
    f.add({a, b, c});
  }
  expect_refused(7, f, "two closed fans at a vertex");
}

TEST(ManifoldBuilder, KeepsIsolatedVerticesAndRefusesAFilledMesh) {
  Faces f;
  f.add({1, 2, 3});
  const SurfaceMesh mesh = by_builder(points(5), f);
  EXPECT_EQ(mesh.halfedge(VertexIndex(0)), SurfaceMesh::null_halfedge());
  EXPECT_EQ(mesh.halfedge(VertexIndex(4)), SurfaceMesh::null_halfedge());
  EXPECT_TRUE(same_connectivity(mesh, by_cgal(points(5), f)));
  SurfaceMesh again = mesh;
  EXPECT_THROW(add_manifold_faces(again, f.view()), std::logic_error);
}

}  // namespace
}  // namespace fdtess
