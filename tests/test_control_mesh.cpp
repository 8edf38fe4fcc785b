// build_control_mesh and analyse_soup_topology: what is built as given, what is repaired, what is
// rejected and how the rejection names the place.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "io/obj_reader.h"
#include "mesh/control_mesh.h"
#include "util/error.h"

namespace fdtess {
namespace {

using Faces = std::vector<std::vector<std::uint32_t>>;

// A soup named "shape.obj" whose face f came from "line f+1".
PolygonSoup make_soup(std::vector<Vec3d> positions, const Faces& faces) {
  PolygonSoup soup;
  soup.source = "shape.obj";
  soup.positions = std::move(positions);
  for (const auto& face : faces) {
    soup.face_vertices.insert(soup.face_vertices.end(), face.begin(), face.end());
    soup.face_offsets.push_back(static_cast<std::uint32_t>(soup.face_vertices.size()));
    soup.face_origin.add_line(soup.face_origin.size() + 1);
  }
  return soup;
}

std::vector<Vec3d> cube_positions() {
  return {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
          {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
}
Faces cube_faces() {
  return {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};
}
PolygonSoup cube() { return make_soup(cube_positions(), cube_faces()); }

std::vector<std::uint32_t> soup_face(const PolygonSoup& soup, std::size_t f) {
  return {soup.face_vertices.begin() + soup.face_offsets[f],
          soup.face_vertices.begin() + soup.face_offsets[f + 1]};
}

std::vector<std::uint32_t> mesh_face(const SurfaceMesh& mesh, std::size_t f) {
  std::vector<std::uint32_t> out;
  const FaceIndex face(static_cast<SurfaceMesh::size_type>(f));
  for (VertexIndex v : mesh.vertices_around_face(mesh.halfedge(face))) out.push_back(v.idx());
  return out;
}

bool same_cycle(std::vector<std::uint32_t> a, const std::vector<std::uint32_t>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a == b) return true;
    std::rotate(a.begin(), a.begin() + 1, a.end());
  }
  return false;
}

std::string message_of(const PolygonSoup& soup, const ControlMeshOptions& options = {}) {
  try {
    build_control_mesh(soup, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

PolygonSoup read_test_mesh(const std::string& name) {
  return read_obj_file(std::string(FDTESS_SOURCE_DIR) + "/tests/data/mesh/" + name);
}

TEST(ControlMesh, VertexIAndFaceFAreThoseOfTheSoup) {
  const ControlMesh cm = build_control_mesh(cube());
  ASSERT_EQ(cm.mesh.number_of_vertices(), 8u);
  ASSERT_EQ(cm.mesh.number_of_faces(), 6u);
  for (VertexIndex v : cm.mesh.vertices()) {
    const Point3& p = cm.mesh.point(v);
    const Vec3d& q = cm.soup.positions[v.idx()];
    EXPECT_EQ(p.x(), q[0]);
    EXPECT_EQ(p.y(), q[1]);
    EXPECT_EQ(p.z(), q[2]);
  }
  for (std::size_t f = 0; f < 6; ++f)
    EXPECT_TRUE(same_cycle(mesh_face(cm.mesh, f), soup_face(cm.soup, f))) << "face " << f;
  EXPECT_TRUE(cm.repairs.empty());
  EXPECT_TRUE(CGAL::is_closed(cm.mesh));
}

TEST(ControlMesh, UnreferencedVerticesKeepTheirIndexAsIsolatedVertices) {
  std::vector<Vec3d> positions = cube_positions();
  positions.insert(positions.begin() + 4, Vec3d{5, 5, 5});  // vertex 4 is used by no face
  Faces faces = cube_faces();
  for (auto& face : faces)
    for (auto& v : face) v += v >= 4;
  const ControlMesh cm = build_control_mesh(make_soup(positions, faces));
  EXPECT_EQ(cm.mesh.number_of_vertices(), 9u);
  EXPECT_TRUE(cm.mesh.is_isolated(VertexIndex(4)));
  EXPECT_EQ(cm.mesh.point(VertexIndex(5)).x(), -1.0);
  EXPECT_TRUE(cm.repairs.empty());
}

TEST(ControlMesh, DistinctVerticesAtOnePositionAreNeverMerged) {
  // Two quads side by side whose shared edge has separate vertices at the same positions.
  const PolygonSoup soup = make_soup(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}},
      {{0, 1, 2, 3}, {4, 5, 6, 7}});
  const ControlMesh cm = build_control_mesh(soup);
  EXPECT_EQ(cm.mesh.number_of_vertices(), 8u);
  EXPECT_EQ(cm.mesh.number_of_edges(), 8u);
  EXPECT_TRUE(cm.repairs.empty());
}

TEST(ControlMesh, RemovesAnExactDuplicateFaceAndListsTheRepair) {
  Faces faces = cube_faces();
  faces.push_back({3, 7, 6, 2});  // face 3 again, from another starting corner
  PolygonSoup soup = make_soup(cube_positions(), faces);
  soup.holes = {6};
  const ControlMesh cm = build_control_mesh(soup);
  EXPECT_EQ(cm.removed_faces, std::vector<std::uint32_t>{6});
  ASSERT_EQ(cm.repairs.size(), 1u);
  EXPECT_NE(cm.repairs[0].find("line 7"), std::string::npos) << cm.repairs[0];
  EXPECT_NE(cm.repairs[0].find("line 4"), std::string::npos) << cm.repairs[0];
  EXPECT_EQ(cm.soup.faces(), 6u);
  EXPECT_EQ(cm.soup.face_origin.size(), 6u);
  EXPECT_EQ(cm.mesh.number_of_faces(), 6u);
  EXPECT_EQ(cm.soup.holes, std::vector<std::uint32_t>{3});  // the tag stays on the kept copy
}

TEST(ControlMesh, AReversedCopyOfAFaceIsNotADuplicateButANonManifoldEdge) {
  Faces faces = cube_faces();
  faces.push_back({1, 2, 3, 0});  // face 0 reversed
  EXPECT_NE(message_of(make_soup(cube_positions(), faces)).find("non-manifold"),
            std::string::npos);
}

TEST(ControlMesh, ReversesTheFaceThatDisagreesAndKeepsTheMajorityOrientation) {
  Faces faces = cube_faces();
  std::reverse(faces[0].begin(), faces[0].end());  // the first face: CGAL alone would keep it
  PolygonSoup soup = make_soup(cube_positions(), faces);
  for (std::uint32_t c = 0; c < soup.face_vertices.size(); ++c) {  // one UV per corner
    soup.uvs.push_back({double(c), 0});
    soup.corner_uv.push_back(c);
  }
  const std::vector<std::uint32_t> before = soup.face_vertices;
  const ControlMesh cm = build_control_mesh(soup);
  EXPECT_EQ(cm.reversed_faces, std::vector<std::uint32_t>{0});
  ASSERT_EQ(cm.repairs.size(), 1u);
  EXPECT_NE(cm.repairs[0].find("line 1"), std::string::npos) << cm.repairs[0];
  EXPECT_EQ(soup_face(cm.soup, 0), cube_faces()[0]);
  for (std::size_t f = 1; f < 6; ++f) EXPECT_EQ(soup_face(cm.soup, f), cube_faces()[f]);
  // Each corner keeps its own UV.
  for (std::size_t c = 0; c < cm.soup.face_vertices.size(); ++c)
    EXPECT_EQ(before[cm.soup.corner_uv[c]], cm.soup.face_vertices[c]) << "corner " << c;
  EXPECT_TRUE(CGAL::is_closed(cm.mesh));
}

TEST(ControlMesh, WithRepairsOffDuplicatesAndMisorientationAreRejected) {
  ControlMeshOptions no_repair;
  no_repair.repair = false;
  Faces dup = cube_faces();
  dup.push_back(dup[1]);
  EXPECT_NE(message_of(make_soup(cube_positions(), dup), no_repair).find("line 7"),
            std::string::npos);
  Faces flipped = cube_faces();
  std::reverse(flipped[4].begin(), flipped[4].end());
  EXPECT_EQ(message_of(make_soup(cube_positions(), flipped), no_repair),
            "shape.obj:line 5: face is oriented against its neighbours (repairs are off)");
}

TEST(ControlMesh, RejectsAFaceThatRepeatsACornerNamingItsOrigin) {
  const PolygonSoup soup = make_soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                                     {{0, 1, 2, 3}, {0, 2, 2, 3}});
  EXPECT_EQ(message_of(soup),
            "shape.obj:line 2: face 1 repeats vertex 2 (a face's corners must be distinct)");
  EXPECT_EQ(analyse_soup_topology(soup).degenerate_faces, std::vector<std::uint32_t>{1});
}

TEST(ControlMesh, RejectsAnEdgeInMoreThanTwoFacesNamingTheEdgeAndTheFaces) {
  const PolygonSoup soup = make_soup(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
      {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  EXPECT_EQ(message_of(soup),
            "shape.obj:edge 0-1: non-manifold (used by 3 faces: line 1, line 2, line 3)");
}

TEST(ControlMesh, RejectsTwoFansOfFacesTouchingAtOneVertex) {
  // A bowtie: two triangles that share vertex 0 and nothing else.
  const PolygonSoup soup = make_soup(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  EXPECT_EQ(message_of(soup),
            "shape.obj:vertex 0: non-manifold (2 separate fans of faces: line 1, line 2)");
}

// Vertex 0 at the apex of `fans` cones of `triangles` triangles each (closed around the apex,
// open at the rim), their faces interleaved in face order: triangle i of every cone, then
// triangle i + 1 of every cone.
PolygonSoup cones_sharing_an_apex(int fans, int triangles) {
  std::vector<Vec3d> positions{{0, 0, 0}};
  Faces faces;
  for (int c = 0; c < fans; ++c)
    for (int i = 0; i < triangles; ++i) {
      const double a = 2 * 3.141592653589793 * i / triangles;
      positions.push_back({std::cos(a), std::sin(a), 1.0 + c});
    }
  auto rim = [&](int c, int i) { return static_cast<std::uint32_t>(1 + c * triangles + i % triangles); };
  for (int i = 0; i < triangles; ++i)
    for (int c = 0; c < fans; ++c) faces.push_back({0, rim(c, i), rim(c, i + 1)});
  return make_soup(std::move(positions), faces);
}

TEST(ControlMesh, NamesEachFanAtAVertexByItsFirstFaceWhateverTheVertexDegree) {
  // Stars of 6, 64 and 80 corners, and of 99 in three fans: the small and the large take
  // different paths through the analysis, and must agree.
  for (const auto& [fans, triangles] : {std::pair{2, 3}, {2, 32}, {2, 40}, {3, 33}}) {
    const SoupTopology t = analyse_soup_topology(cones_sharing_an_apex(fans, triangles));
    ASSERT_EQ(t.non_manifold_vertices.size(), 1u) << fans << " x " << triangles;
    EXPECT_EQ(t.non_manifold_vertices[0].vertex, 0u);
    std::vector<std::uint32_t> first_faces;
    for (int c = 0; c < fans; ++c) first_faces.push_back(static_cast<std::uint32_t>(c));
    EXPECT_EQ(t.non_manifold_vertices[0].fan_faces, first_faces) << fans << " x " << triangles;
  }
  for (const int triangles : {3, 64, 70})
    EXPECT_TRUE(analyse_soup_topology(cones_sharing_an_apex(1, triangles)).non_manifold_vertices.empty())
        << triangles;
}

TEST(ControlMesh, RejectsAOneSidedSurface) {
  // A Moebius strip of four quads: the last one joins the first with a half twist.
  const PolygonSoup soup = make_soup(
      {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {3, 0, 1}},
      {{4, 0, 1, 5}, {5, 1, 2, 6}, {6, 2, 3, 7}, {7, 3, 4, 0}});
  const SoupTopology t = analyse_soup_topology(soup);
  EXPECT_TRUE(t.non_manifold_edges.empty());
  EXPECT_TRUE(t.non_manifold_vertices.empty());
  EXPECT_EQ(t.non_orientable_faces.size(), 1u);
  EXPECT_NE(message_of(soup).find("cannot be oriented"), std::string::npos) << message_of(soup);
}

TEST(ControlMesh, RejectsAnIndexPastThePositions) {
  EXPECT_EQ(message_of(make_soup({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 3}})),
            "shape.obj:line 1: face uses vertex 3 but there are only 3 vertices");
}

TEST(ControlMesh, StandardInputIsNamedAsSuch) {
  PolygonSoup soup = make_soup({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 1}});
  soup.source = "-";
  EXPECT_EQ(message_of(soup).rfind("<stdin>:line 1: ", 0), 0u) << message_of(soup);
}

TEST(ControlMesh, TheErrorCountsTheOtherProblems) {
  const std::string message = message_of(read_test_mesh("catmark_val2_nonman.obj"));
  EXPECT_NE(message.find("catmark_val2_nonman.obj:edge 0-1: non-manifold (used by 4 faces"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("; 4 more problems"), std::string::npos) << message;
}

TEST(ControlMesh, AnalysisDescribesANonManifoldEdgeWithoutThrowing) {
  const PolygonSoup soup = read_test_mesh("draco_non_manifold_wrap.obj");
  const SoupTopology t = analyse_soup_topology(soup);
  EXPECT_FALSE(t.manifold());
  ASSERT_EQ(t.non_manifold_edges.size(), 1u);
  EXPECT_EQ(t.non_manifold_edges[0].v0, 0u);
  EXPECT_EQ(t.non_manifold_edges[0].v1, 1u);
  EXPECT_EQ(t.non_manifold_edges[0].faces, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(t.vertices, 10u);
  EXPECT_EQ(t.faces, 12u);
  EXPECT_THROW(build_control_mesh(soup), InputError);
}

TEST(ControlMesh, AnalysisDescribesBowtieVerticesWithoutThrowing) {
  // OpenSubdiv's catmark_nonman_verts: 48 referenced vertices, 20 faces, chi 4, one vertex
  // unreferenced, four vertices where two fans meet.
  const PolygonSoup soup = read_test_mesh("catmark_nonman_verts.obj");
  const SoupTopology t = analyse_soup_topology(soup);
  EXPECT_EQ(t.vertices, 48u);
  EXPECT_EQ(t.unreferenced_vertices, 1u);
  EXPECT_EQ(t.faces, 20u);
  EXPECT_EQ(t.edges, 48u + 20u - 4u);
  EXPECT_EQ(t.non_manifold_vertices.size(), 4u);
  for (const NonManifoldVertex& v : t.non_manifold_vertices) EXPECT_EQ(v.fan_faces.size(), 2u);
  const std::vector<std::string> lines = describe_soup_problems(soup, t, 10);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("vertex ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("non-manifold (2 separate fans of faces: line "), std::string::npos);
}

TEST(ControlMesh, AnalysisOfAManifoldSoupFindsNothingToReject) {
  const SoupTopology t = analyse_soup_topology(cube());
  EXPECT_TRUE(t.manifold());
  EXPECT_EQ(t.edges, 12u);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.misoriented_faces, 0u);
  EXPECT_EQ(t.valence_histogram, (std::map<std::size_t, std::size_t>{{3, 8}}));
}

}  // namespace
}  // namespace fdtess
