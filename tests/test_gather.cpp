// The fast regular-face gatherer reads 16 control points straight off the halfedges; the
// general one builds the local neighbourhood and checks every ring. Wherever the fast path
// accepts a face, the general path must accept it too and find the very same grid.
#include <gtest/gtest.h>

#include "tess/gather.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

TEST(Gather, FastRegularPathAgreesWithTheGeneralPath) {
  for (const char* mesh : {"data/torus_4x4.obj", "data/cube.obj", "data/spot.obj", "data/open_grid.obj",
                           "tests/data/osd/catmark_val2_interior.obj", "tests/data/osd/catmark_xord_interior.obj",
                           "tests/data/osd/catmark_helmet.obj", "tests/data/osd/catmark_pole64.obj"}) {
    SCOPED_TRACE(mesh);
    const ControlMesh control = load_mesh(mesh);
    const QuadMesh quads = make_quad_mesh(control, BoundaryMode::kEdgeAndCorner);
    NeighbourhoodGatherer gatherer(quads);
    LocalMesh neighbourhood;
    ControlGrid fast, general;
    VertexRing ring;
    std::size_t accepted = 0;
    for (std::uint32_t f = 0; f < quads.mesh.num_faces(); ++f) {
      if (!gatherer.gather_interior_regular(FaceIndex(f), fast)) continue;
      ++accepted;
      const int q = gatherer.gather(FaceIndex(f), neighbourhood);
      ASSERT_TRUE(gather_regular_patch(neighbourhood, q, BoundaryMode::kEdgeAndCorner, general, ring)) << "face " << f;
      for (int s = 0; s < 16; ++s) {
        EXPECT_EQ(fast[s].x, general[s].x) << "face " << f << " slot " << s;
        EXPECT_EQ(fast[s].y, general[s].y);
        EXPECT_EQ(fast[s].z, general[s].z);
      }
    }
    if (std::string(mesh) == "data/torus_4x4.obj") {
      EXPECT_EQ(accepted, 16u);
    }
    if (std::string(mesh) == "data/cube.obj") {
      EXPECT_EQ(accepted, 0u);
    }
  }
}


TEST(Gather, SmoothInteriorVerticesAreTheInteriorOnesWithNoSharpnessAtThemOrTheirEdgesAndRegularOnesHaveFourFaces) {
  std::size_t regular_count = 0;
  for (const char* mesh : {"data/open_grid.obj", "tests/data/osd/catmark_single_crease.obj",
                           "tests/data/osd/catmark_cube_corner4.obj", "data/spot.obj"}) {
    SCOPED_TRACE(mesh);
    const QuadMesh quads = make_quad_mesh(load_mesh(mesh), BoundaryMode::kEdgeAndCorner, {true, CreaseMethod::kUniform});
    const SurfaceMesh& m = quads.mesh;
    std::size_t smooth = 0, other = 0, irregular_smooth = 0;
    for (VertexIndex v : m.vertices()) {
      bool expected = !m.is_isolated(v) && quads.point_crease[v.idx()].vertex == 0.0f;
      if (!m.is_isolated(v))
        for (HalfedgeIndex h : CGAL::halfedges_around_target(m.halfedge(v), m))
          expected = expected && !m.is_border(m.edge(h)) && quads.edge_sharpness[m.edge(h).idx()] == 0.0f;
      EXPECT_EQ(quads.smooth_interior_vertex[v.idx()] != 0, expected) << "vertex " << v.idx();
      const bool regular = expected && m.degree(v) == 4;
      EXPECT_EQ(quads.regular_interior_vertex[v.idx()] != 0, regular) << "vertex " << v.idx();
      ++(expected ? smooth : other);
      regular_count += regular;
      irregular_smooth += expected && !regular;
    }
    EXPECT_GT(smooth, 0u);
    if (std::string(mesh) == "data/spot.obj") {
      EXPECT_GT(irregular_smooth, 0u) << "spot has extraordinary vertices";
    }
    if (std::string(mesh) != "data/spot.obj") {
      EXPECT_GT(other, 0u) << "the mesh has a boundary or creases";
    }
  }
  EXPECT_GT(regular_count, 0u);
}

TEST(Gather, TheCornerRingWalkRefusesAFaceIfAnyVertexItMeetsIsNotSmoothInterior) {
  QuadMesh quads = make_quad_mesh(load_mesh("tests/data/mesh/cube_sphere_20.obj"), BoundaryMode::kEdgeAndCorner);
  NeighbourhoodGatherer gatherer(quads);
  CornerRings rings;
  ControlGrid grid;
  std::size_t walked = 0;
  for (std::uint32_t f = 0; f < quads.mesh.num_faces(); ++f) {
    if (gatherer.gather_interior_regular(FaceIndex(f), grid)) continue;
    ASSERT_TRUE(gatherer.walk_corner_rings(FaceIndex(f), rings)) << "a smooth closed mesh, face " << f;
    ++walked;
    EXPECT_EQ(rings.count, 4 + 2 * (rings.valence[0] + rings.valence[1] + rings.valence[2] + rings.valence[3]));
    // Corners, edge neighbours and diagonals alike: each one that is not smooth refuses the face.
    const CornerRings met = rings;
    for (int step = 0; step < met.count; ++step) {
      std::uint8_t& flag = quads.smooth_interior_vertex[met.vertices[step]];
      flag = 0;
      EXPECT_FALSE(gatherer.walk_corner_rings(FaceIndex(f), rings)) << "face " << f << " step " << step;
      flag = 1;
    }
  }
  EXPECT_GT(walked, 0u);
}

}  // namespace
}  // namespace fdtess::testing
