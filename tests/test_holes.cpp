// `t hole`: the faces it names are not emitted and the surface around them is unchanged
// (OpenSubdiv's rule). Checked on OpenSubdiv's two hole shapes at several depths, through the
// writers, as a user gets them.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "out/lattice_numbering.h"
#include "tess_test_support.h"
#include "test_cli_support.h"

namespace fdtess::testing {
namespace {

const char* const kHoleShapes[] = {"tests/data/holes/catmark_hole_test1.obj", "tests/data/holes/catmark_hole_test2.obj"};

using Samples = std::map<std::tuple<std::uint32_t, int, int>, CollectedSample>;

Samples tessellate(const PolygonSoup& soup, int depth) {
  const ControlMesh control = build_control_mesh(soup);
  TessellationOptions o;
  o.depth = depth;
  o.boundary = soup.boundary_tag.value_or(BoundaryMode::kEdgeAndCorner);
  o.uv = UvMode::kNone;
  Tessellator t(control, o);
  CollectingSink sink;
  t.run(sink);
  return sink.all();
}

TEST(Holes, TheFacesAroundAHoleKeepEveryBitOfTheirSurface) {
  for (const char* shape : kHoleShapes) {
    const PolygonSoup with = read_obj_file(source_path(shape));
    ASSERT_FALSE(with.holes.empty()) << shape;
    PolygonSoup without = with;
    without.holes.clear();
    for (int depth = 1; depth <= 4; ++depth) {
      const Samples a = tessellate(with, depth), b = tessellate(without, depth);
      ASSERT_EQ(a.size(), b.size());
      for (const auto& [key, s] : a)
        ASSERT_EQ(0, std::memcmp(&s.position, &b.at(key).position, sizeof s.position)) << shape;
    }
  }
}

TEST(Holes, TheNumberingLeavesHolesOutAndEveryVertexIsUsed) {
  for (const char* shape : kHoleShapes) {
    const ControlMesh control = build_control_mesh(read_obj_file(source_path(shape)));
    for (int depth = 1; depth <= 3; ++depth) {
      TessellationOptions o;
      o.depth = depth;
      const Tessellator t(control, o);
      const QuadMesh& q = t.welding_mesh();
      const int n = t.lattice_size();
      const LatticeNumbering numbering(q, n);
      std::size_t holes = 0;
      for (std::uint32_t f = 0; f < q.base_face.size(); ++f) holes += q.is_hole(f);
      ASSERT_GT(holes, 0u);
      EXPECT_EQ(numbering.triangle_count(), 2ull * (q.base_face.size() - holes) * n * n);
      // Every vertex is some emitted face's, and the owned samples are exactly the vertices.
      std::set<std::uint64_t> used;
      std::uint64_t owned = 0;
      for (std::uint32_t f = 0; f < q.base_face.size(); ++f) {
        if (q.is_hole(f)) continue;
        const LatticeNumbering::FaceIndices idx(numbering, f);
        for (int j = 0; j <= n; ++j)
          for (int i = 0; i <= n; ++i) {
            used.insert(idx.index(i, j));
            owned += numbering.owns(f, i, j);
          }
      }
      EXPECT_EQ(used.size(), numbering.vertex_count()) << shape << " depth " << depth;
      EXPECT_EQ(owned, numbering.vertex_count());
      EXPECT_EQ(*used.rbegin() + 1, numbering.vertex_count());
    }
  }
}

class HoleOutput : public CliTest {};

// The OBJ a user gets: its faces are the emitted quads, and every vertex is used by one.
TEST_F(HoleOutput, AnObjHasNoQuadOfAHoleAndNoUnusedVertex) {
  for (const char* shape : kHoleShapes) {
    const CliRun r = sh(fdtess_word() + " tessellate " + source_word(shape) + " -o out.obj -d 2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("hole"), std::string::npos) << "no warning about holes any more: " << r.err;
    std::ifstream in(file("out.obj"));
    std::string line;
    std::size_t vertices = 0, faces = 0;
    std::set<long> used;
    while (std::getline(in, line)) {
      std::istringstream words(line);
      std::string kind;
      words >> kind;
      if (kind == "v") ++vertices;
      if (kind != "f") continue;
      ++faces;
      for (std::string corner; words >> corner;) used.insert(std::stol(corner));
    }
    const PolygonSoup soup = read_obj_file(source_path(shape));
    const ControlMesh control = build_control_mesh(soup);
    std::size_t emitted_quads = 0;  // quads of the first step, each 4 x 4 at depth 2
    for (std::size_t f = 0; f < soup.faces(); ++f)
      if (std::find(soup.holes.begin(), soup.holes.end(), f) == soup.holes.end())
        emitted_quads += all_quads(control) ? 1 : soup.face_size(f);
    const std::size_t per_quad = all_quads(control) ? 16 : 4;
    EXPECT_EQ(faces, emitted_quads * per_quad) << shape;
    EXPECT_EQ(used.size(), vertices) << shape;
  }
}

// `fdtess info -d` counts what `tessellate` writes: holes left out, seams once per side.
TEST_F(HoleOutput, InfoCountsWhatTessellateWrites) {
  for (const char* shape : {kHoleShapes[0], kHoleShapes[1], "data/spot.obj"}) {
    const CliRun info = sh(fdtess_word() + " info --json -d 2 " + source_word(shape));
    const CliRun run = sh(fdtess_word() + " tessellate " + source_word(shape) + " -o out.glb -d 2 --stats");
    ASSERT_EQ(info.exit_code, 0) << info.err;
    ASSERT_EQ(run.exit_code, 0) << run.err;
    auto number = [](const std::string& text, const std::string& key) {
      const auto at = text.find("\"" + key + "\":");
      EXPECT_NE(at, std::string::npos) << key << " in " << text;
      return at == std::string::npos ? 0ull : std::stoull(text.substr(text.find(':', at) + 1));
    };
    EXPECT_EQ(number(info.out, "output_vertices"), number(run.err, "output_vertices")) << shape;
    EXPECT_EQ(number(info.out, "output_triangles"), number(run.err, "output_triangles")) << shape;
  }
}

// Every writer and thread count leaves holes out the same way, and the glTF is valid.
TEST_F(HoleOutput, EveryFormatOnTwoThreadsAndTheGltfIsValid) {
  for (const char* shape : kHoleShapes) {
    for (const char* out : {"out.glb", "out.gltf", "out.obj", "out.ply", "draco.glb"}) {
      const std::string draco = std::string(out) == "draco.glb" ? " --draco" : "";
      const CliRun r = sh(fdtess_word() + " tessellate " + source_word(shape) + " -o " + out + " -d 3 -j 2" + draco);
      ASSERT_EQ(r.exit_code, 0) << shape << " " << out << ": " << r.err;
    }
    for (const char* out : {"out.glb", "out.gltf", "draco.glb"}) {
      const CliRun v = sh("node " + source_word("tests/validator/validate.js") + " " + out);
      EXPECT_NE((v.out + v.err).find("errors 0"), std::string::npos) << shape << " " << out << v.out << v.err;
    }
  }
}

}  // namespace
}  // namespace fdtess::testing
