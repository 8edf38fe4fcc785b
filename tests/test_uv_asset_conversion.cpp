// A textured glTF asset converted as a user converts it, checked for what makes a texture
// survive: its UV islands. Every UV-seam edge of the input becomes 2^depth seam edges of the
// output (an edge of the control mesh is 2^depth lattice steps long), no more (no island cut
// apart) and no fewer (no island glued to another), and the output is valid glTF.
//
// Seam edges are counted the same way on both sides: read the file with fdtess's glTF reader,
// which welds vertices by exact position and keeps one UV entry per distinct value at a vertex,
// and count the edges whose two faces disagree on a UV at either end (UvMesh::seam_edges). The
// output's seams can only weld because the two sides of a seam carry identical position bits.
#include <gtest/gtest.h>

#include "io/read_input.h"
#include "mesh/uv_mesh.h"
#include "tess_test_support.h"
#include "test_cli_support.h"

namespace fdtess::testing {
namespace {

std::size_t seam_edges_of(const std::string& path) {
  const ControlMesh control = build_control_mesh(read_input(path, ReadOptions{}));
  EXPECT_FALSE(control.soup.corner_uv.empty()) << path;
  return build_uv_mesh(control, UvMode::kBoundaries, BoundaryMode::kEdgeAndCorner, false).seam_edges;
}

class UvAssetConversion : public CliTest {
 protected:
  void convert(const std::string& options) {
    const CliRun r = sh(fdtess_word() + " tessellate " + source_word(kAsset) + " -o out.glb " + options);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const CliRun v = sh("node " + source_word("tests/validator/validate.js") + " out.glb");
    EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
    EXPECT_NE((v.out + v.err).find("errors 0"), std::string::npos) << v.out << v.err;
  }
  static constexpr const char* kAsset = "tests/data/io/gltf/BoxTextured.glb";
};

TEST_F(UvAssetConversion, EverySeamEdgeBecomesTwoToTheDepthSeamEdges) {
  const std::size_t input = seam_edges_of(source_path(kAsset));
  ASSERT_GT(input, 0u);
  for (int depth = 1; depth <= 4; ++depth) {
    for (const char* mode : {"boundaries", "linear", "smooth"}) {
      convert("-d " + std::to_string(depth) + " --uv " + mode);
      EXPECT_EQ(seam_edges_of(file("out.glb").string()), input << depth) << "depth " << depth << " " << mode;
    }
  }
}

TEST_F(UvAssetConversion, DracoOutputKeepsTheIslandsToo) {
  convert("-d 2 --draco");
  EXPECT_EQ(seam_edges_of(file("out.glb").string()), seam_edges_of(source_path(kAsset)) << 2);
}

}  // namespace
}  // namespace fdtess::testing
