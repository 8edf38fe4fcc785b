// position_bounds (src/out/position_bounds.h): the bounds of the vertex pass, found by
// tessellating only the faces whose control points reach the extremes, must be exactly those of
// the whole pass, to the bit, and must leave most faces of a large mesh out.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "out/binary_stream.h"
#include "out/lattice_numbering.h"
#include "out/position_bounds.h"
#include "tess_test_support.h"

namespace fdtess {
namespace {

using testing::load_mesh;

Bounds whole_pass_bounds(const Tessellator& t, const LatticeNumbering& numbering) {
  BinaryVertexWriter bounds_only(nullptr, false);
  run_vertex_pass(t, numbering, bounds_only, nullptr);
  return bounds_only.bounds;
}

template <std::size_t N>
bool same_bits(const std::array<float, N>& a, const std::array<float, N>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(float) * N) == 0;
}

// All of two Bounds, texture coordinates included, to the bit.
bool same_bits(const Bounds& a, const Bounds& b) {
  return same_bits(a.min, b.min) && same_bits(a.max, b.max) && same_bits(a.uv_min, b.uv_min) &&
         same_bits(a.uv_max, b.uv_max);
}

// What position_bounds promises: the whole pass's Bounds, with the texture coordinates of a pass
// without them, where every vertex has (0, 0).
Bounds promised_bounds(const Tessellator& t, const LatticeNumbering& numbering) {
  Bounds b = whole_pass_bounds(t, numbering);
  if (t.has_uvs() && b.min[0] <= b.max[0]) b.uv_min = b.uv_max = {0, 0};
  return b;
}

// A surface moved off the origin, so that no extreme is zero and the faces are left out.
ControlMesh moved(const std::string& mesh, double dx) {
  PolygonSoup soup = read_obj_file(testing::source_path(mesh));
  for (Vec3d& p : soup.positions) p[0] += dx, p[1] += 0.5 * dx, p[2] -= 0.25 * dx;
  return build_control_mesh(std::move(soup));
}

TEST(PositionBounds, AreTheWholePassBoundsToTheBitOnEveryBundledMesh) {
  const char* meshes[] = {"data/cube.obj", "data/spot.obj", "data/torus_4x4.obj", "data/tri_ngon.obj",
                          "data/open_grid.obj", "tests/data/mesh/catmark_car.obj",
                          "tests/data/mesh/catmark_edgeonly.obj", "tests/data/mesh/catmark_xord_interior.obj",
                          "tests/data/mesh/catmark_toroidal_tet.obj", "tests/data/mesh/catmark_quadstrips.obj",
                          "tests/data/holes/catmark_hole_test1.obj"};
  std::size_t imports = 0, with_uvs = 0, without_uvs = 0;
  for (const char* mesh : meshes)
    for (const double dx : {0.0, 3.25})
      for (const int depth : {1, 3}) {
        const ControlMesh control = moved(mesh, dx);
        TessellationOptions options;
        options.depth = depth;
        const Tessellator t(control, options);
        const auto faces = static_cast<std::uint32_t>(t.faces());
        (t.has_uvs() ? with_uvs : without_uvs) += 1;
        // The whole mesh, a part of it, which imports the samples its first faces share with
        // faces before it, and a part without faces, which has no vertex.
        for (const FaceRange part : {FaceRange{0, faces}, FaceRange{faces / 3, faces}, FaceRange{faces, faces}}) {
          const LatticeNumbering numbering(t.welding_mesh(), t.lattice_size(), part);
          imports += numbering.imports().size();
          int polls = 0;
          const Bounds found = position_bounds(t, numbering, [&] { return ++polls, false; });
          const std::string where = std::string(mesh) + " +" + std::to_string(dx) + " depth " +
                                    std::to_string(depth) + " from face " + std::to_string(part.first);
          EXPECT_TRUE(same_bits(found, promised_bounds(t, numbering))) << where;
          EXPECT_EQ(static_cast<std::uint64_t>(polls), vertex_pass_faces(numbering)) << where;
        }
      }
  EXPECT_GT(imports, 0u);  // the parts' imported faces were among those checked
  EXPECT_GT(with_uvs, 0u);
  EXPECT_GT(without_uvs, 0u);
}

TEST(PositionBounds, WithoutTextureCoordinatesAreTheWholeBoundsOfThePass) {
  // What Draco's quantization grid takes as it is: the UV lanes of vertices that all have
  // (0, 0), +0 to the bit, found from a few faces.
  const ControlMesh control = moved("data/spot.obj", 3.25);
  TessellationOptions options;
  options.depth = 2;
  options.uv = UvMode::kNone;
  const Tessellator t(control, options);
  ASSERT_FALSE(t.has_uvs());
  const LatticeNumbering numbering(t.welding_mesh(), t.lattice_size());
  std::uint64_t tessellated = 0;
  const Bounds found = position_bounds(t, numbering, nullptr, &tessellated);
  EXPECT_LT(tessellated, t.faces());
  EXPECT_TRUE(same_bits(found, whole_pass_bounds(t, numbering)));
  const std::array<float, 2> zero{0, 0};
  EXPECT_TRUE(same_bits(found.uv_min, zero));
  EXPECT_TRUE(same_bits(found.uv_max, zero));
}

TEST(PositionBounds, OnASphereTessellateOnlyTheFacesAtThePoles) {
  // A sphere of 2,400 quads, off the origin; each of its six poles is a vertex of 4 faces.
  // Every face's one-ring reaches past the pole's limit, since a convex surface's control points
  // stand off it, so boxes of control points take many faces about each pole; the box of a
  // face's own Bezier points takes those 4.
  const ControlMesh control = moved("tests/data/mesh/cube_sphere_20.obj", 5.0);
  for (const int depth : {1, 3}) {
    TessellationOptions options;
    options.depth = depth;
    const Tessellator t(control, options);
    const LatticeNumbering numbering(t.welding_mesh(), t.lattice_size());
    std::uint64_t tessellated = 0;
    const Bounds found = position_bounds(t, numbering, nullptr, &tessellated);
    EXPECT_TRUE(same_bits(found, whole_pass_bounds(t, numbering)));
    EXPECT_EQ(tessellated, 6u * 4u) << "at depth " << depth;
  }
}

TEST(PositionBounds, AZeroExtremeTakesTheWholePassForItsSign) {
  // open_grid lies in z = 0: which zero the pass keeps depends on the samples' order.
  const ControlMesh control = load_mesh("data/open_grid.obj");
  TessellationOptions options;
  options.depth = 2;
  const Tessellator t(control, options);
  const LatticeNumbering numbering(t.welding_mesh(), t.lattice_size());
  std::uint64_t tessellated = 0;
  const Bounds found = position_bounds(t, numbering, nullptr, &tessellated);
  EXPECT_EQ(tessellated, vertex_pass_faces(numbering));
  EXPECT_TRUE(same_bits(found, promised_bounds(t, numbering)));
}

}  // namespace
}  // namespace fdtess
