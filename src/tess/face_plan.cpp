#include "tess/face_plan.h"

#include <algorithm>
#include <cmath>

namespace fdtess {
namespace {

// The levels a neighbourhood's semi-sharp edges take to decay: the ceiling of the sharpest.
int semi_sharp_levels(const LocalMesh& mesh) {
  float most = 0;
  for (const auto& quad : mesh.sharpness)
    for (const float s : quad)
      if (is_semi_sharp(s)) most = std::max(most, s);
  return static_cast<int>(std::ceil(most));
}

// Rotates lattice offset (a, b) by `turns` quarter turns counter-clockwise.
void rotate(int turns, int& a, int& b) {
  for (int t = 0; t < (turns & 3); ++t) {
    const int na = -b;
    b = a;
    a = na;
  }
}

// Child k of a frame: OpenSubdiv's child face k starts at the parent's corner k and its u axis
// runs along the parent's edge k, i.e. a quarter turn per corner.
constexpr int kCornerOffset[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

// Re-indexes a control grid given in a frame turned by `turns` into the face's orientation: a
// quarter turn about the grid's centre maps slot (a, b) to (3 - b, a). The uniform B-spline
// basis is symmetric, so the patch is the same surface in the new parameterisation. The turns
// are composed on the slots' numbers, and the points copied once, straight into `out`.
void to_face_orientation(const ControlGrid& g, int turns, ControlGrid& out) {
  int source[16];
  for (int s = 0; s < 16; ++s) source[s] = s;
  for (int t = 0; t < (turns & 3); ++t) {
    int next[16];
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a) next[4 * a + (3 - b)] = source[4 * b + a];
    std::copy(next, next + 16, source);
  }
  for (int s = 0; s < 16; ++s) out[s] = g[source[s]];
}

}  // namespace

FacePlanner::FacePlanner(BoundaryMode mode, CreaseMethod method, int max_valence)
    : mode_(mode), method_(method), templates_(mode, method) {
  const std::size_t quads = neighbourhood_quads(max_valence), points = neighbourhood_points(max_valence);
  // A split of a neighbourhood makes at most 4 child quads per quad at the face's corners and
  // a point per quad, per edge at a corner and per corner.
  refined_.reserve(4 * quads, 4 + 5 * quads);
  // Four slots serve the first split's irregular children; each chain then reuses its own.
  for (int s = 3; s >= 0; --s) {
    slots_.emplace_back().reserve(quads, points);
    free_slots_.push_back(s);
  }
  stack_.reserve(8);
  ring_.reserve(static_cast<std::size_t>(max_valence));
  for (VertexRing& ring : scratch_.recipe.corner_rings) ring.reserve(static_cast<std::size_t>(max_valence));
  scratch_.recipe.edges.reserve(4 * quads);
  scratch_.edge_child.reserve(4 * quads);
  scratch_.remap.reserve(4 + 5 * quads);
  for (auto& m : pending_) m.reserve(quads, points);
}

int FacePlanner::acquire_slot() {
  if (!free_slots_.empty()) {
    const int slot = free_slots_.back();
    free_slots_.pop_back();
    return slot;
  }
  slots_.emplace_back();
  return static_cast<int>(slots_.size()) - 1;
}

void FacePlanner::add_patch(const Frame& frame, const ControlGrid& grid, FacePlan& out) const {
  int mi = frame.oi, mj = frame.oj;
  for (const auto& c : kCornerOffset) {
    int a = c[0] * frame.size, b = c[1] * frame.size;
    rotate(frame.turns, a, b);
    mi = std::min(mi, frame.oi + a);
    mj = std::min(mj, frame.oj + b);
  }
  // Made in place: a patch built aside and copied in cost three or more copies of its grid.
  PlacedPatch& patch = out.patches.emplace_back();
  patch.i0 = mi;
  patch.j0 = mj;
  patch.size = frame.size;
  to_face_orientation(grid, frame.turns, patch.grid);
}

void FacePlanner::add_corner_points(const LocalMesh& mesh, int quad, const Frame& frame, FacePlan& out) {
  for (int k = 0; k < 4; ++k) {
    if (!collect_ring(mesh, quad, k, ring_)) continue;  // cannot happen for a planned face
    int a = kCornerOffset[k][0] * frame.size, b = kCornerOffset[k][1] * frame.size;
    rotate(frame.turns, a, b);
    out.points.push_back({frame.oi + a, frame.oj + b, limit_of(mesh, ring_, quad, method_)});
  }
}

FacePlanner::Frame FacePlanner::child_frame(const Frame& parent, int k) const {
  int a = kCornerOffset[k][0] * parent.size, b = kCornerOffset[k][1] * parent.size;
  rotate(parent.turns, a, b);
  return {parent.oi + a, parent.oj + b, parent.turns + k, parent.size / 2};
}

bool FacePlanner::split_by_template(const LocalMesh& mesh, const Work& item, FacePlan& out) {
  const SplitTemplate* split = templates_.find(mesh, item.quad, item.parent, item.child);
  if (split == nullptr) return false;
  int pending = 0;
  ControlGrid grid;
  for (int k = 0; k < 4; ++k) {
    const Frame cf = child_frame(item.frame, k);
    const SplitTemplate::Child& c = split->children[k];
    if (c.kind == SplitChild::kPatch) {
      split->rows(c.first_row, 16, mesh.points, grid.data());
      add_patch(cf, grid, out);
      continue;
    }
    LocalMesh& child = pending_[pending];
    split->child_mesh(k, mesh.points, child);
    if (item.depth == 1) {
      add_corner_points(child, c.quad, cf, out);
      continue;
    }
    pending_work_[pending++] = {-1, c.quad, cf, item.depth - 1, split, k};
  }
  // `mesh` is the parent's slot: only now, with every child computed, may it be reused.
  int reusable = item.slot;
  for (int p = 0; p < pending; ++p) {
    const int slot = reusable >= 0 ? reusable : acquire_slot();
    reusable = -1;
    std::swap(slots_[slot], pending_[p]);
    pending_work_[p].slot = slot;
    stack_.push_back(pending_work_[p]);
  }
  if (reusable >= 0) free_slots_.push_back(reusable);
  return true;
}

bool FacePlanner::split_once(const LocalMesh& mesh, const Work& item, FacePlan& out) {
  if (item.slot >= 0) return split_by_template(mesh, item, out);
  std::array<int, 4> child_quad{};
  if (!split_face(mesh, item.quad, method_, refined_, child_quad, scratch_)) return false;
  const int half = item.frame.size / 2;
  int reusable = item.slot;  // the parent's neighbourhood is copied into refined_ by now
  ControlGrid grid;
  for (int k = 0; k < 4; ++k) {
    int a = kCornerOffset[k][0] * item.frame.size, b = kCornerOffset[k][1] * item.frame.size;
    rotate(item.frame.turns, a, b);
    const Frame cf{item.frame.oi + a, item.frame.oj + b, item.frame.turns + k, half};
    if (gather_regular_patch(refined_, child_quad[k], mode_, grid, ring_)) {
      add_patch(cf, grid, out);
    } else if (item.depth == 1) {
      add_corner_points(refined_, child_quad[k], cf, out);
    } else {
      const int slot = reusable >= 0 ? reusable : acquire_slot();
      reusable = -1;
      const int q = extract_neighbourhood(refined_, child_quad[k], slots_[slot], scratch_);
      stack_.push_back({slot, q, cf, item.depth - 1});
    }
  }
  if (reusable >= 0) free_slots_.push_back(reusable);
  return true;
}

bool FacePlanner::plan(const LocalMesh& neighbourhood, int quad, int depth, FacePlan& out) {
  // Reserving the most a face can need keeps the heap flat across depths.
  out.patches.reserve(kMaxPlacedPatches);
  out.points.reserve(kMaxPlacedPoints);
  out.size = 1 << depth;
  out.patches.clear();
  out.points.clear();
  ControlGrid grid;
  const Frame whole{0, 0, 0, out.size};
  if (gather_regular_patch(neighbourhood, quad, mode_, grid, ring_)) {
    add_patch(whole, grid, out);
    return true;
  }
  templates_.reserve();  // at every depth, so the heap does not depend on it
  if (const int levels = std::min(depth, semi_sharp_levels(neighbourhood)); levels > 0) {
    out.patches.reserve(crease_plan_patches(levels));
    out.points.reserve(crease_plan_points(levels));
  }
  bool ok = true;
  if (depth == 0) add_corner_points(neighbourhood, quad, whole, out);
  stack_.clear();
  if (depth > 0) stack_.push_back({-1, quad, whole, depth});
  while (!stack_.empty() && ok) {
    const Work item = stack_.back();
    stack_.pop_back();
    const LocalMesh& mesh = item.slot < 0 ? neighbourhood : slots_[item.slot];
    ok = split_once(mesh, item, out);
  }
  for (const auto& w : stack_) free_slots_.push_back(w.slot);
  std::sort(out.points.begin(), out.points.end(), [](const PlacedPoint& x, const PlacedPoint& y) {
    return x.j < y.j || (x.j == y.j && x.i < y.i);
  });
  return ok;
}

}  // namespace fdtess
