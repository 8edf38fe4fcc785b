// Texture coordinates from the tessellator, checked for what must hold in every mode whatever
// the reference says: the welding mesh's shared samples agree, the two sides of a UV seam
// carry the same position bits, and smooth UVs follow the positions where they are the same
// data. (Agreement with OpenSubdiv's values: test_uvs_vs_osd.cpp.)
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>

#include "mesh/uv_mesh.h"
#include "out/lattice_numbering.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

bool same_bits(const Vec3r& a, const Vec3r& b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec2r& a, const Vec2r& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A cube whose six faces are six UV islands, each the unit square: every edge is a seam and
// every corner a junction of three islands.
PolygonSoup cube_of_islands() {
  PolygonSoup s;
  s.source = "cube_of_islands";
  for (int v = 0; v < 8; ++v) s.positions.push_back({double(v & 1), double((v >> 1) & 1), double((v >> 2) & 1)});
  const std::uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  s.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& f : faces) {
    for (int k = 0; k < 4; ++k) {
      s.face_vertices.push_back(f[k]);
      s.corner_uv.push_back(static_cast<std::uint32_t>(k));
    }
    s.face_offsets.push_back(static_cast<std::uint32_t>(s.face_vertices.size()));
  }
  return s;
}

// A 3x3 grid of quads with UVs equal to the positions' xy. With `seam`, the bottom middle face
// takes another UV at its corner (1, 0): the edge from there to (1, 1) becomes a seam that ends
// inside the grid, a dart of the UV mesh.
PolygonSoup grid_with_dart_seam(bool seam) {
  PolygonSoup s;
  s.source = "grid";
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) s.positions.push_back({double(i), double(j), 0.1 * ((i * 7 + j * 3) % 5)});
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) s.uvs.push_back({double(i), double(j)});
  const std::size_t shifted = s.uvs.size();
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) s.uvs.push_back({double(i) + 2.0, double(j)});
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t c[4] = {std::uint32_t(4 * j + i), std::uint32_t(4 * j + i + 1), std::uint32_t(4 * j + i + 5),
                                  std::uint32_t(4 * j + i + 4)};
      for (std::uint32_t v : c) {
        s.face_vertices.push_back(v);
        const bool right = seam && i == 1 && j == 0 && v == 1;
        s.corner_uv.push_back(static_cast<std::uint32_t>(right ? shifted + v : v));
      }
      s.face_offsets.push_back(static_cast<std::uint32_t>(s.face_vertices.size()));
    }
  return s;
}

using Samples = std::map<std::tuple<std::uint32_t, int, int>, CollectedSample>;

Samples tessellate(const ControlMesh& control, UvMode mode, int depth, int threads = 1) {
  TessellationOptions o;
  o.depth = depth;
  o.uv = mode;
  o.threads = threads;
  Tessellator t(control, o);
  CollectingSink sink;
  t.run(sink);
  EXPECT_EQ(sink.order_errors, 0);
  return sink.all();
}

// The samples an output holds: those the welding mesh's numbering has each face write.
Samples written(const Tessellator& t, const Samples& all) {
  const LatticeNumbering numbering(t.welding_mesh(), t.lattice_size());
  Samples out;
  for (const auto& [key, sample] : all)
    if (numbering.owns(std::get<0>(key), std::get<1>(key), std::get<2>(key))) out.emplace(key, sample);
  return out;
}

class UvModes : public ::testing::TestWithParam<UvMode> {};

TEST_P(UvModes, TheSidesOfASeamAreWrittenOnceEachWithIdenticalPositionBits) {
  for (const PolygonSoup& soup : {cube_of_islands(), grid_with_dart_seam(true),
                                  read_obj_file(source_path("tests/data/osd/catmark_fvar_bound0.obj"))}) {
    const ControlMesh control = build_control_mesh(soup);
    for (int depth = 1; depth <= 4; ++depth) {
      TessellationOptions o;
      o.depth = depth;
      o.uv = GetParam();
      const Tessellator t(control, o);
      ASSERT_TRUE(t.has_uvs());
      const Samples out = written(t, tessellate(control, GetParam(), depth));
      // Group the written samples by the point of the surface they are (the quad mesh's
      // numbering): more than one written sample is a seam point, one per side (their UVs may
      // still coincide: islands can share a texture corner).
      const LatticeNumbering points(t.quad_mesh(), t.lattice_size());
      std::map<std::uint64_t, std::vector<const CollectedSample*>> by_point;
      for (const auto& [key, sample] : out) {
        ASSERT_TRUE(sample.has_uv);
        const auto [f, i, j] = key;
        by_point[LatticeNumbering::FaceIndices(points, f).index(i, j)].push_back(&sample);
      }
      std::size_t seam_points = 0;
      for (const auto& [index, sides] : by_point) {
        if (sides.size() == 1) continue;
        ++seam_points;
        for (const CollectedSample* side : sides) {
          EXPECT_TRUE(same_bits(side->position, sides[0]->position))
              << soup.source << " depth " << depth << " point " << index;
        }
      }
      EXPECT_GT(seam_points, 0u) << soup.source;
      EXPECT_EQ(out.size(), LatticeNumbering(t.welding_mesh(), t.lattice_size()).vertex_count());
    }
  }
}

TEST_P(UvModes, ParallelRunsGiveTheSameUvs) {
  const ControlMesh control = build_control_mesh(cube_of_islands());
  const Samples one = tessellate(control, GetParam(), 5, 1), two = tessellate(control, GetParam(), 5, 2);
  ASSERT_EQ(one.size(), two.size());
  for (const auto& [key, s] : one) {
    const CollectedSample& o = two.at(key);
    ASSERT_TRUE(same_bits(s.uv, o.uv) && same_bits(s.position, o.position));
  }
}

INSTANTIATE_TEST_SUITE_P(AllModes, UvModes, all_fvar_modes(), uv_mode_test_name);

TEST(UvTessellation, SmoothUvsThatAreThePositionsXyWithoutSeamsFollowThePositions) {
  const ControlMesh control = build_control_mesh(grid_with_dart_seam(false));
  for (int depth = 1; depth <= 5; ++depth) {
    for (const auto& [key, s] : tessellate(control, UvMode::kSmooth, depth)) {
      ASSERT_NEAR(s.uv.x, s.position.x, 1e-12) << "depth " << depth;
      ASSERT_NEAR(s.uv.y, s.position.y, 1e-12) << "depth " << depth;
    }
  }
}

// A sphere of 2,400 quads with its positions' xy as UVs, one per vertex: textured, no seam.
// Its faces are regular, irregular at the cube's corners, and of every plan between.
PolygonSoup seamless_textured_sphere() {
  PolygonSoup s = read_obj_file(source_path("tests/data/mesh/cube_sphere_20.obj"));
  for (const auto& p : s.positions) s.uvs.push_back({p[0], p[1]});
  s.corner_uv = s.face_vertices;
  return s;
}

TEST(UvTessellation, WithoutSeamsTextureCoordinatesChangeNoPositionOrNormal) {
  // The textured faces take the untextured ones' paths (the four-row kernel, point lattices,
  // the general emitter), so every sample's position and normal are the same to the bit.
  for (const PolygonSoup& soup : {seamless_textured_sphere(), grid_with_dart_seam(false)}) {
    const ControlMesh control = build_control_mesh(soup);
    for (const UvMode mode : {UvMode::kLinear, UvMode::kBoundaries, UvMode::kSmooth}) {
      for (int depth = 1; depth <= 3; ++depth) {
        const Samples plain = tessellate(control, UvMode::kNone, depth);
        const Samples textured = tessellate(control, mode, depth);
        ASSERT_EQ(plain.size(), textured.size());
        for (const auto& [key, s] : textured) {
          const CollectedSample& p = plain.at(key);
          ASSERT_TRUE(s.has_uv);
          ASSERT_TRUE(same_bits(s.position, p.position) && same_bits(s.normal, p.normal))
              << soup.source << " depth " << depth << " face " << std::get<0>(key);
        }
      }
    }
  }
}

TEST(UvTessellation, LinearUvsAreBilinearInEachFace) {
  const ControlMesh control = build_control_mesh(cube_of_islands());
  for (const auto& [key, s] : tessellate(control, UvMode::kLinear, 3)) {
    const auto [f, i, j] = key;
    const double u = i / 8.0, v = j / 8.0;
    ASSERT_NEAR(s.uv.x, u, 1e-15);
    ASSERT_NEAR(s.uv.y, v, 1e-15);
  }
}

TEST(UvTessellation, NoneOrAMeshWithoutUvsGivesNoUvs) {
  const ControlMesh textured = build_control_mesh(cube_of_islands());
  TessellationOptions o;
  o.uv = UvMode::kNone;
  EXPECT_FALSE(Tessellator(textured, o).has_uvs());
  PolygonSoup plain = cube_of_islands();
  plain.uvs.clear();
  plain.corner_uv.clear();
  EXPECT_FALSE(Tessellator(build_control_mesh(plain), TessellationOptions{}).has_uvs());
  for (const auto& [key, s] : tessellate(textured, UvMode::kNone, 2)) ASSERT_FALSE(s.has_uv);
}

TEST(UvMesh, CountsSeamEdgesAndCutsTheMeshThere) {
  const ControlMesh cube = build_control_mesh(cube_of_islands());
  const UvMesh uv = build_uv_mesh(cube, UvMode::kBoundaries, BoundaryMode::kEdgeAndCorner, true);
  EXPECT_EQ(uv.seam_edges, 12u);
  EXPECT_EQ(uv.control.soup.positions.size(), 24u);  // 8 corners x 3 islands
  const UvMesh dart = build_uv_mesh(build_control_mesh(grid_with_dart_seam(true)), UvMode::kSmooth,
                                    BoundaryMode::kEdgeAndCorner, true);
  EXPECT_EQ(dart.seam_edges, 1u);
  EXPECT_EQ(dart.control.soup.positions.size(), 17u);
  const UvMesh none = build_uv_mesh(build_control_mesh(grid_with_dart_seam(false)), UvMode::kSmooth,
                                    BoundaryMode::kEdgeAndCorner, true);
  EXPECT_EQ(none.seam_edges, 0u);
  EXPECT_EQ(none.control.soup.positions.size(), 16u);
}

}  // namespace
}  // namespace fdtess::testing
