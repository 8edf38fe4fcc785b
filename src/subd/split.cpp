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
// sides (child points 4 + q, as make_points numbers them), or the midpoint of a boundary edge.
RefinedPoint edge_point(const LocalMesh& parent, int q, int k, const std::vector<Vec3r>& child_points,
                        CreaseMethod method) {
  const auto& f = parent.quads[q];
  const int a = f[k], b = f[(k + 1) & 3];
  const int twin = parent.across[q][k];
  EdgeStencil stencil{parent.points[a], parent.points[b], parent.point_crease[a], parent.point_crease[b],
                      parent.sharpness[q][k], {}, {}};
  if (twin >= 0) {
    stencil.face_a = child_points[4 + q];
    stencil.face_b = child_points[4 + (twin >> 2)];
  } else {
    stencil.sharpness = kInfiniteSharpness;  // a boundary edge: its midpoint
  }
  float half_a = 0, half_b = 0;
  return catmark_edge_point(stencil, method, half_a, half_b);
}

// The child's points in the recipe's order, appended to `points` (and their crease data to
// `creases` unless null): the corners' vertex points (0 .. 3), the face point of every parent
// quad q (4 + q), then the edge points in the order of recipe.edges.
void make_points(const LocalMesh& parent, const SplitRecipe& recipe, CreaseMethod method, SplitScratch& scratch,
                 std::vector<Vec3r>& points, std::vector<PointCrease>* creases) {
  const auto put = [&](const RefinedPoint& p) {
    points.push_back(p.position);
    if (creases) creases->push_back(p.crease);
  };
  for (const VertexRing& ring : recipe.corner_rings) put(vertex_point(parent, ring, method, scratch));
  for (int q = 0; q < static_cast<int>(parent.quads.size()); ++q) put({face_point(parent, q), {}});
  for (const auto& [q, k] : recipe.edges) put(edge_point(parent, q, k, points, method));
}

}  // namespace

bool split_face(const LocalMesh& parent, int quad, CreaseMethod method, LocalMesh& child,
                std::array<int, 4>& child_quad, SplitScratch& scratch, SplitRecipe* recorded) {
  SplitRecipe& recipe = recorded ? *recorded : scratch.recipe;
  const auto corners = parent.quads[quad];
  child.clear();
  recipe.edges.clear();
  for (int k = 0; k < 4; ++k)
    if (!collect_ring(parent, quad, k, recipe.corner_rings[k])) return false;

  // The topology first, numbering the child's points as make_points will make them: the
  // corner's vertex point k is point k, quad q's face point 4 + q, and each edge's point
  // follows in the order the quads first meet it.
  const int nq = static_cast<int>(parent.quads.size());
  std::vector<int>& edge_child = scratch.edge_child;
  edge_child.assign(4 * nq, -1);
  const auto edge_child_of = [&](int q, int k) {
    int& slot = edge_child[4 * q + k];
    if (slot < 0) {
      slot = 4 + nq + static_cast<int>(recipe.edges.size());
      recipe.edges.push_back({q, k});
      if (const int twin = parent.across[q][k]; twin >= 0) edge_child[twin] = slot;
    }
    return slot;
  };
  for (int q = 0; q < nq; ++q) {
    const auto& f = parent.quads[q];
    for (int j = 0; j < 4; ++j) {
      if (!is_corner(corners, f[j])) continue;
      const int jp = (j + 3) & 3;
      // An edge at a corner always has both its faces here, unless it is a boundary edge.
      if (parent.across[q][j] < 0 && !parent.boundary[q][j]) return false;
      if (parent.across[q][jp] < 0 && !parent.boundary[q][jp]) return false;
      const int corner_index = static_cast<int>(std::find(corners.begin(), corners.end(), f[j]) - corners.begin());
      const int e_out = edge_child_of(q, j);
      const int e_in = edge_child_of(q, jp);
      // The child edges along the parent's edges keep their decayed sharpness; the ones
      // inside the parent face are smooth.
      const PointCrease& at = parent.point_crease[f[j]];
      child.add_quad({corner_index, e_out, 4 + q, e_in}, {parent.boundary[q][j], false, false, parent.boundary[q][jp]},
                     {child_edge_sharpness(parent.sharpness[q][j], at, method), 0.0f, 0.0f,
                      child_edge_sharpness(parent.sharpness[q][jp], at, method)});
      if (q == quad) child_quad[j] = static_cast<int>(child.quads.size()) - 1;
    }
  }
  make_points(parent, recipe, method, scratch, child.points, &child.point_crease);
  child.link();
  return true;
}

void split_points(const LocalMesh& parent, const SplitRecipe& recipe, CreaseMethod method, std::vector<Vec3r>& points,
                  SplitScratch& scratch) {
  points.clear();
  make_points(parent, recipe, method, scratch, points, nullptr);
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
