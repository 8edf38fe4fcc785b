#pragma once
// The control mesh: a CGAL Surface_mesh built from a polygon soup, read-only afterwards.
// It is the only O(input) structure of a run (DESIGN.md, memory budget).
//
// analyse_soup_topology() checks the soup itself (edge-face incidence and vertex links, by index
// only) and never throws for a topology problem, so that `fdtess info` can describe a mesh it
// cannot build. build_control_mesh() first builds the mesh straight from the soup, which
// succeeds exactly when the analysis would find nothing to report or repair; only a soup the
// builder refuses is analysed, and then build_control_mesh() throws for the first problem or
// makes the repairs that keep the surface and builds the repaired soup.
//
// Repairs, and why only these:
// - Faces that repeat an earlier face's corner cycle exactly (same vertices, same orientation,
//   any starting corner) are removed: the surface is the same without them.
// - Faces whose orientation disagrees with their neighbours' are reversed (corners and UVs);
//   in each connected component the orientation of the majority of faces is kept.
// - Vertices are never merged by position. Distinct vertices that share a position are distinct
//   control points (a crack, a seam, a surface touching itself) and merging them would change
//   the topology; welding split glTF vertices is the reader's decision, made before this stage.
// - Faces with a repeated corner are rejected, not repaired: dropping the corner changes the
//   face's size and so its subdivision surface, and dropping the face opens a hole.
// - Non-manifold edges and vertices are rejected: CGAL's orientation would duplicate vertices
//   there, which silently cuts the surface apart.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "io/polygon_soup.h"

namespace fdtess {

using Kernel = CGAL::Simple_cartesian<double>;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;
using HalfedgeIndex = SurfaceMesh::Halfedge_index;

struct ControlMeshOptions {
  // Let CGAL repair the soup where that does not change the surface (duplicate faces,
  // inconsistent orientation). Each repair is listed in ControlMesh::repairs. When false, a soup
  // that would need a repair is rejected.
  bool repair = true;
};

struct ControlMesh {
  // The soup as it was built into `mesh`, after any repair: vertex i of the mesh is
  // soup.positions[i] and face f of the mesh is soup face f, so tests can hand this very soup
  // to a reference implementation. Unreferenced positions stay (indices are stable); they are
  // isolated vertices of `mesh`.
  PolygonSoup soup;
  SurfaceMesh mesh;
  std::vector<std::string> repairs;  // one human-readable line per repair made

  std::vector<std::uint32_t> removed_faces;   // input face indices removed as duplicates
  std::vector<std::uint32_t> reversed_faces;  // indices into `soup` of faces reversed
};

// An edge used by more than two faces.
struct NonManifoldEdge {
  std::uint32_t v0 = 0, v1 = 0;      // v0 < v1
  std::vector<std::uint32_t> faces;  // every face that uses the edge, in face order
};

// A vertex whose faces form more than one fan (faces joined through the edges at the vertex).
struct NonManifoldVertex {
  std::uint32_t vertex = 0;
  std::vector<std::uint32_t> fan_faces;  // the first face of each fan, one per fan
};

// What the soup's indices say about its surface. Faces listed in duplicate_faces are left out of
// everything else, as the repair would remove them. Face and vertex numbers are soup indices.
struct SoupTopology {
  std::size_t vertices = 0;               // referenced by at least one face
  std::size_t unreferenced_vertices = 0;  // positions no face uses
  std::size_t faces = 0;                  // all faces except duplicates
  std::size_t edges = 0;                  // distinct undirected edges (a != b)
  std::size_t boundary_edges = 0;         // edges used by exactly one face
  std::size_t components = 0;             // faces connected through shared edges
  std::map<std::size_t, std::size_t> face_sizes;         // corners -> faces
  std::map<std::size_t, std::size_t> valence_histogram;  // distinct edges at a vertex -> vertices

  std::vector<std::uint32_t> degenerate_faces;  // fewer than 3 corners, or a corner repeated
  std::vector<std::uint32_t> duplicate_faces;   // repeat an earlier face's corner cycle exactly
  std::vector<NonManifoldEdge> non_manifold_edges;
  std::vector<NonManifoldVertex> non_manifold_vertices;
  // Faces to reverse so that every manifold edge is used once in each direction (per component,
  // the smaller set). Meaningful only when orientable.
  std::size_t misoriented_faces = 0;
  std::vector<std::uint32_t> non_orientable_faces;  // one face of each non-orientable component

  // True when build_control_mesh can build the soup (with repairs where they are allowed).
  bool manifold() const {
    return degenerate_faces.empty() && non_manifold_edges.empty() &&
           non_manifold_vertices.empty() && non_orientable_faces.empty();
  }
};

// Analyses the soup by index alone. Throws InputError only for an index past the positions;
// every topology problem is recorded, never thrown.
SoupTopology analyse_soup_topology(const PolygonSoup& soup);

// One line per problem that stops build_control_mesh (degenerate faces, non-manifold edges and
// vertices, non-orientable components), in that order, at most `max_lines`, each naming the
// face, edge or vertex and where the faces came from: "vertex 12: non-manifold (2 separate fans
// of faces: line 20, line 31)".
std::vector<std::string> describe_soup_problems(const PolygonSoup& soup,
                                                const SoupTopology& topology,
                                                std::size_t max_lines);

// Builds the control mesh. Throws InputError naming the file and the face or vertex when the
// soup is not a 2-manifold surface that CGAL can build without changing it.
ControlMesh build_control_mesh(PolygonSoup soup, const ControlMeshOptions& options = {});

}  // namespace fdtess
