// LatticeEmitter against FaceEmitter, the row-by-row specification: on plans laid out as the
// split loop lays out a face with two extraordinary corners (sub-patches of every size sharing
// borders, mask points at the corners, and points where a patch already is), the same
// samples, each lattice point once, for every band of rows, with and without normals: to the
// bit from the forward-differenced patches and the points, to rounding from the small patches
// it evaluates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "face_plan_builders.h"
#include "tess/face_emitter.h"
#include "tess/lattice_emitter.h"
#include "tess/small_patch.h"

namespace fdtess::testing {
namespace {

// The size of the patch FaceEmitter takes lattice point (i, j) from: the first in (i0, j0)
// order that covers it; 0 for a mask point.
int owner_size(const FacePlan& plan, int i, int j) {
  const PlacedPatch* owner = nullptr;
  for (const PlacedPatch& p : plan.patches) {
    if (i < p.i0 || i > p.i0 + p.size || j < p.j0 || j > p.j0 + p.size) continue;
    if (!owner || p.i0 < owner->i0 || (p.i0 == owner->i0 && p.j0 < owner->j0)) owner = &p;
  }
  return owner ? owner->size : 0;
}

double distance(const Vec3r& a, const Vec3r& b) { return std::sqrt(dot(a - b, a - b)); }

TEST(LatticeEmitter, GivesFaceEmittersSamplesForEveryBand) {
  // Bit for bit from the points, the forward-differenced patches and the patches of at most
  // kMaxStatelessPatchSize quads a side, which both emitters evaluate; to rounding from the
  // larger patches of at most kMaxEvaluatedPatchSize, which only the lattice buffer evaluates;
  // and in every band of rows, the bits of the whole face.
  std::mt19937 rng(21);
  for (const int size : {2, 4, 8, 16, 32}) {
    FacePlan plan = two_corner_plan(size, rng);
    // A point where a patch is, and a second point at a mask point's place: the patch's sample
    // and the first point win.
    plan.points.push_back({size / 2, 0, random_point(rng)});
    plan.points.push_back({size, size, random_point(rng)});
    std::stable_sort(plan.points.begin(), plan.points.end(),
                     [](const PlacedPoint& a, const PlacedPoint& b) { return a.j < b.j || (a.j == b.j && a.i < b.i); });
    for (const bool with_normals : {true, false}) {
      LatticeRecorder reference(size);
      reference.with_normals = with_normals;
      FaceEmitter<double>(with_normals).emit(plan, reference);
      ASSERT_EQ(std::count(reference.given.begin(), reference.given.end(), 1), (size + 1) * (size + 1));
      LatticeEmitter emitter(with_normals);
      RowRecorder whole(size);
      emitter.emit(plan, 0, size + 1, whole);
      int mismatches = 0, evaluated = 0, both_evaluated = 0;
      double position_error = 0, normal_error = 0;
      for (int j = 0; j <= size; ++j)
        for (int i = 0; i <= size; ++i) {
          const int k = j * (size + 1) + i;
          const int owner = owner_size(plan, i, j);
          if (owner <= kMaxStatelessPatchSize || owner > kMaxEvaluatedPatchSize) {
            both_evaluated += owner > 0 && owner <= kMaxStatelessPatchSize;
            mismatches += !same_bits(whole.positions[k], reference.positions[k]);
            if (with_normals) mismatches += !same_bits(whole.normals[k], reference.normals[k]);
            continue;
          }
          ++evaluated;
          position_error = std::max(position_error, distance(whole.positions[k], reference.positions[k]));
          if (with_normals) normal_error = std::max(normal_error, distance(whole.normals[k], reference.normals[k]));
        }
      EXPECT_EQ(mismatches, 0) << "size " << size << (with_normals ? "" : ", no normals");
      EXPECT_GT(both_evaluated, 0) << "size " << size << ": no lattice point is a patch's that both evaluate";
      if (size >= 8) {
        EXPECT_GT(evaluated, 0) << "size " << size << ": no patch of 4 quads a side";
      }
      EXPECT_LE(position_error, 1e-12) << "size " << size;  // control points of size 10
      EXPECT_LE(normal_error, 1e-12) << "size " << size;
      const int step = size > 8 ? 5 : 1;
      for (int begin = 0; begin <= size; begin += step)
        for (int end = begin + 1; end <= size + 1; end += step) {
          RowRecorder rows(size);
          emitter.emit(plan, begin, end, rows);
          std::vector<int> expected_rows;
          for (int j = begin; j < end; ++j) expected_rows.push_back(j);
          ASSERT_EQ(rows.rows, expected_rows) << "size " << size << ", rows " << begin << ".." << end;
          int band_mismatches = 0;
          for (int k = begin * (size + 1); k < end * (size + 1); ++k) {
            band_mismatches += !same_bits(rows.positions[k], whole.positions[k]);
            if (with_normals) band_mismatches += !same_bits(rows.normals[k], whole.normals[k]);
          }
          EXPECT_EQ(band_mismatches, 0) << "size " << size << ", rows " << begin << ".." << end
                                        << (with_normals ? "" : ", no normals");
        }
    }
  }
}

TEST(LatticeEmitter, RefusesAPlanThatLeavesALatticePointUncovered) {
  std::mt19937 rng(5);
  FacePlan plan = two_corner_plan(8, rng);
  plan.points.erase(plan.points.begin());  // the extraordinary corner (0, 0)
  struct Discard {
    void row(int, const Vec3r*, const Vec3r*, bool) {}
  } out;
  LatticeEmitter emitter(true);
  EXPECT_THROW(emitter.emit(plan, 0, 9, out), std::logic_error);
  EXPECT_NO_THROW(emitter.emit(plan, 1, 9, out)) << "the corner's row is not asked for";
}

TEST(LatticeEmitter, TakesFacesOfUpTo32QuadsASide) {
  FacePlan plan;
  plan.size = LatticeEmitter::kMaxSize;
  EXPECT_TRUE(LatticeEmitter::takes(plan));
  plan.size *= 2;
  EXPECT_FALSE(LatticeEmitter::takes(plan));
}

}  // namespace
}  // namespace fdtess::testing
