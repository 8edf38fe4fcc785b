#pragma once
// The product at the heart of a tabulated plan (face_plan_cache.h): rows of weights times a
// neighbourhood's points, each row one value of the plan (a control point of a sub-patch, or
// the position or a tangent of a lattice point).
//
// Rows come in blocks of 8, one row per vector lane, so that each point's coordinates are
// loaded once per 8 rows: block b's weight of point p for row 8 b + l is at
// weights[(b points + p) 8 + l], and block b's weights are zero outside points
// [first_point[b], last_point[b]).
//
// In each row the terms are added in the order of the points, and no multiply-add is fused
// (the build turns contraction off), so every version gives the same bits.
#include <cstdint>

#include "util/vec3.h"

namespace fdtess {

struct TableWeights {
  const double* weights;
  const std::uint16_t* first_point;
  const std::uint16_t* last_point;
  int blocks;
  int points;
};

// out[r] = sum over points p of the weight of row r and point p times (x[p], y[p], z[p]), for
// the 8 blocks rows of `table`, with the fastest version this processor runs.
void table_product(const TableWeights& table, const double* x, const double* y, const double* z, Vec3r* out);

// The versions table_product chooses from, for the tests that hold them to the same bits.
enum class TableProductVersion {
  kBlocks,          // one block at a time, 4-lane vectors (AVX2, or two halves on the baseline)
  kPairsOfBlocks,   // two blocks at a time, 8-lane vectors (AVX-512)
};
bool runs_here(TableProductVersion version);
// Requires runs_here(version).
void table_product(TableProductVersion version, const TableWeights& table, const double* x, const double* y,
                   const double* z, Vec3r* out);

}  // namespace fdtess
