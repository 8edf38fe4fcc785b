// A tabulated plan (tess/face_plan_cache.h) is the planner's plan as a linear map: for every
// irregular face it serves, the emitter gives every lattice sample once, with the planner's
// limit positions and normals to rounding (the smallest sub-patches come as lattice points). A table is a function of its key
// alone, so the order in which faces come, and what the cache had to evict, never change a bit.
// Neighbourhoods whose plans are not linear (creases, a boundary) are left to the planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "tess/face_emitter.h"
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

// Every lattice sample of a plan, as the emitter gives it, sample by sample.
struct Samples {
  int n = 0;
  std::vector<Vec3r> position, normal;
  std::vector<int> hits;
  explicit Samples(int size) : n(size + 1), position(n * n), normal(n * n), hits(n * n) {}
  void sample(int i, int j, const Vec3r& p, const Vec3r& du, const Vec3r& dv) {
    put(i, j, p, normalized(cross(du, dv)));
  }
  void point(int i, int j, const LimitSample& s) { put(i, j, s.position, s.normal); }
  void end_row(int) {}
  void put(int i, int j, const Vec3r& p, const Vec3r& nrm) {
    position[j * n + i] = p;
    normal[j * n + i] = nrm;
    ++hits[j * n + i];
  }
};

Samples samples_of(const FacePlan& plan) {
  Samples s(plan.size);
  FaceEmitter<double> emitter(true);
  emitter.emit(plan, s);
  return s;
}

void expect_same_samples(const FacePlan& planned, const FacePlan& tabulated) {
  ASSERT_EQ(planned.size, tabulated.size);
  const Samples a = samples_of(planned), b = samples_of(tabulated);
  for (int k = 0; k < a.n * a.n; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(b.hits[k], 1) << "each lattice point once";
    expect_near(a.position[k], b.position[k], "limit position");
    EXPECT_NEAR(a.normal[k].x, b.normal[k].x, 1e-10);
    EXPECT_NEAR(a.normal[k].y, b.normal[k].y, 1e-10);
    EXPECT_NEAR(a.normal[k].z, b.normal[k].z, 1e-10);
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

// Points of `plan` that lie on one of its patches (whose sample every emitter takes instead).
int points_on_patches(const FacePlan& plan) {
  int on = 0;
  for (const PlacedPoint& pt : plan.points)
    for (const PlacedPatch& p : plan.patches)
      if (pt.i >= p.i0 && pt.i <= p.i0 + p.size && pt.j >= p.j0 && pt.j <= p.j0 + p.size) {
        ++on;
        break;
      }
  return on;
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
        expect_same_samples(planned, tabulated);
        EXPECT_EQ(points_on_patches(tabulated), 0) << "a table computes no point that a patch gives";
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

TEST(FacePlanCache, ACacheOfNoCapacityRefusesEveryFace) {
  const QuadMesh quads = make_quad_mesh(load_mesh("data/tri_ngon.obj"), BoundaryMode::kEdgeAndCorner);
  NeighbourhoodGatherer gatherer(quads);
  FacePlanner planner(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform, kMaxValence);
  FacePlanCache cache(0);
  LocalMesh neighbourhood;
  FacePlan plan;
  const std::vector<std::uint32_t> faces = irregular_faces(quads);
  ASSERT_FALSE(faces.empty());
  for (const std::uint32_t f : faces) {
    const int q = gatherer.gather(FaceIndex(f), neighbourhood);
    EXPECT_FALSE(cache.plan(neighbourhood, q, 3, planner, plan)) << "face " << f;
  }
  EXPECT_EQ(cache.tables(), 0u);
  EXPECT_EQ(cache.bytes(), 0u);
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

TEST(FacePlanCache, EvictsTheTablesNothingElseHoldsFirst) {
  const QuadMesh quads = make_quad_mesh(load_mesh("data/tri_ngon.obj"), BoundaryMode::kEdgeAndCorner);
  NeighbourhoodGatherer gatherer(quads);
  FacePlanner planner(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform, kMaxValence);
  LocalMesh neighbourhood;
  const std::vector<std::uint32_t> faces = irregular_faces(quads);
  ASSERT_FALSE(faces.empty());
  const int q = gatherer.gather(FaceIndex(faces[0]), neighbourhood);
  // One face's tables at three depths are three keys; what each takes in a cache:
  FacePlanCache probe(64u << 20);
  std::size_t bytes[3];
  for (int depth = 1; depth <= 3; ++depth) {
    const std::size_t before = probe.bytes();
    ASSERT_NE(probe.table(neighbourhood, q, depth, planner), nullptr);
    bytes[depth - 1] = probe.bytes() - before;
  }
  // Room for any two of them, not for all three: the third evicts one.
  FacePlanCache cache(bytes[0] + bytes[1] + bytes[2] - 1);
  const std::shared_ptr<const LinearFacePlan> held = cache.table(neighbourhood, q, 1, planner);  // oldest, held
  ASSERT_NE(cache.table(neighbourhood, q, 2, planner), nullptr);                                 // not held
  ASSERT_NE(cache.table(neighbourhood, q, 3, planner), nullptr);
  EXPECT_EQ(cache.tables(), 2u);
  EXPECT_LE(cache.bytes(), cache.capacity());
  EXPECT_EQ(cache.table(neighbourhood, q, 1, planner), held)
      << "the least recently used table is held outside the cache: evicting it frees nothing";
}

}  // namespace
}  // namespace fdtess::testing
