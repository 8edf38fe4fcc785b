#pragma once
// The rows of a face of many sub-patches (an irregular face's split), through a buffer of the
// whole lattice: each sub-patch writes the points it owns into it, then the mask points fill
// the gaps, and the rows go out in order. FaceEmitter gives the same rows one patch's run at a
// time through fd_row, whose set-up and short loops cost more than the samples themselves on
// the small patches near an extraordinary vertex. Here:
// - a sub-patch of more than kMaxEvaluatedPatchSize quads a side is forward-differenced as
//   FaceEmitter does it, its runs of 9 samples or more four rows at a time by fd_four_rows;
// - a smaller one is evaluated at its points from the B-spline basis (small_patch.h), which
//   costs less than setting up its forward differences, and differs from them by rounding.
//
// Every lattice point comes from the patch FaceEmitter takes it from (the first, in (i0, j0)
// order, that covers it), and fd_four_rows gives fd_row's bits, so the forward-differenced
// samples are FaceEmitter's to the bit; any band of rows gives the whole face's bits.
//
// The buffer is a fixed one, for lattices of up to kMaxSize quads a side (52 KiB): the
// tessellator's memory stays the same whatever the depth. Larger faces are left to
// FaceEmitter, whose patches are then large enough to make long runs.
#include <cstdint>
#include <vector>

#include "tess/face_plan.h"
#include "tess/row_kernel.h"
#include "tess/small_patch.h"

namespace fdtess {

class LatticeEmitter {
 public:
  static constexpr int kMaxSize = 32;  // and so a row's points fit one 64-bit mask

  explicit LatticeEmitter(bool normals) : normals_(normals) {}

  // Whether emit() takes the face of this plan.
  static bool takes(const FacePlan& plan) { return plan.size <= kMaxSize; }

  // Rows [row_begin, row_end) of a face that takes() takes, each handed to
  // out.row(j, positions, normals, unit_normals) in order (samples 0 .. size; normals null
  // without normals; unit_normals as SampleSpan's). Throws std::logic_error if the plan leaves
  // a lattice point of those rows uncovered.
  template <class Out>
  void emit(const FacePlan& plan, int row_begin, int row_end, Out& out) {
    fill(plan, row_begin, row_end);
    for (int j = row_begin; j < row_end; ++j)
      out.row(j, position_row(j), normals_ ? normal_row(j) : nullptr, unit_[j]);
  }

 private:
  // Writes rows [row_begin, row_end) of the lattice into the buffer.
  void fill(const FacePlan& plan, int row_begin, int row_end);
  // Writes the rows of `patch` in [row_begin, row_end) that no patch before it covers.
  void place_patch(const PlacedPatch& patch, int row_begin, int row_end);
  int claim(const PlacedPatch& patch, int j);
  void evaluate_patch(const PlacedPatch& patch, int row_begin, int row_end);
  void flush_group(const PlacedPatch& patch, int first_row, int held, int start);
  void place_points(const FacePlan& plan, int row_begin, int row_end);

  Vec3r* position_row(int j) { return positions_.data() + static_cast<std::size_t>(j) * stride_; }
  Vec3r* normal_row(int j) { return normal_buffer_.data() + static_cast<std::size_t>(j) * stride_; }

  bool normals_;
  int stride_ = 0;  // the face's row length in the buffers: size + 1, and the kernels' slack
  std::vector<Vec3r> positions_, normal_buffer_;  // allocated on first use
  // Per row: the first point no patch so far covers, the points covered (bit i), and
  // SampleSpan's unit_normals.
  int cursor_[kMaxSize + 1];
  std::uint64_t covered_[kMaxSize + 1];
  bool unit_[kMaxSize + 1];
  std::vector<const PlacedPatch*> order_;
  RowStarts starts_;
  RowDifferences group_[4];  // consecutive rows of one patch, waiting for fd_four_rows
};

}  // namespace fdtess
