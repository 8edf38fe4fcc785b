#pragma once
// FaceEmitter's output: four row buffers, row j in slot j % 4, each row handed on whole at its
// end_row, as out.row(j, positions, normals, unit_normals) of the row emitters (RowsToSink).
// Four slots let FaceEmitter forward-difference a long sub-patch four rows at a time
// (fd_four_rows) into the rows ahead while the first goes out; its other runs, points and
// evaluated rows go into their own row's slot.
//
// Writes come out of row order, so none may spill over its end: fd_row and fd_four_rows store
// one element past a run (kRowKernelSlack), and that element, which may already hold a
// neighbour's sample, is put back after each run.
//
// The buffers are WholePatchEmitter's (four_row_buffers.h), for rows of every depth.
#include <algorithm>

#include "tess/face_plan.h"
#include "tess/four_row_buffers.h"
#include "tess/row_kernel.h"

namespace fdtess {

template <class Rows>
class RowSlots {
 public:
  RowSlots(FourRowBuffers& buffers, bool normals, Rows& rows) : buffers_(buffers), normals_(normals), rows_(rows) {}

  void point(int i, int j, const LimitSample& s) {
    position_row(j)[i] = s.position;
    if (normals_) normal_row(j)[i] = s.normal;
  }
  // Samples i .. i+count-1 of row j, evaluated.
  void points(int i, int j, const Vec3r* positions, const Vec3r* normals, int count) {
    std::copy(positions, positions + count, position_row(j) + i);
    if (normals_) std::copy(normals, normals + count, normal_row(j) + i);
  }
  // Samples i .. i+count-1 of row j, forward-differenced from d's sample `skip` on.
  void run(int i, int j, const RowDifferences& d, int skip, int count) {
    Vec3r* p = position_row(j) + i;
    Vec3r* n = normals_ ? normal_row(j) + i : nullptr;
    const Kept kept(p, n, count);
    fd_row(d, skip, count, p, n);
    kept.restore(p, n, count);
  }
  // Samples i .. i+count-1 of rows j .. j+3, forward-differenced from each of rows[r]'s
  // current sample.
  void four_runs(int i, int j, const RowDifferences* const rows[4], int count) {
    Vec3r* p[4];
    Vec3r* n[4];
    Kept kept[4];
    for (int r = 0; r < 4; ++r) {
      p[r] = position_row(j + r) + i;
      n[r] = normals_ ? normal_row(j + r) + i : nullptr;
      kept[r] = Kept(p[r], n[r], count);
    }
    fd_four_rows(rows, count, p, normals_ ? n : nullptr);
    for (int r = 0; r < 4; ++r) kept[r].restore(p[r], n[r], count);
  }
  // The row's normals make no promise of unit length: its mask points' and evaluated samples'
  // normals are not checked.
  void end_row(int j) { rows_.row(j, position_row(j), normals_ ? normal_row(j) : nullptr, false); }

 private:
  // The element after a run, which the kernels' last store overwrites.
  struct Kept {
    Vec3r position, normal;
    Kept() = default;
    Kept(const Vec3r* p, const Vec3r* n, int count) : position(p[count]), normal(n ? n[count] : Vec3r{}) {}
    void restore(Vec3r* p, Vec3r* n, int count) const {
      p[count] = position;
      if (n) n[count] = normal;
    }
  };

  Vec3r* position_row(int j) { return buffers_.positions(j & 3); }
  Vec3r* normal_row(int j) { return buffers_.normals(j & 3); }

  FourRowBuffers& buffers_;
  bool normals_;
  Rows& rows_;
};

}  // namespace fdtess
