#pragma once
// A small quad mesh around one face: the faces incident to the face's four corners. The
// recursive splitter refines it locally (split.h), the regular-patch gatherer reads the 16
// B-spline control points from it (regular_patch.h), and the limit masks read the rings of its
// corners (limit_masks.h). Its size is O(valence), whatever the depth.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "io/polygon_soup.h"
#include "subd/crease.h"
#include "util/vec3.h"

namespace fdtess {

// Catmull-Clark valence limit. The masks work for any valence; the limit keeps a hostile mesh
// (one vertex shared by a million faces) from making the per-face working set unbounded.
inline constexpr int kMaxValence = 1024;

struct LocalMesh {
  std::vector<Vec3r> points;
  std::vector<std::array<int, 4>> quads;  // counter-clockwise seen from outside
  // boundary[q][k]: edge k of quad q (corner k -> corner k+1) lies on the surface boundary.
  // An edge with no quad across it that is NOT marked is merely cut off from this local mesh.
  std::vector<std::array<bool, 4>> boundary;
  // across[q][k] = 4*q' + k' when edge k' of quad q' is the same edge; -1 when there is none.
  std::vector<std::array<int, 4>> across;
  // Creases (crease.h): sharpness[q][k] of edge k of quad q, infinite on the surface boundary;
  // point_crease per point.
  std::vector<std::array<float, 4>> sharpness;
  std::vector<PointCrease> point_crease;

  void clear();
  // Reserves room for `quads` quads and `points` points (and the adjacency work of link()).
  void reserve(std::size_t quad_count, std::size_t point_count);
  int add_point(const Vec3r& p, const PointCrease& crease = {});
  // Boundary edges get infinite sharpness whatever `edge_sharpness` says.
  void add_quad(const std::array<int, 4>& corners, const std::array<bool, 4>& on_boundary,
                const std::array<float, 4>& edge_sharpness = {0, 0, 0, 0});
  // Fills `across` from the quads; call after the last add_quad.
  void link();

 private:
  // link()'s work, reused: no allocation per face. The directed edges grouped by their start
  // point: edges of point p are link_edges_[link_offsets_[p], link_offsets_[p + 1]).
  std::vector<int> link_offsets_, link_edges_;
};

// The counter-clockwise ring of faces and neighbours around one vertex of a LocalMesh.
// Interior: faces() == edges.size(); face i lies between edges[i] and edges[i+1 mod n].
// Boundary: edges.size() == faces() + 1, edges[0] the leading and edges.back() the trailing
// boundary neighbour, face i between edges[i] and edges[i+1].
struct VertexRing {
  int vertex = -1;
  bool boundary = false;
  std::vector<int> edges;      // neighbour vertices along the incident edges
  std::vector<int> diagonals;  // the corner of each incident quad opposite the vertex
  std::vector<int> faces;      // quad index of each incident face
  std::vector<int> corner;     // the vertex's corner index within each incident face
  std::vector<float> sharpness;  // of the edge to each of `edges`
  PointCrease crease;            // the vertex's
  void reserve(std::size_t faces);
  int face_count() const { return static_cast<int>(faces.size()); }
  int slot_of_face(int quad) const;  // position of `quad` in `faces`, or -1
};

// Collects the ring of corner `corner` of quad `quad`. Returns false when the ring is not
// complete in this local mesh (it runs into a cut-off edge) or exceeds kMaxValence.
bool collect_ring(const LocalMesh& mesh, int quad, int corner, VertexRing& ring);

// A corner is regular when the bicubic B-spline rules hold around it: interior with 4 faces,
// boundary with 2 faces, or a boundary corner with 1 face when corners are sharp; and no edge
// at it other than the boundary is sharp, nor the vertex itself (but for such a corner).
bool is_regular_corner(const VertexRing& ring, BoundaryMode mode);

// True when an edge at the ring's vertex or the vertex itself has sharpness the bicubic
// B-spline rules do not give (anything but the boundary and a sharp boundary corner).
bool has_creases(const VertexRing& ring, BoundaryMode mode);

// A boundary vertex with a single face is an infinitely sharp corner under edge-and-corner.
inline bool is_sharp_corner(const VertexRing& ring, BoundaryMode mode) {
  return ring.boundary && ring.face_count() == 1 && mode == BoundaryMode::kEdgeAndCorner;
}

}  // namespace fdtess
