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

#include "tess/face_emitter.h"
#include "tess/lattice_emitter.h"
#include "tess/small_patch.h"

namespace fdtess::testing {
namespace {

Vec3r random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

bool same_bits(const Vec3r& a, const Vec3r& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

ControlGrid random_grid(std::mt19937& rng) {
  ControlGrid grid;
  for (auto& q : grid) q = random_vec(rng, 10.0);
  return grid;
}

LimitSample random_point(std::mt19937& rng) {
  LimitSample s;
  s.position = random_vec(rng, 10.0);
  s.normal = normalized(random_vec(rng, 1.0));
  return s;
}

// The chain of splits toward the corner (ci, cj) of the block of `size` at (bi, bj): the three
// children away from the corner become patches, down to one quad, whose four corners are mask
// points (two of them on patches' borders, where the patches' samples win).
void split_toward(int bi, int bj, int size, int ci, int cj, std::mt19937& rng, FacePlan& plan) {
  if (size == 1) {
    for (int dj = 0; dj <= 1; ++dj)
      for (int di = 0; di <= 1; ++di) plan.points.push_back({bi + di, bj + dj, random_point(rng)});
    return;
  }
  const int h = size / 2;
  int next_i = bi, next_j = bj;
  for (int k = 0; k < 4; ++k) {
    const int i = bi + (k & 1) * h, j = bj + (k >> 1) * h;
    const bool at_corner = ci >= i && ci <= i + h && cj >= j && cj <= j + h;
    if (at_corner) {
      next_i = i;
      next_j = j;
    } else {
      plan.patches.push_back({i, j, h, random_grid(rng)});
    }
  }
  split_toward(next_i, next_j, h, ci, cj, rng, plan);
}

// A face of `size` quads a side with extraordinary corners 0 and 2, as a triangle's quads have.
FacePlan two_corner_plan(int size, std::mt19937& rng) {
  FacePlan plan;
  plan.size = size;
  const int h = size / 2;
  plan.patches.push_back({h, 0, h, random_grid(rng)});
  plan.patches.push_back({0, h, h, random_grid(rng)});
  split_toward(0, 0, h, 0, 0, rng, plan);
  split_toward(h, h, h, size, size, rng, plan);
  std::sort(plan.points.begin(), plan.points.end(),
            [](const PlacedPoint& a, const PlacedPoint& b) { return a.j < b.j || (a.j == b.j && a.i < b.i); });
  return plan;
}

// The face's lattice as FaceEmitter's runs and points give it, and how often each was given.
struct LatticeRecorder {
  int length;
  bool with_normals = true;
  std::vector<Vec3r> positions, normals;
  std::vector<int> given;
  explicit LatticeRecorder(int size)
      : length(size + 1), positions(length * length), normals(positions.size()), given(positions.size()) {}
  void run(int i, int j, const RowDifferences& d, int skip, int count) {
    std::vector<Vec3r> p(count + kRowKernelSlack), n(count + kRowKernelSlack);
    fd_row(d, skip, count, p.data(), with_normals ? n.data() : nullptr);
    for (int k = 0; k < count; ++k) put(i + k, j, p[k], n[k]);
  }
  void sample(int, int, const Vec3r&, const Vec3r&, const Vec3r&) { ADD_FAILURE() << "runs give every sample"; }
  void point(int i, int j, const LimitSample& s) { put(i, j, s.position, s.normal); }
  void end_row(int) {}
  void put(int i, int j, const Vec3r& p, const Vec3r& n) {
    const int k = j * length + i;
    positions[k] = p;
    normals[k] = n;
    ++given[k];
  }
};

// LatticeEmitter's rows, and the order they came in.
struct RowRecorder {
  int length;
  std::vector<Vec3r> positions, normals;
  std::vector<int> rows;
  explicit RowRecorder(int size) : length(size + 1), positions(length * length), normals(positions.size()) {}
  void row(int j, const Vec3r* p, const Vec3r* n, bool unit_normals) {
    rows.push_back(j);
    for (int k = 0; k < length; ++k) {
      positions[j * length + k] = p[k];
      if (n) normals[j * length + k] = n[k];
      if (unit_normals) {
        EXPECT_GT(dot(n[k], n[k]), 0.5) << "row " << j << " promised unit normals";
      }
    }
  }
};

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
