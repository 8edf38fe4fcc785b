// The SIMD row kernel against its plain scalar specification: the same bits, sample for
// sample; and a face emitted through runs (row starts stepped along v) against the same face
// emitted sample by sample (row starts set up per row), equal to rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "tess/face_emitter.h"
#include "tess/row_kernel.h"

namespace fdtess::testing {
namespace {

bool same_bits(const Vec3r& a, const Vec3r& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Vec3r random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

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
  void run(int i, int j, const RowDifferences& d, int skip, int count) {
    std::vector<Vec3r> p(count + kRowKernelSlack), n(count + kRowKernelSlack);
    fd_row(d, skip, count, p.data(), n.data());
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

}  // namespace
}  // namespace fdtess::testing
