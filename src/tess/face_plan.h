#pragma once
// How one face of the all-quad mesh is evaluated: a set of regular bicubic sub-patches, each
// placed on a square of the face's (2^r + 1)^2 sample lattice, plus single lattice points that
// are evaluated by limit masks (the extraordinary corners). Together they cover every lattice
// point; the emitter (face_emitter.h) turns them into rows.
//
// A regular face is one sub-patch covering the whole lattice. An irregular face is split
// locally (split.h): children that are regular become sub-patches at depth r-1, the others are
// split again, down to depth r, where the last small quad's corners take their exact limit
// (the paper's recursion, with the extraordinary corner put on the limit surface).
#include <deque>
#include <vector>

#include "subd/limit_masks.h"
#include "subd/regular_patch.h"
#include "subd/split.h"
#include "subd/split_template.h"

namespace fdtess {

// Deepest level we tessellate to. 2^12 = 4096 quads per side per face: a single face then has
// 16.8M quads; beyond that the output of any real mesh exceeds what a glTF file can hold.
inline constexpr int kMaxDepth = 12;

// Most sub-patches and mask points one face can need: the first split can leave four
// irregular children (a face with four extraordinary corners), each a chain of splits that
// places 3 regular children per level; each chain ends in one small quad of 4 mask points.
// A face along a semi-sharp crease of sharpness s can need more (up to ~2^ceil(s) times as
// many, the crease splitting its faces until it decays): the plan's vectors then grow to that
// once, and no further with the depth.
inline constexpr int kMaxPlacedPatches = 4 * 3 * kMaxDepth + 4;
inline constexpr int kMaxPlacedPoints = 4 * 4 + 4;

// Room for the plan of a face whose semi-sharp creases keep it irregular for `levels` levels
// (the depth, or the ceiling of their sharpness if that comes first). Reserved at once, the
// plan's vectors do not grow by doubling, each doubling leaving the block it outgrew in the
// process: on catmark_gregory_test7 the peak RSS grew by 1.5 MiB from depth 2 to 8 instead of
// 2.1. Not a proven bound, but what the faces of the 50 OpenSubdiv shapes took at depths 1 to
// 9, beyond the room above: at most 7.6 x 2^levels sub-patches (the helmet), and 11.6 x
// 2^levels points at 5 levels or more. At fewer levels a face may take more points (13.75 x on
// cube_creases1 at 4), and its vector grows once, by a few kilobytes.
inline std::size_t crease_plan_patches(int levels) { return kMaxPlacedPatches + (std::size_t{9} << levels); }
inline std::size_t crease_plan_points(int levels) { return kMaxPlacedPoints + (std::size_t{12} << levels); }

struct PlacedPatch {
  int i0 = 0, j0 = 0;  // lattice position of the sub-patch's corner 0 (face orientation)
  int size = 1;        // quads per side
  ControlGrid grid;    // control points, re-indexed so that its u and v run along the face's
};

struct PlacedPoint {
  int i = 0, j = 0;
  LimitSample sample;
};

// Room a neighbourhood needs when no vertex has more than `max_valence` faces: the faces
// around a quad's four corners, and their points (at most 4 per quad, shared or not).
inline std::size_t neighbourhood_quads(int max_valence) { return 4 * static_cast<std::size_t>(max_valence) + 4; }
inline std::size_t neighbourhood_points(int max_valence) { return 4 * neighbourhood_quads(max_valence); }

struct FacePlan {
  int size = 1;  // quads per side of the face lattice: 2^depth
  std::vector<PlacedPatch> patches;
  std::vector<PlacedPoint> points;  // sorted by (j, i) once planned
  bool regular() const { return patches.size() == 1 && patches[0].size == size; }
};

// Whether a plan is one patch over the whole lattice, with no mask points.
inline bool is_whole_patch(const FacePlan& plan) {
  return plan.points.empty() && plan.patches.size() == 1 && plan.patches[0].i0 == 0 &&
         plan.patches[0].j0 == 0 && plan.patches[0].size == plan.size;
}

// Plans faces one after another, reusing its buffers: no allocation grows with the depth.
class FacePlanner {
 public:
  // `max_valence`: the most faces around any vertex of the mesh; the planner reserves its
  // buffers for it up front, so tessellating allocates nothing further at any depth.
  FacePlanner(BoundaryMode mode, CreaseMethod method, int max_valence);

  // Plans face `quad` of `neighbourhood` (which must hold the complete rings of its corners)
  // at `depth` in 0..kMaxDepth. Returns false if the local refinement failed (a ring was
  // incomplete), which means the neighbourhood was gathered wrongly.
  bool plan(const LocalMesh& neighbourhood, int quad, int depth, FacePlan& out);

 private:
  struct Frame {
    int oi = 0, oj = 0;  // face lattice position of the frame's local (0, 0)
    int turns = 0;       // quarter turns from the frame's axes to the face's
    int size = 1;
  };
  struct Work {
    int slot;  // index into slots_, or -1 for the caller's neighbourhood
    int quad;
    Frame frame;
    int depth;
    const SplitTemplate* parent = nullptr;  // the template that made this neighbourhood, if one did
    int child = 0;                          // and which of its children it is
  };

  bool split_once(const LocalMesh& mesh, const Work& item, FacePlan& out);
  bool split_by_template(const LocalMesh& mesh, const Work& item, FacePlan& out);
  Frame child_frame(const Frame& parent, int k) const;
  void add_patch(const Frame& frame, const ControlGrid& grid, FacePlan& out) const;
  void add_corner_points(const LocalMesh& mesh, int quad, const Frame& frame, FacePlan& out);
  int acquire_slot();

  // Buffers keep fixed roles, so their capacities settle after the first levels and never
  // grow with the depth: refined_ always receives a split, each slot an irregular child's
  // neighbourhood. A chain of splits reuses its own slot level after level.
  BoundaryMode mode_;
  CreaseMethod method_;
  LocalMesh refined_;
  std::deque<LocalMesh> slots_;  // a deque: references stay valid while it grows
  std::vector<int> free_slots_;
  std::vector<Work> stack_;
  SplitScratch scratch_;
  VertexRing ring_;
  // Splits below the first level go through templates (split_template.h), which every
  // planner builds alike, so a face's plan does not depend on what the planner saw before.
  SplitTemplates templates_;
  std::array<LocalMesh, 4> pending_;  // irregular children of a templated split, until slotted
  std::array<Work, 4> pending_work_;
};

}  // namespace fdtess
