#include "subd/regular_patch.h"

namespace fdtess {
namespace {

struct GridPos {
  int a, b;
};
constexpr GridPos kCornerPos[4] = {{1, 1}, {2, 1}, {2, 2}, {1, 2}};
constexpr GridPos kEdgeDir[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};  // edge k of the face

GridPos rotate_ccw(GridPos d, int quarter_turns) {
  quarter_turns = ((quarter_turns % 4) + 4) % 4;
  for (int t = 0; t < quarter_turns; ++t) d = {-d.b, d.a};
  return d;
}

// Places the local vertex `v` at grid position (a, b); fails on a clash, which means the rings
// do not close up as a 4x4 grid (a small torus wrapping onto itself, for example).
bool place(std::array<int, 16>& slots, GridPos p, int v) {
  int& s = slots[4 * p.b + p.a];
  if (s >= 0 && s != v) return false;
  s = v;
  return true;
}

bool place_ring(const VertexRing& r, int corner, int quad, std::array<int, 16>& slots) {
  const int face_slot = r.slot_of_face(quad);
  if (face_slot < 0) return false;
  const GridPos c = kCornerPos[corner];
  if (!place(slots, c, r.vertex)) return false;
  for (int i = 0; i < static_cast<int>(r.edges.size()); ++i) {
    const GridPos d = rotate_ccw(kEdgeDir[corner], i - face_slot);
    if (!place(slots, {c.a + d.a, c.b + d.b}, r.edges[i])) return false;
  }
  for (int i = 0; i < r.face_count(); ++i) {
    const GridPos d0 = rotate_ccw(kEdgeDir[corner], i - face_slot);
    const GridPos d1 = rotate_ccw(kEdgeDir[corner], i + 1 - face_slot);
    if (!place(slots, {c.a + d0.a + d1.a, c.b + d0.b + d1.b}, r.diagonals[i])) return false;
  }
  return true;
}

// Fills the slots beyond a boundary by extrapolating from the two points inward of them;
// the outer corners take a second pass, once their row and column neighbours exist.
bool fill_phantoms(ControlGrid& g, std::array<bool, 16>& known) {
  auto at = [](int a, int b) { return 4 * b + a; };
  for (int pass = 0; pass < 2; ++pass) {
    std::array<bool, 16> was = known;
    for (int b = 0; b < 4; ++b) {
      for (int a = 0; a < 4; ++a) {
        if (was[at(a, b)]) continue;
        int ia = a == 0 ? 1 : a == 3 ? 2 : -1;
        int ib = b == 0 ? 1 : b == 3 ? 2 : -1;
        int oa = a == 0 ? 2 : 1, ob = b == 0 ? 2 : 1;
        if (ia >= 0 && was[at(ia, b)] && was[at(oa, b)]) {
          g[at(a, b)] = 2.0 * g[at(ia, b)] - g[at(oa, b)];
        } else if (ib >= 0 && was[at(a, ib)] && was[at(a, ob)]) {
          g[at(a, b)] = 2.0 * g[at(a, ib)] - g[at(a, ob)];
        } else {
          continue;
        }
        known[at(a, b)] = true;
      }
    }
  }
  for (bool k : known) if (!k) return false;
  return true;
}

}  // namespace

bool gather_regular_patch(const LocalMesh& mesh, int quad, BoundaryMode mode, ControlGrid& grid,
                          VertexRing& ring) {
  std::array<int, 16> slots;
  slots.fill(-1);
  for (int k = 0; k < 4; ++k) {
    if (!collect_ring(mesh, quad, k, ring)) return false;
    if (!is_regular_corner(ring, mode)) return false;
    if (!place_ring(ring, k, quad, slots)) return false;
  }
  std::array<bool, 16> known{};
  for (int s = 0; s < 16; ++s) {
    known[s] = slots[s] >= 0;
    if (known[s]) grid[s] = mesh.points[slots[s]];
  }
  return fill_phantoms(grid, known);
}

}  // namespace fdtess
