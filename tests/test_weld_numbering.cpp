// The welded lattice numbering (src/out/lattice_numbering.h): counts from the topology, owned
// samples numbered consecutively in emission order, shared samples found through their owner.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/obj_reader.h"
#include "out/lattice_numbering.h"
#include "out/vertex_stream.h"
#include "tess_test_support.h"

namespace fdtess {
namespace {

using testing::CollectingSink;
using testing::load_mesh;

const char* const kMeshes[] = {"data/cube.obj", "data/torus_4x4.obj", "data/tri_ngon.obj",
                               "data/open_grid.obj"};

// V + E(N-1) + F(N-1)^2 over the quad mesh, V counting vertices that have a face.
std::uint64_t expected_vertices(const QuadMesh& q, int n) {
  std::uint64_t v = 0;
  for (VertexIndex vi : q.mesh.vertices())
    if (!q.mesh.is_isolated(vi)) ++v;
  const std::uint64_t m = n - 1;
  return v + q.mesh.num_edges() * m + q.mesh.num_faces() * m * m;
}

struct Case {
  std::string mesh;
  int depth;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  for (const char* mesh : kMeshes)
    for (int depth = 1; depth <= 4; ++depth) c.push_back({mesh, depth});
  c.push_back({"data/cube.obj", 0});
  c.push_back({"data/torus_4x4.obj", 0});
  return c;
}

TEST(WeldNumbering, CountsFollowFromTheTopology) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.mesh + " depth " + std::to_string(c.depth));
    const ControlMesh control = load_mesh(c.mesh);
    const Tessellator t(control, {c.depth, BoundaryMode::kEdgeAndCorner, true});
    const int n = t.lattice_size();
    const LatticeNumbering numbering(t.quad_mesh(), n);
    EXPECT_EQ(numbering.vertex_count(), expected_vertices(t.quad_mesh(), n));
    EXPECT_EQ(numbering.triangle_count(), 2ull * t.faces() * n * n);
  }
}

// Owned samples, taken in the order the tessellator emits them, get 0, 1, 2, ...; every lattice
// point of a face gets a distinct index below the count; and the point a shared index stands for
// is the same surface point from every face that uses it.
TEST(WeldNumbering, OwnedSamplesAreNumberedInEmissionOrderAndSharedOnesAgree) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.mesh + " depth " + std::to_string(c.depth));
    const ControlMesh control = load_mesh(c.mesh);
    const Tessellator t(control, {c.depth, BoundaryMode::kEdgeAndCorner, true});
    CollectingSink sink;
    t.run(sink);
    const int n = t.lattice_size();
    const LatticeNumbering numbering(t.quad_mesh(), n);

    std::uint64_t next = 0;
    std::vector<Vec3r> owner_position(numbering.vertex_count());
    for (std::uint32_t f = 0; f < t.faces(); ++f) {
      const LatticeNumbering::FaceIndices face(numbering, f);
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
          if (numbering.owns(f, i, j)) {
            ASSERT_EQ(face.index(i, j), next) << "face " << f << " (" << i << ", " << j << ")";
            owner_position[next++] = sink.all().at({f, i, j}).position;
          }
    }
    EXPECT_EQ(next, numbering.vertex_count());

    // Shared samples are evaluated by each face; they agree to rounding.
    constexpr double kTolerance = 1e-9;
    std::vector<int> uses(numbering.vertex_count(), 0);
    for (std::uint32_t f = 0; f < t.faces(); ++f) {
      const LatticeNumbering::FaceIndices face(numbering, f);
      std::set<std::uint64_t> seen;
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          const std::uint64_t k = face.index(i, j);
          ASSERT_LT(k, numbering.vertex_count());
          EXPECT_TRUE(seen.insert(k).second) << "face " << f << " uses index " << k << " twice";
          ++uses[k];
          const Vec3r p = sink.all().at({f, i, j}).position, q = owner_position[k];
          EXPECT_NEAR(p.x, q.x, kTolerance);
          EXPECT_NEAR(p.y, q.y, kTolerance);
          EXPECT_NEAR(p.z, q.z, kTolerance);
        }
    }
    for (std::uint64_t k = 0; k < uses.size(); ++k) ASSERT_GE(uses[k], 1) << "index " << k;
  }
}

// On a closed all-quad mesh, interior samples are used by one face, edge samples by two, and a
// corner by as many faces as its valence.
TEST(WeldNumbering, SharingMatchesTheTopologyOfTheTorus) {
  const ControlMesh control = load_mesh("data/torus_4x4.obj");
  const Tessellator t(control, {2, BoundaryMode::kEdgeAndCorner, true});
  const int n = t.lattice_size();
  const LatticeNumbering numbering(t.quad_mesh(), n);
  std::vector<int> uses(numbering.vertex_count(), 0);
  for (std::uint32_t f = 0; f < t.faces(); ++f) {
    const LatticeNumbering::FaceIndices face(numbering, f);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) ++uses[face.index(i, j)];
  }
  std::map<int, int> histogram;
  for (int u : uses) ++histogram[u];
  const std::uint64_t m = n - 1;
  EXPECT_EQ(histogram[1], static_cast<int>(16 * m * m));
  EXPECT_EQ(histogram[2], static_cast<int>(32 * m));
  EXPECT_EQ(histogram[4], 16);
  EXPECT_EQ(histogram.size(), 3u);
}

TEST(WeldNumbering, IsolatedControlVerticesProduceNothing) {
  std::istringstream obj(
      "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
      "v 5 5 5\n"  // used by no face
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 1 5 8 4\nf 2 3 7 6\n");
  const ControlMesh control = build_control_mesh(read_obj(obj, "isolated.obj"));
  const Tessellator t(control, {2, BoundaryMode::kEdgeAndCorner, true});
  const LatticeNumbering numbering(t.quad_mesh(), t.lattice_size());
  EXPECT_EQ(numbering.vertex_count(), 8u + 12u * 3 + 6u * 9);
}

TEST(WeldNumbering, SplitRangesHaveTheCountsOfTheirOwnNumbering) {
  const ControlMesh control = load_mesh("data/tri_ngon.obj");
  const Tessellator t(control, {3, BoundaryMode::kEdgeAndCorner, true});
  const int n = t.lattice_size();
  const std::uint64_t limit = 200;
  const std::vector<FaceRange> ranges =
      split_faces(t.quad_mesh(), n, [&](std::uint64_t v, std::uint64_t) { return v <= limit; });
  ASSERT_GT(ranges.size(), 1u);
  std::uint32_t next = 0;
  std::uint64_t triangles = 0;
  for (const FaceRange& r : ranges) {
    EXPECT_EQ(r.first, next);
    next = r.last;
    const LatticeNumbering part(t.quad_mesh(), n, r);
    EXPECT_LE(part.vertex_count(), limit);
    triangles += part.triangle_count();
    // A part's numbering is complete by itself: its faces' indices cover 0..count-1.
    std::vector<bool> used(part.vertex_count(), false);
    for (std::uint32_t f = r.first; f < r.last; ++f) {
      const LatticeNumbering::FaceIndices face(part, f);
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) used.at(face.index(i, j)) = true;
    }
    for (bool u : used) EXPECT_TRUE(u);
  }
  EXPECT_EQ(next, t.faces());
  EXPECT_EQ(triangles, 2ull * t.faces() * n * n);
}

class KeepVertices : public VertexWriter {
 public:
  void vertices(std::span<const FloatVertex> run) override { all.insert(all.end(), run.begin(), run.end()); }
  std::vector<FloatVertex> all;
};

bool same(const FloatVertex& a, const FloatVertex& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Each part's vertex buffer holds, for every sample its faces use, the very value the whole
// mesh's buffer has: seam samples come from their owner, so parts meet without cracks.
TEST(WeldNumbering, PartsShareTheirSeamSamplesBitForBit) {
  for (const char* mesh : {"data/torus_4x4.obj", "data/tri_ngon.obj", "data/open_grid.obj"}) {
    SCOPED_TRACE(mesh);
    const ControlMesh control = load_mesh(mesh);
    const Tessellator t(control, {3, BoundaryMode::kEdgeAndCorner, true});
    const int n = t.lattice_size();
    const LatticeNumbering whole(t.quad_mesh(), n);
    KeepVertices all;
    EXPECT_EQ(run_vertex_pass(t, whole, all, {}), whole.vertex_count());
    const std::vector<FaceRange> ranges =
        split_faces(t.quad_mesh(), n, [](std::uint64_t v, std::uint64_t) { return v <= 150; });
    ASSERT_GT(ranges.size(), 2u);
    std::size_t imported = 0;
    for (const FaceRange& r : ranges) {
      const LatticeNumbering part(t.quad_mesh(), n, r);
      KeepVertices kept;
      EXPECT_EQ(run_vertex_pass(t, part, kept, {}), part.vertex_count());
      imported += part.imports().size();
      for (std::uint32_t f = r.first; f < r.last; ++f) {
        const LatticeNumbering::FaceIndices in_part(part, f), in_whole(whole, f);
        for (int j = 0; j <= n; ++j)
          for (int i = 0; i <= n; ++i)
            ASSERT_TRUE(same(kept.all.at(in_part.index(i, j)), all.all.at(in_whole.index(i, j))))
                << "face " << f << " (" << i << ", " << j << ")";
      }
    }
    EXPECT_GT(imported, 0u);
  }
}

}  // namespace
}  // namespace fdtess
