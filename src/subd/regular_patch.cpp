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

// The faces of a corner's ring that belong to the patch: edges [first, last] and the faces
// between them, indices counted on from the face being tessellated (taken modulo the ring
// around an interior vertex).
struct Sector {
  int first = 0, last = 0;
};

// An infinitely sharp crease or corner acts on the faces between two sharp edges as a boundary
// does: the crease rule (3/4 v + 1/8 of the two sharp neighbours) is the boundary rule, sharp
// edge points are midpoints, and a Corner stays put. So a corner whose sharpness is all
// infinite is a B-spline corner of the sector holding the face when that sector has 2 faces at
// a Crease, or 1 at a Corner, and its points beyond the sharp edges are phantoms.
bool sharp_sector(const VertexRing& r, int face_slot, Sector& sector) {
  if (is_semi_sharp(r.crease.vertex)) return false;
  int sharp = 0;
  for (float s : r.sharpness) {
    if (is_semi_sharp(s)) return false;
    sharp += is_sharp(s);
  }
  const bool corner = is_infinite(r.crease.vertex) || sharp > 2;
  if (sharp == 0 || (!corner && sharp != 2)) return false;
  const int m = static_cast<int>(r.edges.size());
  auto sharp_at = [&](int i) { return is_sharp(r.sharpness[((i % m) + m) % m]); };
  int a = face_slot, b = face_slot + 1;
  while (!sharp_at(a)) --a;
  while (!sharp_at(b)) ++b;
  sector = {a, b};
  return b - a == (corner ? 1 : 2);
}

// The sector of the ring that the patch uses, when the corner is a regular B-spline corner.
bool regular_sector(const VertexRing& r, int face_slot, BoundaryMode mode, Sector& sector) {
  if (has_creases(r, mode)) return sharp_sector(r, face_slot, sector);
  sector = {0, r.face_count()};  // all of it: around an interior vertex, edge n is edge 0
  return is_regular_corner(r, mode);
}

bool place_ring(const VertexRing& r, int corner, int face_slot, const Sector& sector,
                std::array<int, 16>& slots) {
  const int m = static_cast<int>(r.edges.size()), n = r.face_count();
  const GridPos c = kCornerPos[corner];
  if (!place(slots, c, r.vertex)) return false;
  for (int i = sector.first; i <= sector.last; ++i) {
    const GridPos d = rotate_ccw(kEdgeDir[corner], i - face_slot);
    if (!place(slots, {c.a + d.a, c.b + d.b}, r.edges[((i % m) + m) % m])) return false;
  }
  for (int i = sector.first; i < sector.last; ++i) {
    const GridPos d0 = rotate_ccw(kEdgeDir[corner], i - face_slot);
    const GridPos d1 = rotate_ccw(kEdgeDir[corner], i + 1 - face_slot);
    if (!place(slots, {c.a + d0.a + d1.a, c.b + d0.b + d1.b}, r.diagonals[((i % n) + n) % n])) return false;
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

bool regular_patch_slots(const LocalMesh& mesh, int quad, BoundaryMode mode, PatchSlots& slots, VertexRing& ring) {
  slots.fill(-1);
  for (int k = 0; k < 4; ++k) {
    if (!collect_ring(mesh, quad, k, ring)) return false;
    const int face_slot = ring.slot_of_face(quad);
    Sector sector;
    if (face_slot < 0 || !regular_sector(ring, face_slot, mode, sector)) return false;
    if (!place_ring(ring, k, face_slot, sector, slots)) return false;
  }
  return true;
}

bool grid_from_slots(const std::vector<Vec3r>& points, const PatchSlots& slots, ControlGrid& grid) {
  std::array<bool, 16> known{};
  for (int s = 0; s < 16; ++s) {
    known[s] = slots[s] >= 0;
    if (known[s]) grid[s] = points[slots[s]];
  }
  return fill_phantoms(grid, known);
}

bool gather_regular_patch(const LocalMesh& mesh, int quad, BoundaryMode mode, ControlGrid& grid,
                          VertexRing& ring) {
  PatchSlots slots;
  return regular_patch_slots(mesh, quad, mode, slots, ring) && grid_from_slots(mesh.points, slots, grid);
}

}  // namespace fdtess
