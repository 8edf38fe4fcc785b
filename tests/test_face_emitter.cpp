// FaceEmitter four rows at a time (through RowSlots, row_slots.h) against FaceEmitter one row at
// a time, its specification: on plans laid out as the split loop lays out a face with two
// extraordinary corners and a face along a crease (sub-patches of every size sharing borders,
// mask points, and points where a patch already is), the same bits at every lattice point,
// every row once and in order, for every band of rows, with and without normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "face_plan_builders.h"
#include "tess/face_emitter.h"
#include "tess/row_slots.h"

namespace fdtess::testing {
namespace {

// The split of a face whose bottom edge is a crease: each block along it keeps its two upper
// children as patches and splits the two lower ones, down to quads whose corners are mask
// points, so a row near the edge crosses hundreds of small patches at high depths.
void split_along_bottom(int bi, int size, std::mt19937& rng, FacePlan& plan) {
  if (size == 1) {
    for (int dj = 0; dj <= 1; ++dj)
      for (int di = 0; di <= 1; ++di) plan.points.push_back({bi + di, dj, random_point(rng)});
    return;
  }
  const int h = size / 2;
  plan.patches.push_back({bi, h, h, random_grid(rng)});
  plan.patches.push_back({bi + h, h, h, random_grid(rng)});
  split_along_bottom(bi, h, rng, plan);
  split_along_bottom(bi + h, h, rng, plan);
}

FacePlan crease_plan(int size, std::mt19937& rng) {
  FacePlan plan;
  plan.size = size;
  split_along_bottom(0, size, rng, plan);
  std::stable_sort(plan.points.begin(), plan.points.end(),
                   [](const PlacedPoint& a, const PlacedPoint& b) { return a.j < b.j || (a.j == b.j && a.i < b.i); });
  return plan;
}

// RowSlots, counting the four-row runs it was given.
struct CountingSlots {
  RowSlots<RowRecorder>& slots;
  int four_runs_given = 0;
  void point(int i, int j, const LimitSample& s) { slots.point(i, j, s); }
  void points(int i, int j, const Vec3r* p, const Vec3r* n, int count) { slots.points(i, j, p, n, count); }
  void run(int i, int j, const RowDifferences& d, int skip, int count) { slots.run(i, j, d, skip, count); }
  void four_runs(int i, int j, const RowDifferences* const rows[4], int count) {
    ++four_runs_given;
    slots.four_runs(i, j, rows, count);
  }
  void end_row(int j) { slots.end_row(j); }
};

// Lattice point mismatches between rows [begin, end) of `rows` and of `reference`.
int mismatches(const RowRecorder& rows, const LatticeRecorder& reference, int begin, int end, bool with_normals) {
  int count = 0;
  for (int k = begin * rows.length; k < end * rows.length; ++k) {
    count += !same_bits(rows.positions[k], reference.positions[k]);
    if (with_normals) count += !same_bits(rows.normals[k], reference.normals[k]);
  }
  return count;
}

void expect_rows_of_one_row_at_a_time(const FacePlan& plan, const char* what) {
  const int size = plan.size;
  for (const bool with_normals : {true, false}) {
    LatticeRecorder reference(size);
    reference.with_normals = with_normals;
    FaceEmitter<double>(with_normals).emit(plan, reference);
    ASSERT_EQ(std::count(reference.given.begin(), reference.given.end(), 1), (size + 1) * (size + 1)) << what;
    FourRowBuffers buffers;
    FaceEmitter<double> emitter(with_normals);
    const int step = size > 16 ? 7 : 1;
    for (int begin = 0; begin <= size; begin += step)
      for (int end = begin + 1; end <= size + 1; end += step) {
        RowRecorder rows(size);
        RowSlots<RowRecorder> slots(buffers, with_normals, rows);
        CountingSlots counting{slots};
        emitter.emit(plan, counting, begin, end);
        std::vector<int> expected_rows;
        for (int j = begin; j < end; ++j) expected_rows.push_back(j);
        ASSERT_EQ(rows.rows, expected_rows) << what << " size " << size << ", rows " << begin << ".." << end;
        EXPECT_EQ(mismatches(rows, reference, begin, end, with_normals), 0)
            << what << " size " << size << ", rows " << begin << ".." << end << (with_normals ? "" : ", no normals");
        if (begin == 0 && end == size + 1) {
          EXPECT_GT(counting.four_runs_given, 0) << what << " size " << size << ": no four rows at a time";
        }
      }
  }
}

TEST(FaceEmitter, FourRowsAtATimeGiveTheBitsOfOneRowAtATime) {
  std::mt19937 rng(8);
  for (const int size : {16, 64, 128}) {
    FacePlan corners = two_corner_plan(size, rng);
    // A point where a patch is: the patch's sample wins.
    corners.points.push_back({size / 2, 0, random_point(rng)});
    std::stable_sort(corners.points.begin(), corners.points.end(),
                     [](const PlacedPoint& a, const PlacedPoint& b) { return a.j < b.j || (a.j == b.j && a.i < b.i); });
    expect_rows_of_one_row_at_a_time(corners, "two corners,");
    expect_rows_of_one_row_at_a_time(crease_plan(size, rng), "a crease,");
  }
}

TEST(FourRowBuffers, HoldRowsOfTheDeepestLattice) {
  EXPECT_EQ(FourRowBuffers::kMaxSamples, (1 << kMaxDepth) + 1);
  FourRowBuffers buffers;
  // Every row and its slack element can be written and read back.
  for (int r = 0; r < 4; ++r) {
    buffers.positions(r)[FourRowBuffers::kStride - 1] = {1.0 * r, 2, 3};
    buffers.normals(r)[FourRowBuffers::kStride - 1] = {0, 0, 1.0 * r};
  }
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(buffers.positions(r)[FourRowBuffers::kStride - 1].x, 1.0 * r);
    EXPECT_EQ(buffers.normals(r)[FourRowBuffers::kStride - 1].z, 1.0 * r);
  }
}

}  // namespace
}  // namespace fdtess::testing
