#include "subd/split.h"

#include "subd/catmark_rules.h"

#include <algorithm>

namespace fdtess {
namespace {

bool is_corner(const std::array<int, 4>& corners, int v) {
  return std::find(corners.begin(), corners.end(), v) != corners.end();
}

Vec3r face_point(const LocalMesh& m, int q) {
  const auto& f = m.quads[q];
  return 0.25 * (m.points[f[0]] + m.points[f[1]] + m.points[f[2]] + m.points[f[3]]);
}

// The vertex point of a split corner and the child's crease data. The boundary rule
// (a + 6v + b) / 8 and the fixed sharp corner are the Crease and Corner rules of its
// infinitely sharp boundary edges and corner sharpness (catmark_rules.h).
RefinedPoint vertex_point(const LocalMesh& m, const VertexRing& r, CreaseMethod method, SplitScratch& scratch) {
  scratch.neighbours.clear();
  scratch.face_centres.clear();
  for (int v : r.edges) scratch.neighbours.push_back(m.points[v]);
  for (int q : r.faces) scratch.face_centres.push_back(face_point(m, q));
  const VertexStencil stencil{m.points[r.vertex], r.crease, scratch.neighbours, r.sharpness, scratch.face_centres};
  return catmark_vertex_point(stencil, method);
}

// The point on edge k of quad q: the Catmark edge rule on its ends and the face points on both
// sides (child point face_child[q'] of quad q'), or the midpoint of a boundary edge.
RefinedPoint edge_point(const LocalMesh& parent, int q, int k, const std::vector<Vec3r>& child_points,
                        const std::vector<int>& face_child, CreaseMethod method) {
  const auto& f = parent.quads[q];
  const int a = f[k], b = f[(k + 1) & 3];
  const int twin = parent.across[q][k];
  EdgeStencil stencil{parent.points[a], parent.points[b], parent.point_crease[a], parent.point_crease[b],
                      parent.sharpness[q][k], {}, {}};
  if (twin >= 0) {
    stencil.face_a = child_points[face_child[q]];
    stencil.face_b = child_points[face_child[twin >> 2]];
  } else {
    stencil.sharpness = kInfiniteSharpness;  // a boundary edge: its midpoint
  }
  float half_a = 0, half_b = 0;
  return catmark_edge_point(stencil, method, half_a, half_b);
}

struct Refiner {
  const LocalMesh& parent;
  LocalMesh& child;
  CreaseMethod method;
  std::vector<int>& edge_point_of;  // per directed parent edge slot 4*q+k, child point index
  const std::vector<int>& face_child;
  SplitRecipe* recipe;

  // The child point on edge k of quad q, computed once per undirected edge.
  int edge_child(int q, int k) {
    int& slot = edge_point_of[4 * q + k];
    if (slot >= 0) return slot;
    const RefinedPoint p = edge_point(parent, q, k, child.points, face_child, method);
    slot = child.add_point(p.position, p.crease);
    if (const int twin = parent.across[q][k]; twin >= 0) edge_point_of[twin] = slot;
    if (recipe) recipe->edges.push_back({q, k});
    return slot;
  }
};

}  // namespace

bool split_face(const LocalMesh& parent, int quad, CreaseMethod method, LocalMesh& child,
                std::array<int, 4>& child_quad, SplitScratch& scratch, SplitRecipe* recipe) {
  const auto corners = parent.quads[quad];
  child.clear();
  if (recipe) recipe->edges.clear();

  std::array<int, 4> vertex_child{};
  VertexRing& ring = scratch.ring;
  for (int k = 0; k < 4; ++k) {
    if (!collect_ring(parent, quad, k, ring)) return false;
    const RefinedPoint p = vertex_point(parent, ring, method, scratch);
    vertex_child[k] = child.add_point(p.position, p.crease);
    if (recipe) recipe->corner_rings[k] = ring;
  }
  const int nq = static_cast<int>(parent.quads.size());
  std::vector<int>& face_child = scratch.face_child;
  face_child.resize(nq);
  for (int q = 0; q < nq; ++q) face_child[q] = child.add_point(face_point(parent, q));

  scratch.edge_point.assign(4 * nq, -1);
  Refiner refiner{parent, child, method, scratch.edge_point, face_child, recipe};
  for (int q = 0; q < nq; ++q) {
    const auto& f = parent.quads[q];
    for (int j = 0; j < 4; ++j) {
      if (!is_corner(corners, f[j])) continue;
      const int jp = (j + 3) & 3;
      // An edge at a corner always has both its faces here, unless it is a boundary edge.
      if (parent.across[q][j] < 0 && !parent.boundary[q][j]) return false;
      if (parent.across[q][jp] < 0 && !parent.boundary[q][jp]) return false;
      const int corner_index = static_cast<int>(std::find(corners.begin(), corners.end(), f[j]) - corners.begin());
      const int e_out = refiner.edge_child(q, j);
      const int e_in = refiner.edge_child(q, jp);
      // The child edges along the parent's edges keep their decayed sharpness; the ones
      // inside the parent face are smooth.
      const PointCrease& at = parent.point_crease[f[j]];
      child.add_quad({vertex_child[corner_index], e_out, face_child[q], e_in},
                     {parent.boundary[q][j], false, false, parent.boundary[q][jp]},
                     {child_edge_sharpness(parent.sharpness[q][j], at, method), 0.0f, 0.0f,
                      child_edge_sharpness(parent.sharpness[q][jp], at, method)});
      if (q == quad) child_quad[j] = static_cast<int>(child.quads.size()) - 1;
    }
  }
  child.link();
  return true;
}

void split_points(const LocalMesh& parent, const SplitRecipe& recipe, CreaseMethod method, std::vector<Vec3r>& points,
                  SplitScratch& scratch) {
  points.clear();
  for (const VertexRing& ring : recipe.corner_rings)
    points.push_back(vertex_point(parent, ring, method, scratch).position);
  const int nq = static_cast<int>(parent.quads.size());
  std::vector<int>& face_child = scratch.face_child;
  face_child.resize(nq);
  for (int q = 0; q < nq; ++q) {
    face_child[q] = static_cast<int>(points.size());
    points.push_back(face_point(parent, q));
  }
  for (const auto& [q, k] : recipe.edges)
    points.push_back(edge_point(parent, q, k, points, face_child, method).position);
}

int extract_neighbourhood(const LocalMesh& src, int quad, LocalMesh& dst, SplitScratch& scratch) {
  const auto corners = src.quads[quad];
  dst.clear();
  std::vector<int>& remap = scratch.remap;
  remap.assign(src.points.size(), -1);
  int result = -1;
  for (int q = 0; q < static_cast<int>(src.quads.size()); ++q) {
    const auto& f = src.quads[q];
    const bool touches = is_corner(corners, f[0]) || is_corner(corners, f[1]) ||
                         is_corner(corners, f[2]) || is_corner(corners, f[3]);
    if (!touches) continue;
    std::array<int, 4> g{};
    for (int j = 0; j < 4; ++j) {
      int& r = remap[f[j]];
      if (r < 0) r = dst.add_point(src.points[f[j]], src.point_crease[f[j]]);
      g[j] = r;
    }
    if (q == quad) result = static_cast<int>(dst.quads.size());
    dst.add_quad(g, src.boundary[q], src.sharpness[q]);
  }
  dst.link();
  return result;
}

}  // namespace fdtess
