// split_by_material: each part holds just its faces' vertices and UVs, renumbered in order of
// first use, and the tags that belong to it. A small exact golden, readable here.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/soup_split.h"

namespace {

using fdtess::BoundaryMode;
using fdtess::kNoMaterial;
using fdtess::PolygonSoup;
using fdtess::split_by_material;

// Nine vertices, vertex i at (i, 0, 0) and with UV (i, 10 i), so that a part's positions and
// UVs name the old indices they came from. Faces: f0 {0 1 2 3} A, f1 {1 4 5 2} B,
// f2 {3 2 6} no material, f3 {4 7 8 5} A.
PolygonSoup four_faces() {
  PolygonSoup soup;
  soup.source = "test.obj";
  for (int i = 0; i < 9; ++i) {
    soup.positions.push_back({double(i), 0, 0});
    soup.uvs.push_back({double(i), 10.0 * i});
  }
  const std::vector<std::vector<std::uint32_t>> faces = {{0, 1, 2, 3}, {1, 4, 5, 2}, {3, 2, 6}, {4, 7, 8, 5}};
  for (const auto& f : faces) {
    soup.face_vertices.insert(soup.face_vertices.end(), f.begin(), f.end());
    soup.corner_uv.insert(soup.corner_uv.end(), f.begin(), f.end());
    soup.face_offsets.push_back(static_cast<std::uint32_t>(soup.face_vertices.size()));
    soup.face_origin.add_line(10 + soup.face_origin.size());
  }
  soup.materials = {{"B", {}, {}, {}}, {"A", {}, {}, {}}};
  soup.face_material = {1, 0, kNoMaterial, 1};
  soup.creases = {{1, 2, 2.0f},   // an edge of f0 and f1
                  {3, 4, 5.0f},   // not an edge of any face
                  {2, 6, 1.0f}};  // an edge of f2
  soup.corners = {{5, 3.0f}};
  soup.holes = {3, 2};
  soup.boundary_tag = BoundaryMode::kEdgeOnly;
  soup.crease_method = "chaikin";
  soup.warnings = {"a warning of the whole soup"};
  return soup;
}

// The old vertex index each of the part's positions came from.
std::vector<int> origins(const PolygonSoup& part) {
  std::vector<int> old;
  for (const auto& p : part.positions) old.push_back(static_cast<int>(p[0]));
  return old;
}
std::vector<int> uv_origins(const PolygonSoup& part) {
  std::vector<int> old;
  for (const auto& uv : part.uvs) old.push_back(static_cast<int>(uv[0]));
  return old;
}

TEST(SoupSplit, PartsInOrderOfFirstFaceWithRenumberedVerticesAndUvs) {
  const std::vector<PolygonSoup> parts = split_by_material(four_faces());
  ASSERT_EQ(parts.size(), 3u);
  const PolygonSoup& a = parts[0];
  EXPECT_EQ(a.face_material, (std::vector<std::uint32_t>{1, 1}));
  EXPECT_EQ(origins(a), (std::vector<int>{0, 1, 2, 3, 4, 7, 8, 5}));
  EXPECT_EQ(a.face_vertices, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(a.face_offsets, (std::vector<std::uint32_t>{0, 4, 8}));
  EXPECT_EQ(uv_origins(a), origins(a));
  EXPECT_EQ(a.corner_uv, a.face_vertices);
  EXPECT_EQ(a.face_origin.texts(), (std::vector<std::string>{"line 10", "line 13"}));

  const PolygonSoup& b = parts[1];
  EXPECT_EQ(b.face_material, (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(origins(b), (std::vector<int>{1, 4, 5, 2}));
  EXPECT_EQ(b.face_vertices, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(b.face_origin.texts(), (std::vector<std::string>{"line 11"}));

  const PolygonSoup& none = parts[2];
  EXPECT_EQ(none.face_material, (std::vector<std::uint32_t>{kNoMaterial}));
  EXPECT_EQ(origins(none), (std::vector<int>{3, 2, 6}));
  EXPECT_EQ(none.face_vertices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(uv_origins(none), (std::vector<int>{3, 2, 6}));
}

TEST(SoupSplit, TagsAreRemappedAndKeptOnlyWhereTheyBelong) {
  const std::vector<PolygonSoup> parts = split_by_material(four_faces());
  ASSERT_EQ(parts.size(), 3u);
  const PolygonSoup &a = parts[0], &b = parts[1], &none = parts[2];
  // Crease 1-2 is an edge of A and of B; 3-4 joins two vertices of A but is no edge: dropped.
  ASSERT_EQ(a.creases.size(), 1u);
  EXPECT_EQ(a.creases[0].v0, 1u);
  EXPECT_EQ(a.creases[0].v1, 2u);
  EXPECT_EQ(a.creases[0].sharpness, 2.0f);
  ASSERT_EQ(b.creases.size(), 1u);
  EXPECT_EQ(b.creases[0].v0, 0u);
  EXPECT_EQ(b.creases[0].v1, 3u);
  ASSERT_EQ(none.creases.size(), 1u);
  EXPECT_EQ(none.creases[0].v0, 1u);
  EXPECT_EQ(none.creases[0].v1, 2u);
  EXPECT_EQ(none.creases[0].sharpness, 1.0f);
  // Vertex 5 is in A (new 7) and B (new 2), not in the third part.
  ASSERT_EQ(a.corners.size(), 1u);
  EXPECT_EQ(a.corners[0].vertex, 7u);
  EXPECT_EQ(a.corners[0].sharpness, 3.0f);
  ASSERT_EQ(b.corners.size(), 1u);
  EXPECT_EQ(b.corners[0].vertex, 2u);
  EXPECT_TRUE(none.corners.empty());
  // Hole f3 is A's second face, hole f2 the third part's first.
  EXPECT_EQ(a.holes, (std::vector<std::uint32_t>{1}));
  EXPECT_TRUE(b.holes.empty());
  EXPECT_EQ(none.holes, (std::vector<std::uint32_t>{0}));
  for (const PolygonSoup& part : parts) {
    EXPECT_EQ(part.source, "test.obj");
    EXPECT_EQ(part.boundary_tag, BoundaryMode::kEdgeOnly);
    EXPECT_EQ(part.crease_method, "chaikin");
    EXPECT_EQ(part.materials.size(), 2u);
    EXPECT_TRUE(part.warnings.empty());
  }
}

TEST(SoupSplit, WithoutUvsThePartsHaveNone) {
  PolygonSoup soup = four_faces();
  soup.uvs.clear();
  soup.corner_uv.clear();
  for (const PolygonSoup& part : split_by_material(soup)) {
    EXPECT_TRUE(part.uvs.empty());
    EXPECT_TRUE(part.corner_uv.empty());
  }
}

TEST(SoupSplit, SoupWithoutFaceMaterialIsItsOwnSinglePart) {
  PolygonSoup soup = four_faces();
  soup.face_material.clear();
  const std::vector<PolygonSoup> parts = split_by_material(soup);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].face_vertices, soup.face_vertices);
  EXPECT_EQ(parts[0].positions, soup.positions);
  EXPECT_EQ(parts[0].creases.size(), 3u);
  EXPECT_EQ(parts[0].holes, soup.holes);
  EXPECT_EQ(parts[0].warnings, soup.warnings);
  EXPECT_TRUE(parts[0].face_material.empty());
}

}  // namespace
