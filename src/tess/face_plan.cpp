#include "tess/face_plan.h"

#include <algorithm>

#include "subd/split.h"

namespace fdtess {
namespace {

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
// basis is symmetric, so the patch is the same surface in the new parameterisation.
ControlGrid to_face_orientation(const ControlGrid& g, int turns) {
  ControlGrid cur = g;
  for (int t = 0; t < (turns & 3); ++t) {
    ControlGrid next;
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a) next[4 * a + (3 - b)] = cur[4 * b + a];
    cur = next;
  }
  return cur;
}

}  // namespace

FacePlanner::FacePlanner(BoundaryMode mode) : mode_(mode) {
  // A chain of splits holds at most one irregular child per level below the first, and the
  // first level at most four: a handful of buffers serve every depth.
  stack_.reserve(8);
}

int FacePlanner::acquire() {
  if (!free_.empty()) {
    const int m = free_.back();
    free_.pop_back();
    return m;
  }
  pool_.emplace_back();
  return static_cast<int>(pool_.size()) - 1;
}

void FacePlanner::release(int mesh) {
  if (mesh >= 0) free_.push_back(mesh);
}

void FacePlanner::add_patch(const Frame& frame, const ControlGrid& grid, FacePlan& out) const {
  int mi = frame.oi, mj = frame.oj;
  for (const auto& c : kCornerOffset) {
    int a = c[0] * frame.size, b = c[1] * frame.size;
    rotate(frame.turns, a, b);
    mi = std::min(mi, frame.oi + a);
    mj = std::min(mj, frame.oj + b);
  }
  out.patches.push_back({mi, mj, frame.size, to_face_orientation(grid, frame.turns)});
}

void FacePlanner::add_corner_points(const LocalMesh& mesh, int quad, const Frame& frame, FacePlan& out) {
  for (int k = 0; k < 4; ++k) {
    if (!collect_ring(mesh, quad, k, ring_)) continue;  // cannot happen for a planned face
    int a = kCornerOffset[k][0] * frame.size, b = kCornerOffset[k][1] * frame.size;
    rotate(frame.turns, a, b);
    out.points.push_back({frame.oi + a, frame.oj + b, limit_of(mesh, ring_, mode_)});
  }
}

bool FacePlanner::split_once(const LocalMesh& mesh, const Work& item, FacePlan& out) {
  const int refined = acquire();
  LocalMesh& child = pool_[refined];
  std::array<int, 4> child_quad{};
  if (!split_face(mesh, item.quad, mode_, child, child_quad)) {
    release(refined);
    return false;
  }
  const int half = item.frame.size / 2;
  ControlGrid grid;
  for (int k = 0; k < 4; ++k) {
    int a = kCornerOffset[k][0] * item.frame.size, b = kCornerOffset[k][1] * item.frame.size;
    rotate(item.frame.turns, a, b);
    const Frame cf{item.frame.oi + a, item.frame.oj + b, item.frame.turns + k, half};
    if (gather_regular_patch(child, child_quad[k], mode_, grid)) {
      add_patch(cf, grid, out);
    } else if (item.depth == 1) {
      add_corner_points(child, child_quad[k], cf, out);
    } else {
      const int next = acquire();
      LocalMesh& nb = pool_[next];
      const int q = extract_neighbourhood(pool_[refined], child_quad[k], nb);
      stack_.push_back({next, q, cf, item.depth - 1});
    }
  }
  release(refined);
  return true;
}

bool FacePlanner::plan(const LocalMesh& neighbourhood, int quad, int depth, FacePlan& out) {
  out.size = 1 << depth;
  out.patches.clear();
  out.points.clear();
  ControlGrid grid;
  const Frame whole{0, 0, 0, out.size};
  if (gather_regular_patch(neighbourhood, quad, mode_, grid)) {
    add_patch(whole, grid, out);
    return true;
  }
  bool ok = true;
  if (depth == 0) add_corner_points(neighbourhood, quad, whole, out);
  stack_.clear();
  if (depth > 0) stack_.push_back({-1, quad, whole, depth});
  while (!stack_.empty() && ok) {
    const Work item = stack_.back();
    stack_.pop_back();
    const LocalMesh& mesh = item.mesh < 0 ? neighbourhood : pool_[item.mesh];
    ok = split_once(mesh, item, out);
    release(item.mesh);
  }
  for (const auto& w : stack_) release(w.mesh);
  std::sort(out.points.begin(), out.points.end(), [](const PlacedPoint& x, const PlacedPoint& y) {
    return x.j < y.j || (x.j == y.j && x.i < y.i);
  });
  return ok;
}

}  // namespace fdtess
