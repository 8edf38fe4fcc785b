// Forward differencing against direct evaluation of the same bicubic B-spline, at the deepest
// supported depth, where the accumulated rounding is largest.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <random>

#include "tess/face_emitter.h"
#include "tess/row_kernel.h"

namespace fdtess::testing {
namespace {

using Basis = std::array<long double, 4>;

// Uniform cubic B-spline basis and its derivative at t, in long double.
Basis bspline_basis(long double t) {
  const long double s = 1 - t;
  return {s * s * s / 6, (3 * t * t * t - 6 * t * t + 4) / 6, (-3 * t * t * t + 3 * t * t + 3 * t + 1) / 6,
          t * t * t / 6};
}
Basis bspline_derivative(long double t) {
  return {-(1 - t) * (1 - t) / 2, (3 * t * t - 4 * t) / 2, (-3 * t * t + 2 * t + 1) / 2, t * t / 2};
}

struct DirectComparison {
  const ControlGrid& grid;
  int size;
  std::vector<Basis> b, db;  // basis at every lattice coordinate
  double max_position_error = 0, max_normal_angle = 0;
  std::size_t samples = 0;

  DirectComparison(const ControlGrid& g, int n) : grid(g), size(n) {
    for (int k = 0; k <= n; ++k) {
      b.push_back(bspline_basis(static_cast<long double>(k) / n));
      db.push_back(bspline_derivative(static_cast<long double>(k) / n));
    }
  }
  void sample(int i, int j, const Vec3r& p, const Vec3r& du, const Vec3r& dv) {
    check(i, j, p, normalized(cross(du, dv)));
  }
  void check(int i, int j, const Vec3r& p, const Vec3r& n_fd) {
    ++samples;
    // Every 8th row and the last, in full: the error grows towards the last row and column.
    if (j % 8 != 0 && j != size) return;
    long double ex[3] = {0, 0, 0}, eu[3] = {0, 0, 0}, ev[3] = {0, 0, 0};
    for (int bb = 0; bb < 4; ++bb) {
      for (int a = 0; a < 4; ++a) {
        const Vec3r& q = grid[4 * bb + a];
        const long double w = b[i][a] * b[j][bb], wu = db[i][a] * b[j][bb], wv = b[i][a] * db[j][bb];
        const long double c[3] = {q.x, q.y, q.z};
        for (int k = 0; k < 3; ++k) {
          ex[k] += w * c[k];
          eu[k] += wu * c[k];
          ev[k] += wv * c[k];
        }
      }
    }
    const Vec3r d{p.x - static_cast<double>(ex[0]), p.y - static_cast<double>(ex[1]), p.z - static_cast<double>(ex[2])};
    max_position_error = std::max(max_position_error, std::sqrt(dot(d, d)));
    const Vec3r n_direct = normalized(cross({static_cast<double>(eu[0]), static_cast<double>(eu[1]), static_cast<double>(eu[2])},
                                            {static_cast<double>(ev[0]), static_cast<double>(ev[1]), static_cast<double>(ev[2])}));
    const Vec3r c = cross(n_fd, n_direct);
    max_normal_angle = std::max(max_normal_angle, std::atan2(std::sqrt(dot(c, c)), dot(n_fd, n_direct)));
  }
  void point(int, int, const LimitSample&) { ADD_FAILURE() << "a regular patch has no mask points"; }
  void end_row(int) {}
};

// The production path: each patch's part of a row as one run of the SIMD row kernel, with the
// row starts themselves forward-differenced from row to row (face_emitter.h).
struct DirectComparisonOfRuns : DirectComparison {
  using DirectComparison::DirectComparison;
  std::vector<Vec3r> p, n;
  void run(int i, int j, const RowDifferences& d, int skip, int count) {
    p.resize(count + kRowKernelSlack);
    n.resize(count + kRowKernelSlack);
    fd_row(d, skip, count, p.data(), n.data());
    for (int k = 0; k < count; ++k) check(i + k, j, p[k], n[k]);
  }
};

template <class Comparison>
void expect_exact_at_depth_12_far_from_the_origin(const char* path) {
  // A bumpy patch of unit size placed 1000 units from the origin: FD error scales with the
  // coordinates' magnitude, so this is harder than a patch at the origin.
  ControlGrid grid;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> bump(-0.3, 0.3);
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a) grid[4 * b + a] = {1000.0 + a + bump(rng), -1000.0 + b + bump(rng), 1000.0 + bump(rng)};

  constexpr int kDepth = kMaxDepth;
  FacePlan plan;
  plan.size = 1 << kDepth;
  plan.patches.push_back({0, 0, plan.size, grid});
  Comparison direct(grid, plan.size);
  FaceEmitter<double> emitter(/*derivatives=*/true);
  emitter.emit(plan, direct);

  const double diagonal = std::sqrt(3.0 * 3.0 * 2 + 0.6 * 0.6);  // the patch's extent
  std::cout << "  " << path << ", depth " << kDepth << ": " << direct.samples << " samples, max position error "
            << direct.max_position_error / diagonal << " x patch size, max normal angle "
            << direct.max_normal_angle << " rad\n";
  EXPECT_EQ(direct.samples, static_cast<std::size_t>((plan.size + 1) * (plan.size + 1)));
  // The bound of forward_difference.h: steps * 2^-52 * |P| = 4096 * 2.2e-16 * 1000 ~ 1e-9.
  EXPECT_LE(direct.max_position_error, 1e-9 * 1000);
  EXPECT_LE(direct.max_position_error / diagonal, 1e-6);
  EXPECT_LE(direct.max_normal_angle, 1e-9);
}

TEST(ForwardDifference, StaysExactAtDepth12FarFromTheOrigin) {
  expect_exact_at_depth_12_far_from_the_origin<DirectComparison>("sample by sample");
}

TEST(ForwardDifference, RunsStayExactAtDepth12FarFromTheOrigin) {
  expect_exact_at_depth_12_far_from_the_origin<DirectComparisonOfRuns>("runs, row starts stepped in v");
}

}  // namespace
}  // namespace fdtess::testing
