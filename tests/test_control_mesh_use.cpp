// A Tessellator made with ControlMeshUse::kTake moves an all-quad control mesh's Surface_mesh
// into its quad mesh instead of copying it (the largest array of a run, once instead of twice),
// and tessellates exactly as one that copies: same samples to the bit, textured or not. A mesh
// that takes the global Catmull-Clark step is refined from the control mesh, which stays.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "mesh/manifold_builder.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

bool same_bits(const Vec3r& a, const Vec3r& b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec2r& a, const Vec2r& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The number of samples that differ in any bit, or -1 when the two runs have different samples.
int differing_samples(const Tessellator& a, const Tessellator& b) {
  CollectingSink sa, sb;
  a.run(sa);
  b.run(sb);
  if (sa.all().size() != sb.all().size() || sa.order_errors || sb.order_errors) return -1;
  int differing = 0;
  for (const auto& [key, s] : sa.all()) {
    const auto it = sb.all().find(key);
    if (it == sb.all().end()) return -1;
    const CollectedSample& t = it->second;
    differing += !same_bits(s.position, t.position) || !same_bits(s.normal, t.normal) || s.has_uv != t.has_uv ||
                 !same_bits(s.uv, t.uv);
  }
  return differing;
}

TEST(ControlMeshUse, TakingAnAllQuadMeshMovesItsConnectivityAndChangesNoSample) {
  int textured = 0;
  for (const std::string mesh : {"data/torus_4x4.obj", "data/open_grid.obj", "tests/data/mesh/catmark_torus.obj"})
    for (const UvMode uv : {UvMode::kNone, UvMode::kLinear, UvMode::kBoundaries}) {
      SCOPED_TRACE(mesh + ", uv " + uv_mode_name(uv));
      const ControlMesh reference = load_mesh(mesh);
      ControlMesh taken = reference;
      ASSERT_TRUE(all_quads(taken));
      TessellationOptions options;
      options.depth = 3;
      options.uv = uv;
      const Tessellator copying(reference, options);
      const Tessellator taking(taken, options, ControlMeshUse::kTake);
      EXPECT_EQ(taken.mesh.number_of_halfedges(), 0u) << "moved, not copied";
      EXPECT_EQ(taking.quad_mesh().mesh.number_of_halfedges(), reference.mesh.number_of_halfedges());
      EXPECT_EQ(taken.soup.face_vertices, reference.soup.face_vertices) << "the soup stays";
      EXPECT_EQ(taking.has_uvs(), copying.has_uvs());
      EXPECT_EQ(differing_samples(copying, taking), 0);
      textured += taking.has_uvs();
    }
  EXPECT_EQ(textured, 2) << "catmark_torus.obj, in two UV modes";
}

TEST(ControlMeshUse, AMeshThatIsRefinedFirstKeepsItsControlMesh) {
  const ControlMesh reference = load_mesh("data/tri_ngon.obj");
  ControlMesh taken = reference;
  ASSERT_FALSE(all_quads(taken));
  TessellationOptions options;
  options.depth = 2;
  const Tessellator copying(reference, options);
  const Tessellator taking(taken, options, ControlMeshUse::kTake);
  EXPECT_EQ(taken.mesh.number_of_halfedges(), reference.mesh.number_of_halfedges());
  EXPECT_EQ(differing_samples(copying, taking), 0);
}

TEST(ControlMeshUse, CopyingLeavesTheControlMeshAsItIs) {
  const ControlMesh reference = load_mesh("data/torus_4x4.obj");
  ControlMesh copied = reference;
  TessellationOptions options;
  options.depth = 2;
  const Tessellator tessellator(copied, options, ControlMeshUse::kCopy);
  EXPECT_EQ(copied.mesh.number_of_halfedges(), reference.mesh.number_of_halfedges());
  EXPECT_TRUE(same_connectivity(copied.mesh, tessellator.quad_mesh().mesh));
}

}  // namespace
}  // namespace fdtess::testing
