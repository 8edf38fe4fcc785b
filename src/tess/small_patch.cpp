#include "tess/small_patch.h"

#include <cstring>
#include <stdexcept>

#include "tess/forward_difference.h"
#include "tess/lane_vectors.h"
#include "tess/row_kernel.h"
#include "util/vec3.h"

namespace fdtess {
namespace {

constexpr int kMaxPoints = kMaxSampledPatchSize + 1;  // lattice points per side
constexpr int kMaxBasisPoints = kMaxEvaluatedPatchSize + 1;

// The uniform cubic B-spline basis and its derivative (bspline_basis) at t = k / size,
// k = 0 .. size, as constants, so that the terms of zero weight (a third of them) are left out
// when the loops below are unrolled.
struct LatticeBasis {
  double value[kMaxBasisPoints][4];
  double slope[kMaxBasisPoints][4];
};

constexpr LatticeBasis lattice_basis(int size) {
  LatticeBasis b{};
  for (int k = 0; k <= size; ++k) bspline_basis(double(k) / size, b.value[k], b.slope[k]);
  return b;
}

template <int kSize>
inline constexpr LatticeBasis kBasis = lattice_basis(kSize);

// GCC's generic vectors (as in face_plan_cache.cpp): a 3-vector and a zero lane to a register
// with AVX, two halves on the baseline. The helpers take and give them by reference and are
// always inlined into each clone, so no call passes a vector across the two clones' calling
// conventions.
typedef double V4d __attribute__((vector_size(32)));

// out = sum of w[k] p[k] over the nonzero weights, in the order of k.
inline __attribute__((always_inline)) void weighted(const double (&w)[4], const V4d* const p[4], V4d& out) {
  out = V4d{};
  bool first = true;
#pragma GCC unroll 4
  for (int k = 0; k < 4; ++k) {
    if (w[k] == 0) continue;
    out = first ? w[k] * *p[k] : out + w[k] * *p[k];
    first = false;
  }
}

// The 16 control points as vectors (x, y, z, 0).
inline __attribute__((always_inline)) void load_grid(const Vec3r* grid, V4d (&p)[16]) {
#pragma GCC unroll 16
  for (int s = 0; s < 16; ++s) p[s] = V4d{grid[s].x, grid[s].y, grid[s].z, 0.0};
}

// The four column curves at one row's v, from that row's basis weights, and their slopes in v
// when `slopes` is set.
inline __attribute__((always_inline)) void column_curves(const double (&value)[4], const double (&slope)[4],
                                                         const V4d (&p)[16], bool slopes, V4d (&column)[4],
                                                         V4d (&column_slope)[4]) {
#pragma GCC unroll 4
  for (int a = 0; a < 4; ++a) {
    const V4d* const points[4] = {&p[a], &p[4 + a], &p[8 + a], &p[12 + a]};
    weighted(value, points, column[a]);
    if (slopes) weighted(slope, points, column_slope[a]);
  }
}

// Lanes x, y, z to `out`, and lane w over the next element's x (kRowKernelSlack).
inline __attribute__((always_inline)) void store_with_slack(const V4d& v, Vec3r* out) {
  std::memcpy(static_cast<void*>(out), &v, sizeof v);
}

// cross(du, dv) of util/vec3.h in the lanes: its products and differences as fd_row takes them
// (one shuffle of each tangent), so the same bits.
inline __attribute__((always_inline)) void cross_product(const V4d& du, const V4d& dv, V4d& out) {
  const V4d c_zxy = du * FDTESS_SHUFFLE(dv, 1, 2, 0, 3) - FDTESS_SHUFFLE(du, 1, 2, 0, 3) * dv;
  out = FDTESS_SHUFFLE(c_zxy, 1, 2, 0, 3);
}

// normalized() of util/vec3.h of the row's raw cross products c[0 .. n), to normals[i] from
// i = skip on: the squared lengths summed x, y, z, and zero where the length is not positive.
// Four points share one vector square root and one divide (lengths_of_four, lane_vectors.h);
// one at a time, the square roots and divides bound this loop. The same operations, so the
// same bits.
template <int n>
inline __attribute__((always_inline)) void store_unit_normals(const V4d (&c)[n], int skip, Vec3r* normals) {
  constexpr int kGrouped = n >= 4 ? 4 : n;  // the points in the one group of four
  const V4d& c0 = c[0];
  const V4d& c1 = c[kGrouped > 1 ? 1 : 0];
  const V4d& c2 = c[kGrouped > 2 ? 2 : 0];
  const V4d& c3 = c[kGrouped > 3 ? 3 : 0];
  V4d len;
  lanes::lengths_of_four(c0, c1, c2, c3, len);
  const V4d inv = 1.0 / len;
#pragma GCC unroll 4
  for (int i = 0; i < kGrouped; ++i)
    if (i >= skip) store_with_slack(len[i] > 0 ? c[i] * inv[i] : V4d{0, 0, 0, 0}, normals + i);
#pragma GCC unroll 4
  for (int i = kGrouped; i < n; ++i) {
    if (i < skip) continue;
    const V4d sq = c[i] * c[i];
    const double length = __builtin_sqrt(sq[0] + sq[1] + sq[2]);
    store_with_slack(length > 0 ? c[i] * (1.0 / length) : V4d{0, 0, 0, 0}, normals + i);
  }
}

// The values at rows first_row .. last_row, from point skip[r] on in row r: first the four
// column curves and their slopes at the row's v, then each point along its row, the terms of
// zero weight left out. Row r's point i goes to [r * stride + i] of each array (normals only
// when not null; along and across, the two tangents, only when kTangents), with one element of
// slack after a row's last.
template <int kSize, bool kTangents>
inline __attribute__((always_inline)) void sample_rows(const Vec3r* grid, int first_row, int last_row,
                                                       const int* skip, Vec3r* positions, Vec3r* normals,
                                                       Vec3r* along, Vec3r* across, std::size_t stride) {
  constexpr int n = kSize + 1;
  constexpr const LatticeBasis& basis = kBasis<kSize>;
  const bool tangents = kTangents || normals != nullptr;
  V4d p[16];
  load_grid(grid, p);
#pragma GCC unroll 5
  for (int j = 0; j < n; ++j) {
    if (j < first_row || j > last_row || skip[j] >= n) continue;
    V4d column[4], slope[4];
    column_curves(basis.value[j], basis.slope[j], p, tangents, column, slope);
    const V4d* const columns[4] = {&column[0], &column[1], &column[2], &column[3]};
    const V4d* const slopes[4] = {&slope[0], &slope[1], &slope[2], &slope[3]};
    const std::size_t row = j * stride;
    V4d cross[n];  // the raw normals, a unit vector at a skipped point
#pragma GCC unroll 5
    for (int i = 0; i < n; ++i) {
      cross[i] = V4d{1, 0, 0, 0};
      if (i < skip[j]) continue;
      V4d v;
      weighted(basis.value[i], columns, v);
      store_with_slack(v, positions + row + i);
      if (!tangents) continue;
      V4d du, dv;
      weighted(basis.slope[i], columns, du);
      weighted(basis.value[i], slopes, dv);
      cross_product(du, dv, cross[i]);
      if constexpr (kTangents) {
        store_with_slack(du, along + row + i);
        store_with_slack(dv, across + row + i);
      }
    }
    if (normals) store_unit_normals<n>(cross, skip[j], normals + row);
  }
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
void sample_sub_patch(const Vec3r* grid, int size, int first_row, int last_row, const int* skip,
                      Vec3r* positions, Vec3r* normals, std::size_t stride) {
  if (size == 1) sample_rows<1, false>(grid, first_row, last_row, skip, positions, normals, nullptr, nullptr, stride);
  else if (size == 2) sample_rows<2, false>(grid, first_row, last_row, skip, positions, normals, nullptr, nullptr, stride);
  else sample_rows<4, false>(grid, first_row, last_row, skip, positions, normals, nullptr, nullptr, stride);
}

// Every lattice point of a whole face of at most kMaxSampledPatchSize quads a side, in rows of
// size + 1, with the tangents when `along` is not null.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
void sample_lattice(const Vec3r* grid, int size, Vec3r* positions, Vec3r* normals, Vec3r* along, Vec3r* across) {
  const int skip[kMaxPoints] = {};
  const std::size_t n = static_cast<std::size_t>(size) + 1;
  if (along && size == 1) sample_rows<1, true>(grid, 0, size, skip, positions, normals, along, across, n);
  else if (along) sample_rows<2, true>(grid, 0, size, skip, positions, normals, along, across, n);
  else if (size == 1) sample_rows<1, false>(grid, 0, size, skip, positions, normals, nullptr, nullptr, n);
  else sample_rows<2, false>(grid, 0, size, skip, positions, normals, nullptr, nullptr, n);
}

}  // namespace

void sample_patch_rows(const Vec3r* grid, int size, int first_row, int last_row, const int* skip,
                       Vec3r* positions, Vec3r* normals, std::size_t stride) {
  if (size != 1 && size != 2 && size != 4) throw std::logic_error("a sub-patch size sample_patch_rows has no basis for");
  sample_sub_patch(grid, size, first_row, last_row, skip, positions, normals, stride);
}

void sample_whole_patch(FacePlan& plan) {
  const int n = plan.size + 1;
  constexpr int kRoom = kMaxPoints * kMaxPoints + kRowKernelSlack;
  Vec3r positions[kRoom], normals[kRoom], along[kRoom], across[kRoom];
  sample_lattice(plan.patches[0].grid.data(), plan.size, positions, normals, along, across);
  plan.patches.clear();
  plan.points.clear();
  for (int k = 0; k < n * n; ++k)
    plan.points.push_back({k % n, k / n, {positions[k], normals[k], along[k], across[k], true}});
}

void sample_whole_patch_rows(const PlacedPatch& patch, Vec3r* positions, Vec3r* normals) {
  sample_lattice(patch.grid.data(), patch.size, positions, normals, nullptr, nullptr);
}

bool is_point_lattice(const FacePlan& plan) {
  const int n = plan.size + 1;
  if (!plan.patches.empty() || plan.points.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(n))
    return false;
  const PlacedPoint* point = plan.points.data();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i, ++point)
      if (point->i != i || point->j != j) return false;
  return true;
}

}  // namespace fdtess
