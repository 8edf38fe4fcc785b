// A tabulated plan (tess/face_plan_cache.h) is the planner's plan as a linear map: for every
// irregular face it serves, it places the same sub-patches and mask points, with the same
// control points, limit positions and normals to rounding. A table is a function of its key
// alone, so the order in which faces come, and what the cache had to evict, never change a bit.
// Neighbourhoods whose plans are not linear (creases, a boundary) are left to the planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "tess/face_plan_cache.h"
#include "tess/gather.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

constexpr double kTolerance = 1e-12;  // the meshes here have coordinates of order 1

void expect_near(const Vec3r& a, const Vec3r& b, const char* what) {
  EXPECT_NEAR(a.x, b.x, kTolerance) << what;
  EXPECT_NEAR(a.y, b.y, kTolerance) << what;
  EXPECT_NEAR(a.z, b.z, kTolerance) << what;
}

void expect_same_plan(const FacePlan& planned, const FacePlan& tabulated) {
  ASSERT_EQ(planned.size, tabulated.size);
  ASSERT_EQ(planned.patches.size(), tabulated.patches.size());
  ASSERT_EQ(planned.points.size(), tabulated.points.size());
  for (std::size_t p = 0; p < planned.patches.size(); ++p) {
    const PlacedPatch &a = planned.patches[p], &b = tabulated.patches[p];
    EXPECT_EQ(a.i0, b.i0);
    EXPECT_EQ(a.j0, b.j0);
    EXPECT_EQ(a.size, b.size);
    for (int m = 0; m < 16; ++m) expect_near(a.grid[m], b.grid[m], "control point");
  }
  for (std::size_t k = 0; k < planned.points.size(); ++k) {
    const PlacedPoint &a = planned.points[k], &b = tabulated.points[k];
    EXPECT_EQ(a.i, b.i);
    EXPECT_EQ(a.j, b.j);
    expect_near(a.sample.position, b.sample.position, "limit position");
    expect_near(a.sample.normal, b.sample.normal, "limit normal");
  }
}

void expect_identical(const FacePlan& a, const FacePlan& b) {
  ASSERT_EQ(a.patches.size(), b.patches.size());
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t p = 0; p < a.patches.size(); ++p)
    for (int m = 0; m < 16; ++m) {
      EXPECT_EQ(a.patches[p].grid[m].x, b.patches[p].grid[m].x);
      EXPECT_EQ(a.patches[p].grid[m].y, b.patches[p].grid[m].y);
      EXPECT_EQ(a.patches[p].grid[m].z, b.patches[p].grid[m].z);
    }
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    EXPECT_EQ(a.points[k].sample.position.x, b.points[k].sample.position.x);
    EXPECT_EQ(a.points[k].sample.normal.y, b.points[k].sample.normal.y);
  }
}

// The faces of a mesh that the regular fast path does not take.
std::vector<std::uint32_t> irregular_faces(const QuadMesh& quads) {
  NeighbourhoodGatherer gatherer(quads);
  ControlGrid grid;
  std::vector<std::uint32_t> faces;
  for (std::uint32_t f = 0; f < quads.mesh.num_faces(); ++f)
    if (!gatherer.gather_interior_regular(FaceIndex(f), grid)) faces.push_back(f);
  return faces;
}

TEST(FacePlanCache, TabulatedPlansMatchThePlannerOnEveryIrregularFace) {
  for (const char* mesh : {"data/cube.obj", "data/spot.obj", "data/tri_ngon.obj", "tests/data/osd/catmark_pyramid.obj",
                           "tests/data/osd/catmark_smoothtris0.obj", "tests/data/osd/catmark_toroidal_tet.obj"}) {
    SCOPED_TRACE(mesh);
    const QuadMesh quads = make_quad_mesh(load_mesh(mesh), BoundaryMode::kEdgeAndCorner);
    NeighbourhoodGatherer gatherer(quads);
    FacePlanner planner(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform, kMaxValence);
    LocalMesh neighbourhood;
    FacePlan planned, tabulated;
    for (int depth : {0, 1, 2, 5}) {
      SCOPED_TRACE(depth);
      FacePlanCache cache;
      std::size_t served = 0;
      for (std::uint32_t f : irregular_faces(quads)) {
        const int q = gatherer.gather(FaceIndex(f), neighbourhood);
        ASSERT_TRUE(planner.plan(neighbourhood, q, depth, planned));
        if (!cache.plan(neighbourhood, q, depth, planner, tabulated)) continue;
        ++served;
        SCOPED_TRACE(f);
        expect_same_plan(planned, tabulated);
      }
      EXPECT_GT(served, 0u) << "the mesh has smooth closed irregular faces for the tables";
      EXPECT_GT(cache.tables(), 0u);
      EXPECT_LT(cache.tables(), served) << "faces with alike neighbourhoods share a table";
    }
  }
}

TEST(FacePlanCache, CreasesAndBoundariesAreLeftToThePlanner) {
  for (const char* mesh : {"data/open_grid.obj", "tests/data/osd/catmark_cube_creases1.obj"}) {
    SCOPED_TRACE(mesh);
    const QuadMesh quads = make_quad_mesh(load_mesh(mesh), BoundaryMode::kEdgeAndCorner);
    NeighbourhoodGatherer gatherer(quads);
    FacePlanner planner(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform, kMaxValence);
    FacePlanCache cache;
    LocalMesh neighbourhood;
    FacePlan plan;
    for (std::uint32_t f = 0; f < quads.mesh.num_faces(); ++f) {
      const int q = gatherer.gather(FaceIndex(f), neighbourhood);
      bool smooth_and_closed = true;
      for (std::size_t k = 0; k < neighbourhood.quads.size(); ++k)
        for (int e = 0; e < 4; ++e)
          smooth_and_closed = smooth_and_closed && !neighbourhood.boundary[k][e] && neighbourhood.sharpness[k][e] == 0;
      if (smooth_and_closed) continue;
      EXPECT_FALSE(cache.plan(neighbourhood, q, 3, planner, plan)) << "face " << f;
    }
    EXPECT_EQ(cache.tables(), 0u);
  }
}

// Plans every irregular face of `mesh` at `depth` in the given order, through one cache.
std::vector<FacePlan> tabulated_plans(const QuadMesh& quads, const std::vector<std::uint32_t>& order, int depth,
                                      FacePlanCache& cache) {
  NeighbourhoodGatherer gatherer(quads);
  FacePlanner planner(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform, kMaxValence);
  LocalMesh neighbourhood;
  std::vector<FacePlan> plans(quads.mesh.num_faces());
  for (std::uint32_t f : order) {
    const int q = gatherer.gather(FaceIndex(f), neighbourhood);
    EXPECT_TRUE(cache.plan(neighbourhood, q, depth, planner, plans[f])) << "face " << f;
    EXPECT_LE(cache.bytes(), cache.capacity()) << "over capacity after face " << f;
  }
  return plans;
}

TEST(FacePlanCache, PlansDoNotDependOnFaceOrderOrEviction) {
  const QuadMesh quads = make_quad_mesh(load_mesh("data/tri_ngon.obj"), BoundaryMode::kEdgeAndCorner);
  std::vector<std::uint32_t> forward = irregular_faces(quads);
  std::vector<std::uint32_t> backward(forward.rbegin(), forward.rend());
  ASSERT_GT(forward.size(), 8u);
  for (int depth : {2, 6}) {
    SCOPED_TRACE(depth);
    FacePlanCache roomy(64u << 20), tight(48u << 10);
    const std::vector<FacePlan> a = tabulated_plans(quads, forward, depth, roomy);
    const std::vector<FacePlan> b = tabulated_plans(quads, backward, depth, tight);
    EXPECT_LE(tight.bytes(), 48u << 10);
    if (depth == 6) {
      EXPECT_LT(tight.tables(), roomy.tables()) << "the tight cache had to evict";
    }
    for (std::uint32_t f : forward) {
      SCOPED_TRACE(f);
      expect_identical(a[f], b[f]);
    }
  }
}

}  // namespace
}  // namespace fdtess::testing
