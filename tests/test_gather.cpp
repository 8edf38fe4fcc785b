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

}  // namespace
}  // namespace fdtess::testing
