#pragma once
// The innermost loop of the tessellator: one run of a lattice row of a regular patch, by
// forward differencing (three additions per coordinate for the position, five more for the two
// tangents), with the unit normal cross(du, dv) of every sample.
//
// Two kernels that give the same bits: `fd_row` keeps each 3-vector in one SIMD register
// (x, y, z and a zero lane) and is compiled for AVX-512 (x86-64-v4), for AVX2 and for the
// baseline, picked at load time;
// `fd_row_reference` is the plain scalar loop, the specification the other is tested against.
// Both do the same IEEE operations in the same order, and neither fuses a multiply and an add
// (the build has -ffp-contract=off, so the AVX-512 clone's FMA instructions go unused), so they
// agree to the bit on every machine.
#include "tess/forward_difference.h"

namespace fdtess {

// A 3-vector padded to four lanes (w = 0), so that the kernel loads it in one instruction.
struct alignas(32) Lane4 {
  double x = 0, y = 0, z = 0, w = 0;
};

// The forward differences of a row at its current sample: the value and its differences.
struct RowDifferences {
  Lane4 position[4];  // f, Δf, Δ²f, Δ³f
  Lane4 du[3];        // tangent along the row: the derivative of the position's cubic
  Lane4 dv[4];        // tangent across the rows, a cubic along the row

  static RowDifferences from(const CubicFd<double>& position, const QuadraticFd<double>& du,
                             const CubicFd<double>& dv);
  // One step without writing a sample.
  void step();
};

// A row's start differences as cubics in v: d[0] is the current row's, d[k] their k-th
// forward difference from one row to the next.
struct RowStarts {
  RowDifferences d[4];
};

// The row starts of a bicubic patch at its first row, with step 1/size (a power of two) along
// both parameters: the column points' forward differences in v (the paper's outer loop) and,
// from each, the row differences in u. `grid` slot 4 b + a holds column a, row b. Both passes
// are one linear map each (B-spline basis times the difference start), applied in SIMD; the
// tangents are left zero when `tangents` is false.
void start_patch_rows(const Vec3r* grid, int size, bool tangents, RowStarts& rows);

// Moves `rows` on by `count` rows: each time d[0] += d[1], d[1] += d[2], d[2] += d[3], member by
// member (only the positions when `tangents` is false). d[3].dv must be zero, as
// start_patch_rows leaves it (a bicubic's slope in v is quadratic in v), and is not added.
void step_rows(RowStarts& rows, bool tangents, int count = 1);
// The same, having first copied the current row's differences, rows.d[0], to out[r] before
// the r-th step: rows the four-row kernel will run. Each member's four differences stay in
// registers through the `count` steps, so the starts are loaded and stored once, not once a
// row: stepped one row at a time in memory, the rows' starts were an eighth of the torus's
// time (perf annotate), bound by their stores.
void copy_and_step_rows(RowStarts& rows, bool tangents, RowDifferences* out, int count);

// fd_row writes each position and normal as one 32-byte store whose last 8 bytes fall on the
// next element, so its outputs need this many Vec3r of room after the last sample.
inline constexpr int kRowKernelSlack = 1;

// Writes `count` samples, from the one `skip` steps after `d`'s current sample, into
// positions[0..count) and, when `normals` is not null, their unit normals (zero where du x dv
// is zero) into normals[0..count); when `next` is not null (it may be `d` itself), leaves there
// the differences at the sample after the last. Without normals the tangents are not stepped
// (nor written to `next`). positions and normals need count + kRowKernelSlack elements.
void fd_row(const RowDifferences& d, int skip, int count, Vec3r* positions, Vec3r* normals,
            RowDifferences* next = nullptr);

// fd_row of four rows side by side, from each one's current sample (no skip): samples
// [0, count) of rows[r] into positions[r] and, when `normals` is not null, normals[r]. The bits
// are fd_row's: each SIMD lane carries one row through the same operations in the same order,
// with x, y and z in vectors of their own, so that a sample's cross product and length take
// no shuffles and four rows share each square root and divide. positions[r] and normals[r]
// need count + kRowKernelSlack elements. Returns whether normals were written and every one
// had a positive, finite length (so that none is zero: SampleSpan::unit_normals).
bool fd_four_rows(const RowDifferences* const rows[4], int count, Vec3r* const positions[4],
                  Vec3r* const* normals);

// The versions fd_four_rows chooses from, for the tests that hold them to the same bits.
enum class FourRowVersion {
  kTangentsInBlocks,  // a block's tangents du stored first, then dv and the normals (AVX2, baseline)
  kInRegisters,       // the whole state in registers, one pass (x86-64-v4's 32 vector registers)
};
bool runs_here(FourRowVersion version);
// Requires runs_here(version).
bool fd_four_rows(FourRowVersion version, const RowDifferences* const rows[4], int count,
                  Vec3r* const positions[4], Vec3r* const* normals);

// The same samples by the plain scalar loop, from `d`'s current one, leaving `d` after the
// last; no slack needed.
void fd_row_reference(RowDifferences& d, int count, Vec3r* positions, Vec3r* normals);

}  // namespace fdtess
