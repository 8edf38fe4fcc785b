// The paper's Table 1: additions per quad when forward differencing the 16 regular patches of
// the 4x4 torus, positions only, loop-index and set-up operations excluded.
//
// Per patch of N = 2^r quads per side, the inner loop takes N steps of 3 vector additions for
// each of the N+1 rows and the outer loop N steps of 3 additions for each of the 4 columns:
// (3 N (N+1) + 12 N) / N^2 additions per quad, which rounds to 3 from depth 5 on.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "tess/face_emitter.h"
#include "tess/gather.h"
#include "tess_test_support.h"

namespace fdtess::testing {
namespace {

// A double that counts its compound additions. forward_difference.h computes start values
// with binary operators (set-up) and steps with `+=` only, so the count is the stepping work.
struct CountingScalar {
  double value = 0;
  static inline long long additions = 0;

  CountingScalar() = default;
  explicit CountingScalar(double v) : value(v) {}
  CountingScalar& operator+=(const CountingScalar& o) {
    value += o.value;
    ++additions;
    return *this;
  }
  friend CountingScalar operator+(CountingScalar a, CountingScalar b) { return CountingScalar(a.value + b.value); }
  friend CountingScalar operator-(CountingScalar a, CountingScalar b) { return CountingScalar(a.value - b.value); }
  friend CountingScalar operator*(CountingScalar a, CountingScalar b) { return CountingScalar(a.value * b.value); }
};

struct DiscardingOut {
  std::size_t samples = 0;
  void sample(int, int, const Vec3<CountingScalar>&, const Vec3<CountingScalar>&, const Vec3<CountingScalar>&) { ++samples; }
  void point(int, int, const LimitSample&) { ++samples; }
  void end_row(int) {}
};

TEST(OperationCounts, ReproduceTable1ForTheRegularTorus) {
  const ControlMesh control = load_mesh("data/torus_4x4.obj");
  const QuadMesh quads = make_quad_mesh(control, BoundaryMode::kEdgeAndCorner);
  ASSERT_EQ(quads.mesh.num_faces(), 16u);
  LocalMesh neighbourhood;
  NeighbourhoodGatherer gatherer(quads);
  FacePlanner planner(BoundaryMode::kEdgeAndCorner, CreaseMethod::kUniform, /*max_valence=*/4);
  FacePlan plan;
  FaceEmitter<CountingScalar> emitter(/*derivatives=*/false);

  std::cout << "  depth | additions per quad (vector) | rounded\n";
  for (int depth = 1; depth <= 8; ++depth) {
    CountingScalar::additions = 0;
    DiscardingOut out;
    for (std::uint32_t f = 0; f < 16; ++f) {
      const int q = gatherer.gather(FaceIndex(f), neighbourhood);
      ASSERT_TRUE(planner.plan(neighbourhood, q, depth, plan));
      ASSERT_TRUE(plan.regular()) << "every torus face is one regular patch";
      emitter.emit(plan, out);
    }
    const double n = std::pow(2.0, depth);
    const double quads_out = 16 * n * n;
    const double per_quad = CountingScalar::additions / 3.0 / quads_out;  // 3 coordinates
    std::cout << "  " << depth << "     | " << per_quad << " | " << std::lround(per_quad) << "\n";
    EXPECT_EQ(out.samples, static_cast<std::size_t>(16 * (n + 1) * (n + 1)));
    EXPECT_DOUBLE_EQ(per_quad, (3 * n * (n + 1) + 12 * n) / (n * n));
    if (depth >= 5) {
      EXPECT_EQ(std::lround(per_quad), 3);
    }
  }
}

}  // namespace
}  // namespace fdtess::testing
