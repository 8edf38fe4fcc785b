#pragma once
// The rows of a face that is one whole bicubic patch (every interior regular face), four rows
// at a time by fd_four_rows. FaceEmitter gives the same rows one at a time, through fd_row;
// here the rows' start differences are stepped exactly as FaceEmitter steps them, so the
// samples are FaceEmitter's to the bit, for any band of rows.
//
// Three of the four rows wait in a buffer while the first goes out, so the buffer is a fixed
// one (four_row_buffers.h), for rows of every depth up to kMaxDepth: the tessellator's memory
// stays the same whatever the depth.
#include <algorithm>
#include <cstddef>
#include <stdexcept>

#include "tess/face_plan.h"
#include "tess/four_row_buffers.h"
#include "tess/row_kernel.h"

namespace fdtess {

class WholePatchEmitter {
 public:
  static constexpr int kMaxSamples = FourRowBuffers::kMaxSamples;

  WholePatchEmitter(bool normals, FourRowBuffers& buffers) : normals_(normals), buffers_(buffers) {}

  // Whether emit() takes the face of this plan.
  static bool takes(const FacePlan& plan) { return is_whole_patch(plan) && plan.size < kMaxSamples; }

  // Rows [row_begin, row_end) of `patch`, the whole-face patch of a plan that takes() takes,
  // each handed to out.row(j, positions, normals, unit_normals) in order (samples 0 .. size;
  // normals null without normals; unit_normals as SampleSpan's).
  // Rows before row_begin are stepped through, not computed.
  template <class Out>
  void emit(const PlacedPatch& patch, int row_begin, int row_end, Out& out);

 private:
  // Runs the rows held in rows_[0 .. held), of `length` samples, and hands them on.
  template <class Out>
  void flush(int first_row, int held, int length, Out& out);

  bool normals_;
  FourRowBuffers& buffers_;
  RowDifferences rows_[4];
  RowStarts starts_;
};

template <class Out>
void WholePatchEmitter::emit(const PlacedPatch& patch, int row_begin, int row_end, Out& out) {
  const int n = patch.size;
  if (n + 1 > kMaxSamples) throw std::logic_error("a row too long for the four-row buffer");
  start_patch_rows(patch.grid.data(), n, normals_, starts_);
  if (const int skipped = std::min(row_begin, n); skipped > 0) step_rows(starts_, normals_, skipped);
  for (int first = row_begin; first < row_end; first += 4) {
    const int held = std::min(4, row_end - first);
    // After the last row the step is wasted, but harmless: starts_ is set up afresh per patch.
    copy_and_step_rows(starts_, normals_, rows_, held);
    flush(first, held, n + 1, out);
  }
}

template <class Out>
void WholePatchEmitter::flush(int first_row, int held, int length, Out& out) {
  Vec3r* positions[4];
  Vec3r* normals[4];
  for (int r = 0; r < 4; ++r) {
    positions[r] = buffers_.positions(r);
    normals[r] = normals_ ? buffers_.normals(r) : nullptr;
  }
  bool unit = false;  // the rows left over for fd_row make no promise
  if (held == 4) {
    const RowDifferences* const rows[4] = {&rows_[0], &rows_[1], &rows_[2], &rows_[3]};
    unit = fd_four_rows(rows, length, positions, normals_ ? normals : nullptr);
  } else {
    for (int r = 0; r < held; ++r) fd_row(rows_[r], 0, length, positions[r], normals[r]);
  }
  for (int r = 0; r < held; ++r) out.row(first_row + r, positions[r], normals[r], unit);
}

}  // namespace fdtess
