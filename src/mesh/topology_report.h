#pragma once
// Topology facts of a control mesh, found by walking its halfedges: counts, boundaries,
// components, genus, valences, extraordinary vertices, and what a tessellation at a given depth
// would produce. `fdtess info` prints them; the counting rules are those of the welded lattice
// numbering in DESIGN.md.
//
// Regular vertices (Catmull-Clark, as OpenSubdiv's Far classifies them by topology alone):
// interior valence 4, boundary valence 3, and under edge-and-corner boundary interpolation also a
// boundary corner of valence 2. Crease, corner and hole tags are not taken into account.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/polygon_soup.h"
#include "mesh/control_mesh.h"

namespace fdtess {

struct TopologyOptions {
  // The boundary rule for classifying boundary vertices. Unset: the soup's boundary tag, and
  // edge-and-corner when the soup has none.
  std::optional<BoundaryMode> boundary;
  // Also count patches and the output of a tessellation at this depth. A mesh with non-quad
  // faces spends the first level on one Catmull-Clark step, so it needs depth >= 1.
  std::optional<int> depth;
};

// What tessellating at `depth` produces. A mesh of quads gives each face 2^depth x 2^depth quads;
// any other mesh is refined once first (each n-gon becomes n quads), then each quad gives
// 2^(depth-1) x 2^(depth-1). The output is welded: V + E(N-1) + F(N-1)^2 vertices over the quad
// mesh (N quads per side), 2 F N^2 triangles.
struct OutputCounts {
  int depth = 0;
  bool refined_first = false;     // one Catmull-Clark step before tessellating
  std::uint64_t quads_per_side = 0;  // N
  std::uint64_t patches_regular = 0;    // quads (after the step) with four regular corners
  std::uint64_t patches_irregular = 0;
  std::uint64_t vertices = 0;
  std::uint64_t triangles = 0;
};

struct TopologyReport {
  // False when the soup is not a manifold surface: then only the soup's analysis is reported and
  // the fields that need a mesh (boundary loops, genus, extraordinary vertices, output) are unset.
  bool manifold = true;

  std::size_t vertices = 0;  // referenced by a face
  std::size_t unreferenced_vertices = 0;
  std::size_t edges = 0;
  std::size_t faces = 0;
  std::map<std::size_t, std::size_t> face_sizes;         // corners -> faces
  std::map<std::size_t, std::size_t> valence_histogram;  // incident edges -> vertices
  std::size_t components = 0;                            // faces connected through edges
  std::optional<std::size_t> boundary_loops;
  long long euler_characteristic = 0;  // V - E + F
  // Sum over the components of 1 - chi/2; unset when any component has a boundary.
  std::optional<long long> genus;

  BoundaryMode boundary = BoundaryMode::kEdgeAndCorner;  // the rule used below
  std::optional<std::size_t> extraordinary_vertices;           // interior and boundary
  std::optional<std::size_t> interior_extraordinary_vertices;

  // Non-manifold findings: one line per problem (at most kMaxProblemsListed), exact counts.
  std::vector<std::string> problems;
  std::size_t degenerate_faces = 0;
  std::size_t non_manifold_edges = 0;
  std::size_t non_manifold_vertices = 0;
  std::size_t non_orientable_components = 0;
  // Repairs: the lines of ControlMesh::repairs; the counts also when the mesh was not built.
  std::vector<std::string> repairs;
  std::size_t duplicate_faces = 0;
  std::size_t misoriented_faces = 0;

  std::optional<OutputCounts> output;  // with TopologyOptions::depth
};

// Problems listed by name in a report; the counts stay exact beyond it.
inline constexpr std::size_t kMaxProblemsListed = 50;

// Whether a vertex of this valence is regular for Catmull-Clark patches (see the file comment).
bool is_regular_vertex(std::size_t valence, bool on_boundary, BoundaryMode boundary);

// The report of a built control mesh. Throws UsageError for depth 0 on a mesh with non-quad
// faces, a negative depth, or a depth whose counts do not fit in 64 bits.
TopologyReport report_topology(const ControlMesh& mesh, const TopologyOptions& options = {});

// The report of a soup that could not be built (see TopologyReport::manifold), from its
// analysis. The depth is ignored: such a soup cannot be tessellated.
TopologyReport report_soup_topology(const PolygonSoup& soup, const SoupTopology& topology,
                                    const TopologyOptions& options = {});

// "edge-only" / "edge-and-corner".
std::string boundary_mode_name(BoundaryMode mode);

}  // namespace fdtess
