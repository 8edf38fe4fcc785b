#pragma once
// Faces too small to forward-difference: a face of at most kMaxSampledPatchSize quads a side
// has (size + 1)^2 <= 9 lattice points, and evaluating the bicubic at each of them from the
// B-spline basis (two passes, columns then rows) costs less than setting up the forward
// differences of its rows and stepping them once or twice. These are the faces of depth 1,
// and of depth 2 on a mesh refined once first, where every face is at face depth 1.
//
// Irregular faces already end this way: a tabulated plan (face_plan_cache.h) samples its
// sub-patches of at most this size at their lattice points, so such a face's plan is a
// lattice of points alone. Both kinds then go out row by row straight from the points. In a
// larger irregular face, the sub-patches of up to kMaxEvaluatedPatchSize quads a side are
// evaluated the same way, at the points of the face's lattice they own (lattice_emitter.h).
#include <cstddef>

#include "tess/face_plan.h"

namespace fdtess {

// Sub-patches and whole faces of at most this many quads per side are sampled, not
// forward-differenced.
inline constexpr int kMaxSampledPatchSize = 2;

// Whether `plan` is one patch over the whole face small enough to sample.
inline bool samples_whole_patch(const FacePlan& plan) {
  return plan.size <= kMaxSampledPatchSize && is_whole_patch(plan);
}

// Replaces the whole-face patch of a plan that samples_whole_patch() takes by its lattice
// points in row order: the limit position, the two tangents (along and across, linear in the
// control points, so `smooth` is set) and the unit normal normalized(cross(along, across)),
// zero where that is zero, as the forward-differenced samples have it. The bits do not depend
// on the machine's instruction set: each value is the same sum, in the same order, of the
// same products, with no fused multiply-add.
void sample_whole_patch(FacePlan& plan);

// The same positions and normals (null: none) of a whole-face `patch` of at most
// kMaxSampledPatchSize quads a side, straight into row-major arrays of (size + 1)^2, which
// need room for kRowKernelSlack more.
void sample_whole_patch_rows(const PlacedPatch& patch, Vec3r* positions, Vec3r* normals);

// Sub-patches of at most this many quads per side that a face's lattice buffer takes
// (lattice_emitter.h) are evaluated the same way, at their points: below 8 quads a side, the
// forward differences' set-up (start_patch_rows) and short rows cost more per point.
inline constexpr int kMaxEvaluatedPatchSize = 4;

// Rows first_row .. last_row (of the patch's own 0 .. size) of a sub-patch of `size` in
// 1, 2, 4 quads a side with control grid `grid`, evaluated as sample_whole_patch does: row r's
// points skip[r] .. size go to positions[r * stride + i] (and normals, when not null), and
// the element after the row's last point may be overwritten (kRowKernelSlack); a row whose
// skip[r] exceeds size is left alone.
void sample_patch_rows(const Vec3r* grid, int size, int first_row, int last_row, const int* skip,
                       Vec3r* positions, Vec3r* normals, std::size_t stride);

// Whether `plan` is its lattice's (size + 1)^2 points alone, one per lattice point in row
// order (j, then i), so that row j is points [j (size + 1), (j + 1) (size + 1)).
bool is_point_lattice(const FacePlan& plan);

}  // namespace fdtess
