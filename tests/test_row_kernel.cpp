// The SIMD row kernels against their plain scalar specification: the same bits, sample for
// sample (fd_four_rows against fd_row, row by row); and a face emitted through runs (row starts stepped along v) against the same face
// emitted sample by sample (row starts set up per row), equal to rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "face_plan_builders.h"
#include "tess/face_emitter.h"
#include "tess/row_kernel.h"
#include "tess/whole_patch_emitter.h"

namespace fdtess::testing {
namespace {

RowDifferences random_start(std::mt19937& rng) {
  // Magnitudes as a deep patch far from the origin has them: large f, tiny high differences.
  const CubicFd<double> position{random_vec(rng, 1e3), random_vec(rng, 1e-2), random_vec(rng, 1e-5),
                                  random_vec(rng, 1e-8)};
  const QuadraticFd<double> du{random_vec(rng, 1.0), random_vec(rng, 1e-3), random_vec(rng, 1e-6)};
  const CubicFd<double> dv{random_vec(rng, 1.0), random_vec(rng, 1e-3), random_vec(rng, 1e-6), random_vec(rng, 1e-9)};
  return RowDifferences::from(position, du, dv);
}

bool same_lanes(const Lane4& a, const Lane4& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_state(const RowDifferences& a, const RowDifferences& b, bool with_tangents) {
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(same_lanes(a.position[k], b.position[k])) << "position " << k;
  if (!with_tangents) return;
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(same_lanes(a.du[k], b.du[k])) << "du " << k;
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(same_lanes(a.dv[k], b.dv[k])) << "dv " << k;
}

TEST(RowKernel, GivesTheReferenceBitsWithAndWithoutNormals) {
  std::mt19937 rng(11);
  for (int count : {1, 2, 3, 7, 64, 65, 256, 4097}) {
    for (int skip : {0, 1, 3}) {
      for (bool with_normals : {true, false}) {
        const RowDifferences start = random_start(rng);
        RowDifferences fast, reference = start;
        std::vector<Vec3r> p_fast(count + kRowKernelSlack), n_fast(count + kRowKernelSlack);
        std::vector<Vec3r> p_ref(count + skip), n_ref(count + skip);
        fd_row(start, skip, count, p_fast.data(), with_normals ? n_fast.data() : nullptr, &fast);
        fd_row_reference(reference, count + skip, p_ref.data(), with_normals ? n_ref.data() : nullptr);
        int position_mismatches = 0, normal_mismatches = 0;
        for (int k = 0; k < count; ++k) {
          position_mismatches += !same_bits(p_fast[k], p_ref[skip + k]);
          if (with_normals) normal_mismatches += !same_bits(n_fast[k], n_ref[skip + k]);
        }
        EXPECT_EQ(position_mismatches, 0) << "count " << count << " skip " << skip;
        EXPECT_EQ(normal_mismatches, 0) << "count " << count << " skip " << skip;
        // The state left for the next run must match too: a row is cut into runs at span ends.
        expect_same_state(fast, reference, with_normals);
      }
    }
  }
}

TEST(RowKernel, GivesAZeroNormalWhereTheTangentsAreParallel) {
  RowDifferences d{};
  d.position[0] = {1, 2, 3, 0};
  d.du[0] = {1, 0, 0, 0};
  d.dv[0] = {2, 0, 0, 0};  // parallel to du: no normal
  Vec3r p[1 + kRowKernelSlack], n[1 + kRowKernelSlack];
  fd_row(d, 0, 1, p, n);
  EXPECT_TRUE(same_bits(n[0], Vec3r{0, 0, 0}));
  EXPECT_TRUE(same_bits(p[0], Vec3r{1, 2, 3}));
}

TEST(RowKernel, GivesAPositiveZeroNormalAtTheOneDegenerateSampleOfARow) {
  // du = (1, 0, 0) and dv = (0, k - 5, 0) at sample k: the normal is (0, 0, k - 5) / |k - 5|,
  // flipping at sample 5, where it is zero, with every bit clear (not -0).
  RowDifferences d{};
  d.du[0] = {1, 0, 0, 0};
  d.dv[0] = {0, -5, 0, 0};
  d.dv[1] = {0, 1, 0, 0};
  constexpr int kCount = 11;
  Vec3r p[kCount + kRowKernelSlack], n[kCount + kRowKernelSlack];
  fd_row(d, 0, kCount, p, n);
  for (int k = 0; k < kCount; ++k) {
    const Vec3r expected = k == 5 ? Vec3r{0, 0, 0} : Vec3r{0, 0, k < 5 ? -1.0 : 1.0};
    EXPECT_TRUE(same_bits(n[k], expected)) << "sample " << k << ": " << n[k].x << " " << n[k].y << " " << n[k].z;
  }
}

TEST(RowKernel, WritesNothingPastItsSlack) {
  std::mt19937 rng(5);
  RowDifferences d = random_start(rng);
  constexpr int kCount = 10;
  std::vector<Vec3r> p(kCount + kRowKernelSlack + 2, Vec3r{7, 7, 7}), n(p);
  fd_row(d, 0, kCount, p.data(), n.data());
  for (std::size_t k = kCount + kRowKernelSlack; k < p.size(); ++k) {
    EXPECT_TRUE(same_bits(p[k], Vec3r{7, 7, 7})) << k;
    EXPECT_TRUE(same_bits(n[k], Vec3r{7, 7, 7})) << k;
  }
}

// Four rows side by side against fd_row one row at a time: the same bits for every sample,
// with and without normals, including rows whose tangents are parallel at a sample (a zero
// normal in one lane among unit ones) and rows whose tangents are zero throughout.
// Each version fd_four_rows picks from is held to the same specification; a version this
// processor cannot run reports itself skipped.
class FourRowKernel : public ::testing::TestWithParam<FourRowVersion> {
 protected:
  void SetUp() override {
    if (!runs_here(GetParam())) GTEST_SKIP() << "this processor does not run this version";
  }
  bool four_rows(const RowDifferences* const rows[4], int count, Vec3r* const positions[4],
                 Vec3r* const* normals) const {
    return fd_four_rows(GetParam(), rows, count, positions, normals);
  }
};

INSTANTIATE_TEST_SUITE_P(Versions, FourRowKernel,
                         ::testing::Values(FourRowVersion::kTangentsInBlocks, FourRowVersion::kInRegisters),
                         [](const ::testing::TestParamInfo<FourRowVersion>& info) {
                           return info.param == FourRowVersion::kInRegisters ? "InRegisters" : "TangentsInBlocks";
                         });

TEST_P(FourRowKernel, GivesFdRowsBitsInEveryLane) {
  std::mt19937 rng(23);
  for (int count : {1, 2, 3, 5, 64, 65, 257}) {
    for (bool with_normals : {true, false}) {
      RowDifferences rows[4] = {random_start(rng), random_start(rng), random_start(rng), random_start(rng)};
      // Row 1: du = (1, 0, 0), dv = (0, k - 2, 0) at sample k, parallel at sample 2 only.
      rows[1].du[0] = {1, 0, 0, 0};
      rows[1].du[1] = rows[1].du[2] = {};
      rows[1].dv[0] = {0, -2, 0, 0};
      rows[1].dv[1] = {0, 1, 0, 0};
      rows[1].dv[2] = rows[1].dv[3] = {};
      // Row 3: no tangents at all.
      for (Lane4& x : rows[3].du) x = {};
      for (Lane4& x : rows[3].dv) x = {};
      std::vector<Vec3r> p4[4], n4[4], p1[4], n1[4];
      Vec3r* positions[4];
      Vec3r* normals[4];
      for (int r = 0; r < 4; ++r) {
        for (auto* v : {&p4[r], &n4[r], &p1[r], &n1[r]}) v->assign(count + kRowKernelSlack, Vec3r{7, 7, 7});
        positions[r] = p4[r].data();
        normals[r] = n4[r].data();
        fd_row(rows[r], 0, count, p1[r].data(), with_normals ? n1[r].data() : nullptr);
      }
      const RowDifferences* const starts[4] = {&rows[0], &rows[1], &rows[2], &rows[3]};
      EXPECT_FALSE(four_rows(starts, count, positions, with_normals ? normals : nullptr))
          << "row 3 has no normal at all, and without normals nothing is promised";
      for (int r = 0; r < 4; ++r) {
        int position_mismatches = 0, normal_mismatches = 0;
        for (int k = 0; k < count; ++k) {
          position_mismatches += !same_bits(p4[r][k], p1[r][k]);
          if (with_normals) normal_mismatches += !same_bits(n4[r][k], n1[r][k]);
        }
        EXPECT_EQ(position_mismatches, 0) << "row " << r << ", count " << count;
        EXPECT_EQ(normal_mismatches, 0) << "row " << r << ", count " << count;
      }
      if (with_normals) {
        if (count > 2) {
          EXPECT_TRUE(same_bits(n4[1][2], Vec3r{0, 0, 0})) << "the parallel sample";
        }
        EXPECT_TRUE(same_bits(n4[3][0], Vec3r{0, 0, 0})) << "the row without tangents";
      }
    }
  }
}

// Four rows' position and normal arrays of `size` elements each, filled with (7, 7, 7).
struct FourRowOutputs {
  std::vector<Vec3r> p[4], n[4];
  Vec3r* positions[4];
  Vec3r* normals[4];
  explicit FourRowOutputs(int size) {
    for (int r = 0; r < 4; ++r) {
      p[r].assign(size, Vec3r{7, 7, 7});
      n[r] = p[r];
      positions[r] = p[r].data();
      normals[r] = n[r].data();
    }
  }
};

// fd_four_rows promises unit normals (SampleSpan::unit_normals) exactly when every length was
// positive and finite.
TEST_P(FourRowKernel, PromisesUnitNormalsOnlyWhenEveryLengthIsPositiveAndFinite) {
  std::mt19937 rng(31);
  RowDifferences rows[4] = {random_start(rng), random_start(rng), random_start(rng), random_start(rng)};
  const RowDifferences* const starts[4] = {&rows[0], &rows[1], &rows[2], &rows[3]};
  constexpr int kCount = 17;
  FourRowOutputs out(kCount + kRowKernelSlack);
  Vec3r* const* positions = out.positions;
  Vec3r* const* normals = out.normals;
  EXPECT_TRUE(four_rows(starts, kCount, positions, normals)) << "random tangents";
  // One parallel sample in one row.
  RowDifferences parallel = rows[2];
  parallel.du[0] = {1, 0, 0, 0};
  parallel.du[1] = parallel.du[2] = {};
  parallel.dv[0] = {0, -9, 0, 0};
  parallel.dv[1] = {0, 1, 0, 0};
  parallel.dv[2] = parallel.dv[3] = {};
  const RowDifferences* const with_parallel[4] = {&rows[0], &rows[1], &parallel, &rows[3]};
  EXPECT_FALSE(four_rows(with_parallel, kCount, positions, normals)) << "a zero normal at sample 9";
  EXPECT_TRUE(four_rows(with_parallel, 9, positions, normals)) << "the samples before it";
  // Tangents so long that the squared length overflows: the normal is not unit.
  RowDifferences huge = rows[1];
  huge.du[0] = {1e160, 0, 0, 0};
  huge.dv[0] = {0, 1e160, 0, 0};
  const RowDifferences* const with_huge[4] = {&huge, &rows[1], &rows[2], &rows[3]};
  EXPECT_FALSE(four_rows(with_huge, 1, positions, normals)) << "an infinite length";
}

TEST_P(FourRowKernel, WritesNothingPastItsSlack) {
  std::mt19937 rng(6);
  RowDifferences rows[4] = {random_start(rng), random_start(rng), random_start(rng), random_start(rng)};
  const RowDifferences* const starts[4] = {&rows[0], &rows[1], &rows[2], &rows[3]};
  constexpr int kCount = 9;
  FourRowOutputs out(kCount + kRowKernelSlack + 2);
  std::vector<Vec3r>* p = out.p;
  std::vector<Vec3r>* n = out.n;
  four_rows(starts, kCount, out.positions, out.normals);
  for (int r = 0; r < 4; ++r)
    for (std::size_t k = kCount + kRowKernelSlack; k < p[r].size(); ++k) {
      EXPECT_TRUE(same_bits(p[r][k], Vec3r{7, 7, 7})) << "row " << r << ", " << k;
      EXPECT_TRUE(same_bits(n[r][k], Vec3r{7, 7, 7})) << "row " << r << ", " << k;
    }
}

// One step of a patch's row starts as row_kernel.h specifies it, member by member: d[0] +=
// d[1], d[1] += d[2], d[2] += d[3], the tangents only when `tangents`, and dv's d[3] (zero)
// not added.
void reference_step(RowStarts& s, bool tangents) {
  const auto add = [](Lane4& a, const Lane4& b) {
    a.x += b.x;
    a.y += b.y;
    a.z += b.z;
    a.w += b.w;
  };
  for (int k = 0; k < 3; ++k) {
    for (int m = 0; m < 4; ++m) add(s.d[k].position[m], s.d[k + 1].position[m]);
    if (!tangents) continue;
    for (int m = 0; m < 3; ++m) add(s.d[k].du[m], s.d[k + 1].du[m]);
    if (k < 2)
      for (int m = 0; m < 4; ++m) add(s.d[k].dv[m], s.d[k + 1].dv[m]);
  }
}

// The rows' starts stepped several rows at once, their members in registers, against the
// specification's one step at a time: the same bits for every row handed out and for the
// starts left behind, with and without tangents.
TEST(RowStarts, SteppedSeveralRowsAtOnceGiveTheBitsOfOneStepAtATime) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> coordinate(-10, 10);
  Vec3r grid[16];
  for (Vec3r& p : grid) p = {coordinate(rng), coordinate(rng), coordinate(rng)};
  for (bool tangents : {true, false}) {
    for (int count : {1, 2, 3, 4, 7}) {
      RowStarts together, alone;
      start_patch_rows(grid, 8, tangents, together);
      alone = together;
      RowDifferences rows[7];
      copy_and_step_rows(together, tangents, rows, count);
      for (int r = 0; r < count; ++r) {
        SCOPED_TRACE("row " + std::to_string(r) + " of " + std::to_string(count));
        expect_same_state(rows[r], alone.d[0], tangents);
        reference_step(alone, tangents);
      }
      for (int k = 0; k < 4; ++k) expect_same_state(together.d[k], alone.d[k], tangents);
      step_rows(together, tangents, count);
      for (int r = 0; r < count; ++r) reference_step(alone, tangents);
      for (int k = 0; k < 4; ++k) expect_same_state(together.d[k], alone.d[k], tangents);
    }
  }
}

// Records every sample of a face, through runs (the production path) or one by one.
template <bool kRuns>
struct Recorder {
  int size;
  std::vector<Vec3r> positions, normals;
  explicit Recorder(int n) : size(n), positions((n + 1) * (n + 1)), normals(positions.size()) {}
  void sample(int i, int j, const Vec3r& p, const Vec3r& du, const Vec3r& dv) {
    positions[j * (size + 1) + i] = p;
    normals[j * (size + 1) + i] = normalized(cross(du, dv));
  }
  void point(int, int, const LimitSample&) { ADD_FAILURE() << "a regular plan has no mask points"; }
  void end_row(int) {}
};
template <>
struct Recorder<true> : Recorder<false> {
  using Recorder<false>::Recorder;
  bool with_normals = true;
  void run(int i, int j, const RowDifferences& d, int skip, int count) {
    std::vector<Vec3r> p(count + kRowKernelSlack), n(count + kRowKernelSlack);
    fd_row(d, skip, count, p.data(), with_normals ? n.data() : nullptr);
    for (int k = 0; k < count; ++k) {
      positions[j * (size + 1) + i + k] = p[k];
      normals[j * (size + 1) + i + k] = n[k];
    }
  }
};

TEST(RowKernel, AFaceEmittedInRunsMatchesTheSameFaceSampleBySample) {
  // Four patches side by side and above each other, as the split loop places them, so that
  // runs start after a neighbour's shared border sample.
  std::mt19937 rng(3);
  FacePlan plan;
  plan.size = 64;
  for (int pj = 0; pj < 2; ++pj)
    for (int pi = 0; pi < 2; ++pi) {
      ControlGrid grid;
      for (auto& q : grid) q = random_vec(rng, 10.0);
      plan.patches.push_back({pi * 32, pj * 32, 32, grid});
    }
  Recorder<true> runs(plan.size);
  Recorder<false> samples(plan.size);
  FaceEmitter<double>(true).emit(plan, runs);
  FaceEmitter<double>(true).emit(plan, samples);
  // Both paths round differently (forward_difference.h's bound: steps * 2^-52 * |P|); with
  // control points of size 10 over 32 steps that is ~1e-13.
  double position_error = 0, normal_error = 0;
  for (std::size_t k = 0; k < runs.positions.size(); ++k) {
    const Vec3r dp = runs.positions[k] - samples.positions[k], dn = runs.normals[k] - samples.normals[k];
    position_error = std::max(position_error, std::sqrt(dot(dp, dp)));
    normal_error = std::max(normal_error, std::sqrt(dot(dn, dn)));
  }
  EXPECT_LE(position_error, 1e-12);
  EXPECT_LE(normal_error, 1e-10);
  EXPECT_GT(runs.positions.back().x * runs.positions.back().x, 0.0) << "the last sample was written";
}

// The rows of a whole-face patch, however the face is cut into bands of rows, recorded by
// RowRecorder (face_plan_builders.h): bit for bit the rows FaceEmitter gives (through fd_row),
// each once, in order.
TEST(WholePatchEmitter, GivesFaceEmittersRowsForEveryBand) {
  std::mt19937 rng(8);
  for (const int size : {1, 2, 4, 8, 32}) {
    FacePlan plan;
    plan.size = size;
    ControlGrid grid;
    for (auto& q : grid) q = random_vec(rng, 10.0);
    plan.patches.push_back({0, 0, size, grid});
    ASSERT_TRUE(is_whole_patch(plan));
    for (const bool with_normals : {true, false}) {
      Recorder<true> reference(size);
      reference.with_normals = with_normals;
      FaceEmitter<double>(with_normals).emit(plan, reference);
      FourRowBuffers buffers;
      WholePatchEmitter emitter(with_normals, buffers);
      for (int begin = 0; begin <= size; ++begin)
        for (int end = begin + 1; end <= size + 1; end += (size > 8 ? 7 : 1)) {
          RowRecorder rows(size);
          emitter.emit(plan.patches[0], begin, end, rows);
          std::vector<int> expected_rows;
          for (int j = begin; j < end; ++j) expected_rows.push_back(j);
          ASSERT_EQ(rows.rows, expected_rows) << "size " << size << ", rows " << begin << ".." << end;
          int mismatches = 0;
          for (int k = begin * (size + 1); k < end * (size + 1); ++k) {
            mismatches += !same_bits(rows.positions[k], reference.positions[k]);
            if (with_normals) mismatches += !same_bits(rows.normals[k], reference.normals[k]);
          }
          EXPECT_EQ(mismatches, 0) << "size " << size << ", rows " << begin << ".." << end
                                   << (with_normals ? "" : ", no normals");
        }
    }
  }
}

TEST(WholePatchEmitter, TakesOnlyPlansOfOnePatchOverTheWholeFace) {
  FacePlan plan;
  plan.size = 8;
  plan.patches.push_back({0, 0, 8, ControlGrid{}});
  EXPECT_TRUE(is_whole_patch(plan));
  plan.patches[0].size = 4;
  EXPECT_FALSE(is_whole_patch(plan)) << "a quarter of the face";
  plan.patches[0].size = 8;
  plan.points.push_back({8, 8, LimitSample{}});
  EXPECT_FALSE(is_whole_patch(plan)) << "a mask point";
  plan.points.clear();
  plan.patches.push_back({0, 0, 8, ControlGrid{}});
  EXPECT_FALSE(is_whole_patch(plan)) << "two patches";
  plan.patches.pop_back();
  EXPECT_TRUE(WholePatchEmitter::takes(plan));
  plan.size = plan.patches[0].size = WholePatchEmitter::kMaxSamples;
  EXPECT_TRUE(is_whole_patch(plan));
  EXPECT_FALSE(WholePatchEmitter::takes(plan)) << "rows longer than the buffer's";
}

}  // namespace
}  // namespace fdtess::testing
