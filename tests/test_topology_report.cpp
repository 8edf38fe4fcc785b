// report_topology: counts, boundaries, genus, extraordinary vertices under both boundary rules,
// regular patches, and the output counts of the welded lattice, checked against a brute-force
// welding of every lattice sample and against published numbers.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "io/obj_reader.h"
#include "mesh/control_mesh.h"
#include "mesh/topology_report.h"
#include "util/error.h"

namespace fdtess {
namespace {

PolygonSoup read_bundled(const std::string& relative) {
  return read_obj_file(std::string(FDTESS_SOURCE_DIR) + "/" + relative);
}

TopologyReport report_of(const std::string& relative, TopologyOptions options = {}) {
  return report_topology(build_control_mesh(read_bundled(relative)), options);
}

TopologyOptions at_depth(int depth, std::optional<BoundaryMode> boundary = std::nullopt) {
  TopologyOptions o;
  o.depth = depth;
  o.boundary = boundary;
  return o;
}

// Appends b's faces and positions to a (renumbered), as one soup with several components.
PolygonSoup combined(PolygonSoup a, const PolygonSoup& b) {
  const auto base = static_cast<std::uint32_t>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (std::size_t f = 0; f < b.faces(); ++f) {
    for (std::uint32_t c = b.face_offsets[f]; c < b.face_offsets[f + 1]; ++c)
      a.face_vertices.push_back(base + b.face_vertices[c]);
    a.face_offsets.push_back(static_cast<std::uint32_t>(a.face_vertices.size()));
    a.face_origin.add_copy(b.face_origin, f);
  }
  a.uvs.clear();
  a.corner_uv.clear();
  return a;
}

// ---- brute-force welding: every lattice sample, identified by where it lies ----

using Quad = std::array<std::uint32_t, 4>;

// The quads that get tessellated: the faces of a quad mesh, or after one Catmull-Clark step
// (corner, edge point, face point, edge point) for every corner of every face.
std::vector<Quad> tessellated_quads(const PolygonSoup& soup, bool refine) {
  std::vector<Quad> quads;
  const auto nv = static_cast<std::uint32_t>(soup.positions.size());
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> edge_point;
  auto edge_id = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::minmax(a, b);
    auto it = edge_point.find(key);
    if (it == edge_point.end())
      it = edge_point.emplace(key, nv + static_cast<std::uint32_t>(edge_point.size())).first;
    return it->second;
  };
  const std::uint32_t face_point_base = 1u << 30;
  for (std::size_t f = 0; f < soup.faces(); ++f) {
    std::vector<std::uint32_t> c(soup.face_vertices.begin() + soup.face_offsets[f],
                                 soup.face_vertices.begin() + soup.face_offsets[f + 1]);
    if (!refine) {
      quads.push_back({c[0], c[1], c[2], c[3]});
      continue;
    }
    const std::size_t n = c.size();
    for (std::size_t k = 0; k < n; ++k)
      quads.push_back({c[k], edge_id(c[k], c[(k + 1) % n]),
                       face_point_base + static_cast<std::uint32_t>(f),
                       edge_id(c[(k + n - 1) % n], c[k])});
  }
  return quads;
}

std::size_t welded_samples(const std::vector<Quad>& quads, int n) {
  // (kind, a, b, t): a corner (0, v), a point inside an edge (1, min, max, t from min), a point
  // inside a quad (2, quad, i, j).
  std::set<std::tuple<int, std::uint64_t, std::uint64_t, int>> samples;
  for (std::size_t q = 0; q < quads.size(); ++q) {
    const Quad& c = quads[q];
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const bool ei = i == 0 || i == n, ej = j == 0 || j == n;
        if (ei && ej) {
          const int k = j == 0 ? (i == 0 ? 0 : 1) : (i == n ? 2 : 3);
          samples.insert({0, c[k], 0, 0});
        } else if (ei || ej) {
          // Edge from corner a to corner b, t steps from a.
          auto [a, b, t] = j == 0   ? std::tuple{c[0], c[1], i}
                           : i == n ? std::tuple{c[1], c[2], j}
                           : j == n ? std::tuple{c[3], c[2], i}
                                    : std::tuple{c[0], c[3], j};
          if (a > b) {
            std::swap(a, b);
            t = n - t;
          }
          samples.insert({1, a, b, t});
        } else {
          samples.insert({2, q, std::uint64_t(i) << 32 | std::uint32_t(j), 0});
        }
      }
  }
  return samples.size();
}

// ---- the specification ----

TEST(TopologyReport, CubeHas8Vertices12Edges6FacesAndGenus0) {
  const TopologyReport r = report_of("data/cube.obj");
  EXPECT_TRUE(r.manifold);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.edges, 12u);
  EXPECT_EQ(r.faces, 6u);
  EXPECT_EQ(r.face_sizes, (std::map<std::size_t, std::size_t>{{4, 6}}));
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, 0);
}

TEST(TopologyReport, CubeHas8ExtraordinaryVerticesOfValence3) {
  const TopologyReport r = report_of("data/cube.obj", at_depth(1));
  EXPECT_EQ(r.valence_histogram, (std::map<std::size_t, std::size_t>{{3, 8}}));
  EXPECT_EQ(r.extraordinary_vertices, 8u);
  EXPECT_EQ(r.interior_extraordinary_vertices, 8u);
  EXPECT_EQ(r.output->patches_regular, 0u);
  EXPECT_EQ(r.output->patches_irregular, 6u);
}

TEST(TopologyReport, Torus4x4HasNoExtraordinaryVerticesGenus1And16RegularPatches) {
  const TopologyReport r = report_of("data/torus_4x4.obj", at_depth(3));
  EXPECT_EQ(r.vertices, 16u);
  EXPECT_EQ(r.edges, 32u);
  EXPECT_EQ(r.faces, 16u);
  EXPECT_EQ(r.valence_histogram, (std::map<std::size_t, std::size_t>{{4, 16}}));
  EXPECT_EQ(r.extraordinary_vertices, 0u);
  EXPECT_EQ(r.genus, 1);
  EXPECT_EQ(r.output->patches_regular, 16u);
  EXPECT_EQ(r.output->patches_irregular, 0u);
}

TEST(TopologyReport, OpenGridHasOneBoundaryLoopAndNoGenus) {
  const TopologyReport r = report_of("data/open_grid.obj");
  EXPECT_EQ(r.vertices, 16u);
  EXPECT_EQ(r.edges, 24u);
  EXPECT_EQ(r.faces, 9u);
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_EQ(r.euler_characteristic, 1);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_EQ(r.valence_histogram, (std::map<std::size_t, std::size_t>{{2, 4}, {3, 8}, {4, 4}}));
}

TEST(TopologyReport, BoundaryCornersOfValence2AreRegularOnlyUnderEdgeAndCorner) {
  const TopologyReport corner =
      report_of("data/open_grid.obj", at_depth(1, BoundaryMode::kEdgeAndCorner));
  EXPECT_EQ(corner.boundary, BoundaryMode::kEdgeAndCorner);
  EXPECT_EQ(corner.extraordinary_vertices, 0u);
  EXPECT_EQ(corner.output->patches_regular, 9u);

  const TopologyReport edge =
      report_of("data/open_grid.obj", at_depth(1, BoundaryMode::kEdgeOnly));
  EXPECT_EQ(edge.boundary, BoundaryMode::kEdgeOnly);
  EXPECT_EQ(edge.extraordinary_vertices, 4u);  // the four corners
  EXPECT_EQ(edge.interior_extraordinary_vertices, 0u);
  EXPECT_EQ(edge.output->patches_regular, 5u);  // all but the four corner faces
  EXPECT_EQ(edge.output->patches_irregular, 4u);
}

TEST(TopologyReport, BoundaryRuleDefaultsToTheSoupsTagThenEdgeAndCorner) {
  EXPECT_EQ(report_of("data/open_grid.obj").boundary, BoundaryMode::kEdgeAndCorner);
  PolygonSoup soup = read_bundled("data/open_grid.obj");
  soup.boundary_tag = BoundaryMode::kEdgeOnly;
  const ControlMesh cm = build_control_mesh(soup);
  EXPECT_EQ(report_topology(cm).boundary, BoundaryMode::kEdgeOnly);
  EXPECT_EQ(report_topology(cm).extraordinary_vertices, 4u);
  TopologyOptions forced;
  forced.boundary = BoundaryMode::kEdgeAndCorner;
  EXPECT_EQ(report_topology(cm, forced).extraordinary_vertices, 0u);
}

TEST(TopologyReport, Depth2OfTheCubeGives98VerticesAnd192Triangles) {
  // V + E(N-1) + F(N-1)^2 = 8 + 12*3 + 6*9; 2 F N^2 = 2*6*16.
  const TopologyReport r = report_of("data/cube.obj", at_depth(2));
  EXPECT_FALSE(r.output->refined_first);
  EXPECT_EQ(r.output->quads_per_side, 4u);
  EXPECT_EQ(r.output->vertices, 98u);
  EXPECT_EQ(r.output->triangles, 192u);
}

TEST(TopologyReport, OutputVerticesOfQuadMeshesAreTheWeldedLatticeSamples) {
  for (const char* file : {"data/cube.obj", "data/torus_4x4.obj", "data/open_grid.obj"}) {
    const PolygonSoup soup = read_bundled(file);
    const ControlMesh cm = build_control_mesh(soup);
    for (int d = 0; d <= 3; ++d) {
      const OutputCounts o = *report_topology(cm, at_depth(d)).output;
      const int n = 1 << d;
      EXPECT_EQ(o.vertices, welded_samples(tessellated_quads(cm.soup, false), n))
          << file << " d=" << d;
      EXPECT_EQ(o.triangles, 2u * cm.soup.faces() * n * n) << file << " d=" << d;
    }
  }
}

TEST(TopologyReport, AMeshWithNonQuadFacesIsRefinedOnceFirst) {
  // tri_ngon: V 11, E 20, F 11, 40 corners. After one step: V1 = V + E + F = 42,
  // E1 = 2E + corners = 80, F1 = corners = 40 quads.
  const ControlMesh cm = build_control_mesh(read_bundled("data/tri_ngon.obj"));
  const OutputCounts d1 = *report_topology(cm, at_depth(1)).output;
  EXPECT_TRUE(d1.refined_first);
  EXPECT_EQ(d1.quads_per_side, 1u);
  EXPECT_EQ(d1.vertices, 42u);
  EXPECT_EQ(d1.triangles, 80u);
  for (int d = 1; d <= 3; ++d) {
    const OutputCounts o = *report_topology(cm, at_depth(d)).output;
    const int n = 1 << (d - 1);
    EXPECT_EQ(o.vertices, welded_samples(tessellated_quads(cm.soup, true), n)) << "d=" << d;
    EXPECT_EQ(o.triangles, 2u * 40u * n * n) << "d=" << d;
  }
  // Regular after the step: the quads at the corners of a quad face whose corner is regular.
  // The 5 top-ring vertices (valence 4) are corners of 2 side quads each.
  EXPECT_EQ(d1.patches_regular, 10u);
  EXPECT_EQ(d1.patches_irregular, 30u);
}

TEST(TopologyReport, Depth0OfAMeshWithNonQuadFacesIsAUsageError) {
  const ControlMesh cm = build_control_mesh(read_bundled("data/tri_ngon.obj"));
  EXPECT_THROW(report_topology(cm, at_depth(0)), UsageError);
  EXPECT_NO_THROW(report_topology(cm));  // without a depth there is nothing to count
}

TEST(TopologyReport, DepthsWhoseCountsOverflowAreUsageErrors) {
  const ControlMesh cm = build_control_mesh(read_bundled("data/cube.obj"));
  EXPECT_THROW(report_topology(cm, at_depth(40)), UsageError);
  EXPECT_THROW(report_topology(cm, at_depth(-1)), UsageError);
}

TEST(TopologyReport, SpotAtDepth2HasTheVertexCountOfItsPublishedRefinement) {
  // spot_quadrangulated.obj, published with Spot, is two Catmull-Clark steps of the control
  // mesh: 2930 vertices, 2928 quads.
  const TopologyReport r = report_of("data/spot.obj", at_depth(2));
  EXPECT_EQ(r.vertices, 188u);
  EXPECT_EQ(r.faces, 180u);
  EXPECT_EQ(r.face_sizes, (std::map<std::size_t, std::size_t>{{3, 4}, {4, 160}, {5, 16}}));
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.output->vertices, 2930u);
  EXPECT_EQ(r.output->triangles, 2u * 2928u);
}

TEST(TopologyReport, GenusAddsUpOverClosedComponents) {
  const PolygonSoup soup =
      combined(read_bundled("data/cube.obj"), read_bundled("data/torus_4x4.obj"));
  const TopologyReport r = report_topology(build_control_mesh(soup));
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, 1);
}

TEST(TopologyReport, GenusIsUnsetWhenAnyComponentHasABoundary) {
  const PolygonSoup soup =
      combined(read_bundled("data/cube.obj"), read_bundled("data/open_grid.obj"));
  const TopologyReport r = report_topology(build_control_mesh(soup));
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_FALSE(r.genus.has_value());
}

TEST(TopologyReport, UnreferencedVerticesAreLeftOutOfEveryCount) {
  PolygonSoup soup = read_bundled("data/cube.obj");
  soup.positions.push_back({9, 9, 9});
  const TopologyReport r = report_topology(build_control_mesh(soup), at_depth(1));
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(r.valence_histogram, (std::map<std::size_t, std::size_t>{{3, 8}}));
  EXPECT_EQ(r.extraordinary_vertices, 8u);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.output->vertices, 8u + 12u + 6u);
}

TEST(TopologyReport, ListsTheRepairsMade) {
  PolygonSoup soup = read_bundled("data/cube.obj");
  std::reverse(soup.face_vertices.begin() + 4, soup.face_vertices.begin() + 8);  // face 1
  const TopologyReport r = report_topology(build_control_mesh(soup));
  EXPECT_EQ(r.misoriented_faces, 1u);
  ASSERT_EQ(r.repairs.size(), 1u);
  EXPECT_NE(r.repairs[0].find("reversed"), std::string::npos);
  EXPECT_TRUE(r.problems.empty());
}

TEST(TopologyReport, ANonManifoldSoupKeepsTheCountsItsAnalysisGives) {
  const PolygonSoup soup =
      read_bundled("tests/data/mesh/catmark_val2_nonman.obj");  // 2 edges, 3 vertices
  const TopologyReport r = report_soup_topology(soup, analyse_soup_topology(soup), at_depth(2));
  EXPECT_FALSE(r.manifold);
  EXPECT_EQ(r.vertices, 27u);
  EXPECT_EQ(r.faces, 15u);
  EXPECT_EQ(r.euler_characteristic, 7);
  EXPECT_EQ(r.non_manifold_edges, 2u);
  EXPECT_EQ(r.non_manifold_vertices, 3u);
  EXPECT_EQ(r.problems.size(), 5u);
  EXPECT_FALSE(r.boundary_loops.has_value());
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_FALSE(r.extraordinary_vertices.has_value());
  EXPECT_FALSE(r.output.has_value());
}

}  // namespace
}  // namespace fdtess
