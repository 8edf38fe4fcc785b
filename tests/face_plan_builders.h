#pragma once
// Face plans laid out as the split loop lays them out, with random control points, and
// recorders of what the row emitters give: shared by the emitters' tests, which hold the
// emitters to FaceEmitter's one-row-at-a-time runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "tess/face_plan.h"
#include "tess/row_kernel.h"

namespace fdtess::testing {

inline Vec3r random_vec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

inline bool same_bits(const Vec3r& a, const Vec3r& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline ControlGrid random_grid(std::mt19937& rng) {
  ControlGrid grid;
  for (auto& q : grid) q = random_vec(rng, 10.0);
  return grid;
}

inline LimitSample random_point(std::mt19937& rng) {
  LimitSample s;
  s.position = random_vec(rng, 10.0);
  s.normal = normalized(random_vec(rng, 1.0));
  return s;
}

// The chain of splits toward the corner (ci, cj) of the block of `size` at (bi, bj): the three
// children away from the corner become patches, down to one quad, whose four corners are mask
// points (two of them on patches' borders, where the patches' samples win).
inline void split_toward(int bi, int bj, int size, int ci, int cj, std::mt19937& rng, FacePlan& plan) {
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
inline FacePlan two_corner_plan(int size, std::mt19937& rng) {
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

// The rows a row emitter (LatticeEmitter, WholePatchEmitter, RowSlots) hands on, and the order
// they came in.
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

}  // namespace fdtess::testing
