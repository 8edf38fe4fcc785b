// Irregular faces planned from a walk of their corner rings (tess/extraordinary_plans.h) get the
// table the gathered path (FacePlanCache on a gathered LocalMesh) would give them, applied to
// the same points in the same order: their plans are the gathered path's to the bit. Faces the
// gathered path would not tabulate (creases, a boundary), and faces whose neighbourhood wraps
// onto itself, are refused and left to it.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "tess/extraordinary_plans.h"
#include "tess/face_plan_cache.h"
#include "tess/gather.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

void expect_bit_equal(const Vec3r& a, const Vec3r& b, const char* what) {
  EXPECT_EQ(a.x, b.x) << what;
  EXPECT_EQ(a.y, b.y) << what;
  EXPECT_EQ(a.z, b.z) << what;
}

void expect_identical(const FacePlan& a, const FacePlan& b) {
  ASSERT_EQ(a.size, b.size);
  ASSERT_EQ(a.patches.size(), b.patches.size());
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t p = 0; p < a.patches.size(); ++p) {
    EXPECT_EQ(a.patches[p].i0, b.patches[p].i0);
    EXPECT_EQ(a.patches[p].j0, b.patches[p].j0);
    EXPECT_EQ(a.patches[p].size, b.patches[p].size);
    for (int m = 0; m < 16; ++m) expect_bit_equal(a.patches[p].grid[m], b.patches[p].grid[m], "control point");
  }
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    EXPECT_EQ(a.points[k].i, b.points[k].i);
    EXPECT_EQ(a.points[k].j, b.points[k].j);
    expect_bit_equal(a.points[k].sample.position, b.points[k].sample.position, "mask point position");
    expect_bit_equal(a.points[k].sample.normal, b.points[k].sample.normal, "mask point normal");
  }
}

struct Served {
  std::size_t gathered = 0, walked = 0, wrapped = 0;
};

// Plans every face of `quads` that the regular fast path does not take, both ways, at `depth`.
Served compare_paths(const QuadMesh& quads, int depth, std::size_t capacity = FacePlanCache::kDefaultCapacityBytes,
                     std::size_t* held = nullptr) {
  NeighbourhoodGatherer gatherer(quads), walker(quads);
  FacePlanner planner(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform, kMaxValence);
  FacePlanCache cache(capacity);
  ExtraordinaryPlans plans(cache, depth);
  LocalMesh neighbourhood, scratch;
  FacePlan gathered, walked;
  ControlGrid grid;
  CornerRings rings;
  Served served;
  for (std::uint32_t f = 0; f < quads.mesh.num_faces(); ++f) {
    const FaceIndex face(f);
    if (gatherer.gather_interior_regular(face, grid)) continue;
    SCOPED_TRACE(f);
    gatherer.gather(face, neighbourhood, false);
    const bool by_table = cache.plan(neighbourhood, 0, depth, planner, gathered);
    const bool by_walk = plans.plan(face, walker, scratch, planner, walked) == ExtraordinaryPlans::Outcome::kPlanned;
    served.gathered += by_table;
    served.walked += by_walk;
    if (walker.walk_corner_rings(face, rings)) {
      const int faces = (rings.count - 4) / 2;
      if (static_cast<int>(neighbourhood.points.size()) != 2 * faces - 16) {
        ++served.wrapped;
        EXPECT_FALSE(by_walk) << "a neighbourhood that wraps onto itself";
      }
    }
    if (!by_walk) continue;
    EXPECT_TRUE(by_table) << "the walk serves only what a table serves";
    if (by_table) expect_identical(gathered, walked);
  }
  if (held) *held = plans.held_bytes();
  return served;
}

TEST(ExtraordinaryPlans, ServeEverySmoothClosedIrregularFaceTheGatheredTableServesBitForBit) {
  for (const char* mesh : {"data/cube.obj", "data/spot.obj", "data/tri_ngon.obj", "tests/data/mesh/cube_sphere_20.obj",
                           "tests/data/osd/catmark_pyramid.obj", "tests/data/osd/catmark_smoothtris0.obj"}) {
    SCOPED_TRACE(mesh);
    const QuadMesh quads = make_quad_mesh(load_mesh(mesh), BoundaryMode::kEdgeAndCorner);
    for (int depth : {0, 1, 3, 5}) {
      SCOPED_TRACE(depth);
      const Served served = compare_paths(quads, depth);
      EXPECT_GT(served.walked, 0u);
      EXPECT_EQ(served.walked, served.gathered) << "no neighbourhood here wraps, so the walk serves them all";
    }
  }
}

TEST(ExtraordinaryPlans, HoldNoMoreTablesThanTheCacheMayAndLeaveTheRestToTheGatheredPath) {
  const QuadMesh quads = make_quad_mesh(load_mesh("data/tri_ngon.obj"), BoundaryMode::kEdgeAndCorner);
  std::size_t roomy_held = 0, tight_held = 0;
  const Served roomy = compare_paths(quads, 6, 64u << 20, &roomy_held);
  const Served tight = compare_paths(quads, 6, 48u << 10, &tight_held);
  EXPECT_EQ(roomy.walked, roomy.gathered);
  EXPECT_GT(roomy_held, 48u << 10) << "the mesh's tables at depth 6 do not fit the tight cache";
  EXPECT_LE(tight_held, 48u << 10);
  EXPECT_GT(tight.walked, 0u);
  EXPECT_LT(tight.walked, roomy.walked);
}

TEST(ExtraordinaryPlans, LeaveCreasesAndBoundariesToTheGatheredPath) {
  // Semi-sharp and infinitely sharp creases, boundaries; the car has faces whose corners are
  // smooth but whose outer edges are on the boundary.
  for (const char* mesh : {"data/open_grid.obj", "tests/data/osd/catmark_cube_creases1.obj",
                           "tests/data/osd/catmark_cube_creases2.obj", "tests/data/mesh/catmark_car.obj"}) {
    SCOPED_TRACE(mesh);
    const QuadMesh quads = make_quad_mesh(load_mesh(mesh), BoundaryMode::kEdgeAndCorner);
    const Served served = compare_paths(quads, 3);
    EXPECT_LE(served.walked, served.gathered);
  }
}

TEST(ExtraordinaryPlans, LeaveNeighbourhoodsThatWrapOntoThemselvesToTheGatheredPath) {
  // The tetrahedral torus wraps everywhere; the valence-2 mesh has wrapped faces beside ordinary
  // ones of the same valences, so only the walk's check that its vertices differ keeps them out.
  for (const char* mesh : {"tests/data/osd/catmark_toroidal_tet.obj", "tests/data/osd/catmark_val2_interior.obj"}) {
    SCOPED_TRACE(mesh);
    const QuadMesh quads = make_quad_mesh(load_mesh(mesh), BoundaryMode::kEdgeAndCorner);
    const Served served = compare_paths(quads, 3);
    EXPECT_GT(served.wrapped, 0u) << "the mesh has faces whose corner rings meet a vertex twice";
  }
}

TEST(LayoutCounts, CountTheIrregularFacesOfEachSetOfCornerValences) {
  // The cube's six faces have four corners of valence 3 each; the sphere's regular faces are
  // not counted, and its faces at the eight valence-3 corners have one each.
  const QuadMesh cube = make_quad_mesh(load_mesh("data/cube.obj"), BoundaryMode::kEdgeAndCorner);
  const int threes[4] = {3, 3, 3, 3};
  EXPECT_EQ(LayoutCounts::of(cube).faces(layout_key(threes)), 6u);
  const QuadMesh sphere = make_quad_mesh(load_mesh("tests/data/mesh/cube_sphere_20.obj"), BoundaryMode::kEdgeAndCorner);
  const LayoutCounts counts = LayoutCounts::of(sphere);
  const int fours[4] = {4, 4, 4, 4};
  EXPECT_EQ(counts.faces(layout_key(fours)), 0u);
  std::size_t corner_faces = 0;
  for (int k = 0; k < 4; ++k) {
    int valence[4] = {4, 4, 4, 4};
    valence[k] = 3;
    corner_faces += counts.faces(layout_key(valence));
  }
  EXPECT_EQ(corner_faces, 8u * 3u);
}

TEST(ExtraordinaryPlans, PlanAfreshTheLayoutsOnTooFewFacesToRepayATable) {
  // A table costs a planning per three of its points; the car has layouts on a face or two.
  const QuadMesh quads = make_quad_mesh(load_mesh("tests/data/mesh/catmark_car.obj"), BoundaryMode::kEdgeAndCorner);
  const LayoutCounts counts = LayoutCounts::of(quads);
  NeighbourhoodGatherer gatherer(quads), walker(quads);
  FacePlanner planner(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform, kMaxValence);
  FacePlanCache cache;
  ExtraordinaryPlans plans(cache, 3, &counts);
  LocalMesh scratch;
  FacePlan plan;
  ControlGrid grid;
  CornerRings rings;
  std::size_t afresh = 0, tabulated = 0;
  for (std::uint32_t f = 0; f < quads.mesh.num_faces(); ++f) {
    const FaceIndex face(f);
    if (gatherer.gather_interior_regular(face, grid) || !gatherer.walk_corner_rings(face, rings)) continue;
    SCOPED_TRACE(f);
    const int table_points = 2 * ((rings.count - 4) / 2) - 16;
    const bool rare = counts.faces(layout_key(rings.valence)) < static_cast<std::size_t>((table_points + 2) / 3);
    const ExtraordinaryPlans::Outcome outcome = plans.plan(face, walker, scratch, planner, plan);
    EXPECT_EQ(outcome == ExtraordinaryPlans::Outcome::kAfresh, rare);
    afresh += rare;
    tabulated += outcome == ExtraordinaryPlans::Outcome::kPlanned;
  }
  EXPECT_GT(afresh, 0u);
  EXPECT_GT(tabulated, 0u);
}

}  // namespace
}  // namespace fdtess::testing
