// A split template (subd/split_template.h) is one local Catmull-Clark split written down as
// weights of the parent's points, found by running the splitter on unit points: applied, it
// gives the children the splitter gives, to rounding. The cache keeps each weight as an index into a palette of the distinct weights; a
// template with more distinct weights than the palette holds is served for its one use, with
// the same children.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "subd/regular_patch.h"
#include "subd/split.h"
#include "subd/split_template.h"
#include "tess/gather.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

constexpr double kTolerance = 1e-12;  // the meshes here have coordinates of order 1

void expect_near(const Vec3r& a, const Vec3r& b) {
  EXPECT_NEAR(a.x, b.x, kTolerance);
  EXPECT_NEAR(a.y, b.y, kTolerance);
  EXPECT_NEAR(a.z, b.z, kTolerance);
}

bool same_bits(const Vec3r& a, const Vec3r& b) {
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  return bits(a.x) == bits(b.x) && bits(a.y) == bits(b.y) && bits(a.z) == bits(b.z);
}

// Child k of `t` applied to `mesh`'s points: the 16 grid points of a regular child, or the
// points of the child's neighbourhood.
std::vector<Vec3r> child_points(const SplitTemplate& t, int k, const LocalMesh& mesh) {
  const SplitTemplate::Child& c = t.children[k];
  if (c.kind == SplitChild::kPatch) {
    std::vector<Vec3r> grid(16);
    t.rows(c.first_row, 16, mesh.points, grid.data());
    return grid;
  }
  LocalMesh child;
  t.child_mesh(k, mesh.points, child);
  return child.points;
}

// The same children from the splitter itself.
std::vector<Vec3r> split_child_points(const LocalMesh& mesh, int quad, int k, SplitChild kind) {
  LocalMesh refined, child;
  std::array<int, 4> child_quad{};
  SplitScratch scratch;
  EXPECT_TRUE(split_face(mesh, quad, CreaseMethod::kUniform, refined, child_quad, scratch));
  if (kind == SplitChild::kPatch) {
    ControlGrid grid;
    VertexRing ring;
    EXPECT_TRUE(gather_regular_patch(refined, child_quad[k], BoundaryMode::kEdgeAndCorner, grid, ring));
    return {grid.begin(), grid.end()};
  }
  extract_neighbourhood(refined, child_quad[k], child, scratch);
  return child.points;
}

void expect_children_as_split(const SplitTemplate& t, const LocalMesh& mesh, int quad) {
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    const std::vector<Vec3r> applied = child_points(t, k, mesh);
    const std::vector<Vec3r> split = split_child_points(mesh, quad, k, t.children[k].kind);
    ASSERT_EQ(applied.size(), split.size());
    for (std::size_t p = 0; p < applied.size(); ++p) expect_near(applied[p], split[p]);
  }
}

// The neighbourhoods of a mesh's faces that have an extraordinary corner.
struct Neighbourhoods {
  std::vector<LocalMesh> meshes;
  std::vector<int> quads;
};

Neighbourhoods irregular_neighbourhoods(const char* path) {
  const QuadMesh quads = make_quad_mesh(load_mesh(path), BoundaryMode::kEdgeAndCorner);
  NeighbourhoodGatherer gatherer(quads);
  Neighbourhoods out;
  for (std::uint32_t f : irregular_faces(quads)) {
    out.meshes.emplace_back();
    out.quads.push_back(gatherer.gather(FaceIndex(f), out.meshes.back()));
  }
  return out;
}

// Gives every edge of `mesh` a sharpness of its own between 0.05 and 0.95 (both sides of an
// edge alike; another for each `variant`) and sums them into the points' creases, so the split
// blends every rule by a different fraction: many distinct weights.
void sharpen_every_edge_differently(LocalMesh& mesh, int variant) {
  int edge = 1000 * variant;
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    for (int k = 0; k < 4; ++k) {
      const int other = mesh.across[q][k];
      if (other >= 0 && static_cast<std::size_t>(other / 4) < q) continue;  // set from the other side
      if (mesh.boundary[q][k]) continue;
      const double spread = std::fmod(0.618033988749895 * edge++, 1.0);  // no two edges alike
      const float s = static_cast<float>(0.05 + 0.9 * spread);
      mesh.sharpness[q][k] = s;
      if (other >= 0) mesh.sharpness[other / 4][other % 4] = s;
    }
  for (PointCrease& c : mesh.point_crease) c = {};
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    for (int k = 0; k < 4; ++k) {
      const int other = mesh.across[q][k];
      if (other >= 0 && static_cast<std::size_t>(other / 4) < q) continue;
      for (int end : {mesh.quads[q][k], mesh.quads[q][(k + 1) % 4]})
        add_edge(mesh.point_crease[end], mesh.sharpness[q][k]);
    }
}

TEST(SplitTemplates, GiveTheSplittersChildrenOnCreasedSmoothAndBoundaryNeighbourhoods) {
  // Each template is built from several runs of the splitter (three points a run); the boundary
  // meshes' regular children have phantom points.
  struct Case {
    const char* path;
    bool shared;  // whether some of its faces share a topology
  };
  for (const Case& c : {Case{"tests/data/osd/catmark_cube_creases1.obj", true},
                        Case{"tests/data/osd/catmark_pyramid.obj", true},
                        Case{"tests/data/osd/catmark_chaikin1.obj", true},
                        Case{"tests/data/osd/catmark_edgecorner.obj", false}, Case{"data/open_grid.obj", false}}) {
    const char* path = c.path;
    SCOPED_TRACE(path);
    const Neighbourhoods n = irregular_neighbourhoods(path);
    ASSERT_FALSE(n.meshes.empty());
    SplitTemplates templates(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform);
    for (std::size_t f = 0; f < n.meshes.size(); ++f) {
      SCOPED_TRACE(f);
      const SplitTemplate* t = templates.find(n.meshes[f], n.quads[f]);
      ASSERT_NE(t, nullptr);
      expect_children_as_split(*t, n.meshes[f], n.quads[f]);
    }
    EXPECT_GT(templates.cached(), 0u);
    if (c.shared) {
      EXPECT_LT(templates.cached(), n.meshes.size()) << "faces alike share a template";
    }
  }
}

TEST(RegularPatchSlots, GatherWhatGatherRegularPatchGathers) {
  // The two steps that template building uses give gather_regular_patch's result and grid.
  for (const char* path : {"tests/data/osd/catmark_edgecorner.obj", "data/open_grid.obj",
                           "tests/data/osd/catmark_chaikin1.obj"}) {
    SCOPED_TRACE(path);
    const Neighbourhoods n = irregular_neighbourhoods(path);
    int regular = 0;
    for (std::size_t f = 0; f < n.meshes.size(); ++f) {
      LocalMesh refined;
      std::array<int, 4> child_quad{};
      SplitScratch scratch;
      ASSERT_TRUE(split_face(n.meshes[f], n.quads[f], CreaseMethod::kUniform, refined, child_quad, scratch));
      for (int k = 0; k < 4; ++k) {
        ControlGrid direct, stepped;
        VertexRing ring;
        PatchSlots slots;
        const bool gathered = gather_regular_patch(refined, child_quad[k], BoundaryMode::kEdgeAndCorner, direct, ring);
        const bool found = regular_patch_slots(refined, child_quad[k], BoundaryMode::kEdgeAndCorner, slots, ring) &&
                           grid_from_slots(refined.points, slots, stepped);
        ASSERT_EQ(found, gathered);
        if (!gathered) continue;
        ++regular;
        for (int s = 0; s < 16; ++s) EXPECT_TRUE(same_bits(direct[s], stepped[s])) << s;
      }
    }
    EXPECT_GT(regular, 0);
  }
}

TEST(SplitPoints, MakeWhatSplitFaceMakesFromOtherPointsOnTheSameTopology) {
  // Template building splits one topology many times with other points: the first split
  // records how it made the refined points, the others only make them again.
  for (const char* path : {"tests/data/osd/catmark_cube_creases1.obj", "tests/data/osd/catmark_edgecorner.obj",
                           "tests/data/osd/catmark_chaikin1.obj", "data/open_grid.obj"}) {
    for (CreaseMethod method : {CreaseMethod::kUniform, CreaseMethod::kChaikin}) {
      SCOPED_TRACE(std::string(path) + (method == CreaseMethod::kChaikin ? " chaikin" : " uniform"));
      const Neighbourhoods n = irregular_neighbourhoods(path);
      ASSERT_FALSE(n.meshes.empty());
      for (std::size_t f = 0; f < n.meshes.size(); ++f) {
        LocalMesh refined;
        std::array<int, 4> child_quad{};
        SplitScratch scratch;
        SplitRecipe recipe;
        ASSERT_TRUE(split_face(n.meshes[f], n.quads[f], method, refined, child_quad, scratch, &recipe));
        LocalMesh moved = n.meshes[f];  // the same topology, every point elsewhere
        for (std::size_t p = 0; p < moved.points.size(); ++p)
          moved.points[p] = 1.7 * moved.points[p] + Vec3r{0.3 + 0.01 * double(p), -0.2, 0.9 - 0.02 * double(p)};
        ASSERT_TRUE(split_face(moved, n.quads[f], method, refined, child_quad, scratch));
        std::vector<Vec3r> again;
        split_points(moved, recipe, method, again, scratch);
        ASSERT_EQ(again.size(), refined.points.size());
        for (std::size_t p = 0; p < again.size(); ++p)
          EXPECT_TRUE(same_bits(again[p], refined.points[p])) << "face " << f << ", point " << p;
      }
    }
  }
}

TEST(SplitTemplates, GiveTheSameBitsWhateverOrderTheirPaletteWasFilledIn) {
  // Two caches meet the faces in opposite orders, so their palettes hold the weights in other
  // orders and other templates sit beside each one; every child must still come out alike.
  const Neighbourhoods n = irregular_neighbourhoods("tests/data/osd/catmark_cube_creases1.obj");
  ASSERT_GT(n.meshes.size(), 1u);
  SplitTemplates forward(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform);
  SplitTemplates backward(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform);
  std::vector<std::vector<std::vector<Vec3r>>> children(n.meshes.size());
  for (std::size_t f = 0; f < n.meshes.size(); ++f) {
    const SplitTemplate* t = forward.find(n.meshes[f], n.quads[f]);
    ASSERT_NE(t, nullptr);
    for (int k = 0; k < 4; ++k) children[f].push_back(child_points(*t, k, n.meshes[f]));
  }
  for (std::size_t f = n.meshes.size(); f-- > 0;) {
    SCOPED_TRACE(f);
    const SplitTemplate* t = backward.find(n.meshes[f], n.quads[f]);
    ASSERT_NE(t, nullptr);
    for (int k = 0; k < 4; ++k) {
      const std::vector<Vec3r> again = child_points(*t, k, n.meshes[f]);
      ASSERT_EQ(again.size(), children[f][k].size());
      for (std::size_t p = 0; p < again.size(); ++p)
        EXPECT_TRUE(same_bits(again[p], children[f][k][p])) << "child " << k << ", point " << p;
    }
  }
  EXPECT_EQ(forward.cached(), backward.cached());
}

TEST(SplitTemplates, TemplatesWithWeightsBeyondThePaletteServeTheirOneUse) {
  // Faces at the pole of valence 64, each time with other sharpnesses on its neighbourhood's
  // edges: each split brings its own 150 or so distinct weights, so the palette of 256 is full
  // after the first few, though the cache has room for 128 templates of this size.
  const Neighbourhoods n = irregular_neighbourhoods("tests/data/osd/catmark_pole64.obj");
  ASSERT_FALSE(n.meshes.empty());
  std::size_t pole = 0;
  for (std::size_t f = 1; f < n.meshes.size(); ++f)
    if (n.meshes[f].points.size() > n.meshes[pole].points.size()) pole = f;
  constexpr int kVariants = 6;
  SplitTemplates templates(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform);
  for (int v = 0; v < kVariants; ++v) {
    SCOPED_TRACE(v);
    LocalMesh mesh = n.meshes[pole];
    sharpen_every_edge_differently(mesh, v);
    const SplitTemplate* t = templates.find(mesh, n.quads[pole]);
    ASSERT_NE(t, nullptr);
    expect_children_as_split(*t, mesh, n.quads[pole]);
  }
  EXPECT_GE(templates.cached(), 1u);
  EXPECT_LT(templates.cached(), static_cast<std::size_t>(kVariants)) << "the full palette kept some out";
  // A kept one is found again, not built again.
  const std::size_t kept = templates.cached();
  LocalMesh first = n.meshes[pole];
  sharpen_every_edge_differently(first, 0);
  ASSERT_NE(templates.find(first, n.quads[pole]), nullptr);
  EXPECT_EQ(templates.cached(), kept);
}

}  // namespace
}  // namespace fdtess::testing
