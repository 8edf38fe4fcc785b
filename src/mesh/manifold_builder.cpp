// Surface_mesh connectivity from the faces of an oriented manifold mesh (manifold_builder.h).
//
// Three passes over the faces instead of one add_face each: number the edges by looking each
// corner's edge up at its smaller vertex, write the faces' halfedges, then link the border.
// Which halfedge a vertex keeps follows from what add_face does to a mesh that grows face by
// face: while a vertex has a gap in its fan, add_face keeps an incoming border halfedge there;
// the face that closes the last gap has both its edges at the vertex already, so it leaves the
// vertex that face's incoming halfedge.
#include "mesh/manifold_builder.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "util/repeated_value.h"

namespace fdtess {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
[[noreturn]] void reject(const std::string& what) {
  throw NotAnOrientedManifold("not an oriented manifold mesh: " + what);
}

std::span<const std::uint32_t> corners_of(FaceCorners faces, std::size_t f) {
  return faces.corners.subspan(faces.offsets[f], faces.offsets[f + 1] - faces.offsets[f]);
}

void check_face(std::span<const std::uint32_t> c, std::size_t f, std::size_t vertices) {
  const auto face = [f] { return "face " + std::to_string(f); };
  if (c.size() < 3) reject(face() + " has fewer than 3 corners");
  for (std::uint32_t v : c)
    if (v >= vertices) reject(face() + " names vertex " + std::to_string(v) + " of " + std::to_string(vertices));
  if (repeated_value(c)) reject(face() + " repeats a vertex");
}

// An edge found so far, filed under its smaller vertex: 8 bytes a corner at most, the builder's
// largest scratch array.
struct EdgeSlot {
  std::uint32_t larger;  // the other vertex; 0, which is never the larger end, in a free slot
  std::uint32_t edge;    // the edge, and in kFromLarger whether its first face walks it from there
};
// Halfedge indices are 32-bit, so an edge number (half a halfedge's) leaves the top bit free.
constexpr std::uint32_t kFromLarger = std::uint32_t{1} << 31;

// Each corner's halfedge (the one leaving it along its face), numbered as add_face numbers
// them: edges in the order faces first use them, halfedge 2e the way edge e's first face walks
// it. Refuses a second face that walks an edge the way its first does; a third face the other
// way gets halfedge 2e + 1 again, which write_faces refuses. Returns the number of edges.
std::uint32_t number_halfedges(FaceCorners faces, std::size_t vertices,
                               std::vector<std::uint32_t>& corner_halfedge) {
  const std::size_t nf = faces.offsets.size() - 1;
  // A vertex files at most as many edges as there are corner edges whose smaller end it is.
  std::vector<std::uint32_t> begin(vertices + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto c = corners_of(faces, f);
    check_face(c, f, vertices);
    for (std::size_t i = 0; i < c.size(); ++i) ++begin[std::min(c[i], c[(i + 1) % c.size()]) + 1];
  }
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
  std::vector<EdgeSlot> slots(begin[vertices]);  // all free
  corner_halfedge.resize(faces.corners.size());
  std::uint32_t edges = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const auto c = corners_of(faces, f);
    for (std::size_t i = 0; i < c.size(); ++i) {
      const std::uint32_t a = c[i], b = c[(i + 1) % c.size()];
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      // The edge's slot, or the first free one. The group has a slot per corner edge filed
      // there, and each fills at most one, so a free one is left for every edge not found.
      EdgeSlot* slot = slots.data() + begin[lo];
      while (slot->larger != hi && slot->larger != 0) ++slot;
      const std::uint32_t from_larger = a == hi ? kFromLarger : 0;
      std::uint32_t h;
      if (slot->larger == 0) {
        if (edges == kFromLarger) reject("more edges than 32-bit halfedge indices can number");
        h = 2 * edges;
        *slot = {hi, edges++ | from_larger};
      } else {
        if ((slot->edge & kFromLarger) == from_larger)
          reject("edge " + std::to_string(a) + "-" + std::to_string(b) + " of face " + std::to_string(f) +
                 " is walked the same way by two faces");
        h = 2 * (slot->edge & ~kFromLarger) + 1;
      }
      corner_halfedge[faces.offsets[f] + i] = h;
    }
  }
  return edges;
}

HalfedgeIndex halfedge_at(std::uint32_t h) { return HalfedgeIndex(h); }

// Every face's halfedges: targets, face, the cycle, the face's halfedge (last corner to first)
// and each corner vertex's incoming halfedge, the last face's winning.
void write_faces(SurfaceMesh& mesh, FaceCorners faces, std::span<const std::uint32_t> corner_halfedge) {
  const std::size_t nf = faces.offsets.size() - 1;
  for (std::size_t f = 0; f < nf; ++f) {
    const auto c = corners_of(faces, f);
    const std::uint32_t* h = corner_halfedge.data() + faces.offsets[f];
    const FaceIndex face(static_cast<std::uint32_t>(f));
    const std::size_t n = c.size();
    mesh.set_halfedge(face, halfedge_at(h[n - 1]));
    for (std::size_t i = 0; i < n; ++i) {
      const VertexIndex a(c[i]), b(c[(i + 1) % n]);
      const HalfedgeIndex here = halfedge_at(h[i]);
      if (!mesh.is_border(here))
        reject("edge " + std::to_string(a.idx()) + "-" + std::to_string(b.idx()) + " of face " +
               std::to_string(f) + " is used by more than two faces");
      mesh.set_target(here, b);
      mesh.set_target(mesh.opposite(here), a);
      mesh.set_face(here, face);
      mesh.set_next(here, halfedge_at(h[(i + 1) % n]));
      mesh.set_halfedge(b, here);
    }
  }
}

// Links the border halfedges (the faceless ones) into their cycles. A manifold vertex has at
// most one gap in its fan, so at most one border halfedge leaves it; it becomes the vertex's
// halfedge's next, and the border halfedge into the vertex its halfedge.
void link_border(SurfaceMesh& mesh) {
  std::vector<std::uint32_t> border_out(mesh.num_vertices(), kNone);
  for (HalfedgeIndex h : mesh.halfedges()) {
    if (!mesh.is_border(h)) continue;
    std::uint32_t& out = border_out[mesh.source(h).idx()];
    if (out != kNone) reject("vertex " + std::to_string(mesh.source(h).idx()) + " has more than one gap in its fan");
    out = h.idx();
  }
  for (HalfedgeIndex h : mesh.halfedges()) {
    if (!mesh.is_border(h)) continue;
    const VertexIndex v = mesh.target(h);
    mesh.set_next(h, halfedge_at(border_out[v.idx()]));
    mesh.set_halfedge(v, h);
  }
}

// A vertex whose faces form one fan meets all its edges in one turn around it; a second fan
// would be left out of the turn.
void check_fans(const SurfaceMesh& mesh) {
  std::vector<std::uint32_t> edges_at(mesh.num_vertices(), 0);
  for (HalfedgeIndex h : mesh.halfedges()) ++edges_at[mesh.target(h).idx()];
  for (VertexIndex v : mesh.vertices()) {
    const HalfedgeIndex start = mesh.halfedge(v);
    if (start == SurfaceMesh::null_halfedge()) continue;
    std::uint32_t turn = 0;
    HalfedgeIndex h = start;
    do {
      h = mesh.opposite(mesh.next(h));
    } while (++turn <= edges_at[v.idx()] && h != start);
    if (turn != edges_at[v.idx()]) reject("vertex " + std::to_string(v.idx()) + " has more than one fan");
  }
}

}  // namespace

void add_manifold_faces(SurfaceMesh& mesh, FaceCorners faces) {
  if (mesh.num_edges() != 0 || mesh.num_faces() != 0)
    throw std::logic_error("add_manifold_faces: the mesh already has edges or faces");
  if (faces.offsets.empty() || faces.offsets.front() != 0 || faces.offsets.back() != faces.corners.size())
    throw std::logic_error("add_manifold_faces: the offsets do not span the corners");
  const std::size_t vertices = mesh.num_vertices();
  std::vector<std::uint32_t> corner_halfedge;
  const std::uint32_t edges = number_halfedges(faces, vertices, corner_halfedge);
  mesh.resize(static_cast<SurfaceMesh::size_type>(vertices), edges,
              static_cast<SurfaceMesh::size_type>(faces.offsets.size() - 1));
  write_faces(mesh, faces, corner_halfedge);
  link_border(mesh);
  check_fans(mesh);
}

bool try_add_manifold_faces(SurfaceMesh& mesh, FaceCorners faces) {
  try {
    add_manifold_faces(mesh, faces);
    return true;
  } catch (const NotAnOrientedManifold&) {
    return false;
  }
}

bool same_connectivity(const SurfaceMesh& a, const SurfaceMesh& b) {
  if (a.num_vertices() != b.num_vertices() || a.num_halfedges() != b.num_halfedges() ||
      a.num_faces() != b.num_faces())
    return false;
  for (VertexIndex v : a.vertices())
    if (a.halfedge(v) != b.halfedge(v)) return false;
  for (FaceIndex f : a.faces())
    if (a.halfedge(f) != b.halfedge(f)) return false;
  for (HalfedgeIndex h : a.halfedges())
    if (a.target(h) != b.target(h) || a.face(h) != b.face(h) || a.next(h) != b.next(h) ||
        a.prev(h) != b.prev(h))
      return false;
  return true;
}

}  // namespace fdtess
