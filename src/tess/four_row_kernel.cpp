// fd_four_rows (row_kernel.h): four rows of a patch forward-differenced at once, one row per
// SIMD lane. The 3-vectors of the four rows are transposed on the way in (one vector of x, of
// y, of z) and back on the way out, once per sample for the four rows' positions and normals.
#include <cmath>

#include "tess/lane_vectors.h"
#include "tess/row_kernel.h"
#include "util/cpu_features.h"

namespace fdtess {
namespace {

using namespace lanes;

// A 3-vector of each of the four rows: lane r is row r's.
struct Across {
  V4 x, y, z;
};

FDTESS_INLINE Across gather(const Lane4& r0, const Lane4& r1, const Lane4& r2, const Lane4& r3) {
  V4 a, b, c, d;
  load(a, r0);
  load(b, r1);
  load(c, r2);
  load(d, r3);
  const V4 xz_ab = FDTESS_SHUFFLE2(a, b, 0, 4, 2, 6), yw_ab = FDTESS_SHUFFLE2(a, b, 1, 5, 3, 7);
  const V4 xz_cd = FDTESS_SHUFFLE2(c, d, 0, 4, 2, 6), yw_cd = FDTESS_SHUFFLE2(c, d, 1, 5, 3, 7);
  return {FDTESS_SHUFFLE2(xz_ab, xz_cd, 0, 1, 4, 5), FDTESS_SHUFFLE2(yw_ab, yw_cd, 0, 1, 4, 5),
          FDTESS_SHUFFLE2(xz_ab, xz_cd, 2, 3, 6, 7)};
}

// Member `m` of the four rows' differences, e.g. &RowDifferences::du and 1 for du[1].
template <std::size_t kCount>
FDTESS_INLINE Across gather(const RowDifferences* const rows[4], Lane4 (RowDifferences::*member)[kCount], int m) {
  return gather((rows[0]->*member)[m], (rows[1]->*member)[m], (rows[2]->*member)[m], (rows[3]->*member)[m]);
}

// Sample k of each row, lane r to out[r][k]: a 32-byte store each, whose fourth lane falls on
// sample k + 1 (kRowKernelSlack) and is overwritten by it.
FDTESS_INLINE void scatter(const V4& x, const V4& y, const V4& z, Vec3r* const out[4], int k) {
  const V4 xy02 = FDTESS_SHUFFLE2(x, y, 0, 4, 2, 6);  // x0 y0 x2 y2
  const V4 xy13 = FDTESS_SHUFFLE2(x, y, 1, 5, 3, 7);  // x1 y1 x3 y3
  const V4 z1032 = FDTESS_SHUFFLE(z, 1, 0, 3, 2);
  store(out[0] + k, FDTESS_SHUFFLE2(xy02, z, 0, 1, 4, 5));
  store(out[1] + k, FDTESS_SHUFFLE2(xy13, z1032, 0, 1, 4, 5));
  store(out[2] + k, FDTESS_SHUFFLE2(xy02, z, 2, 3, 6, 7));
  store(out[3] + k, FDTESS_SHUFFLE2(xy13, z1032, 2, 3, 6, 7));
}

FDTESS_INLINE void step(Across& a, const Across& b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
}

// fd_row's normal of each lane: cross(du, dv) with util/vec3.h's products and differences,
// the squared length summed x, y, z, and the cross product times the reciprocal of the
// length, or zero where the length is not positive (fd_row's one-sample-at-a-time path gives
// the same values there). Adds len times its reciprocal to `check`: about 1 where the length
// is positive and finite, NaN where it is zero, infinite or NaN (0 * inf, inf * 0), which
// stays NaN.
template <bool kMasked>
FDTESS_INLINE void store_normals(const Across& u, const Across& v, Vec3r* const* normals, int k, V4& check) {
  const V4 x = u.y * v.z - u.z * v.y;
  const V4 y = u.z * v.x - u.x * v.z;
  const V4 z = u.x * v.y - u.y * v.x;
  const V4 squared = x * x + y * y + z * z;
  const V4 len = V4{__builtin_sqrt(squared[0]), __builtin_sqrt(squared[1]), __builtin_sqrt(squared[2]),
                    __builtin_sqrt(squared[3])};
  const V4 inv = 1.0 / len;
  check += len * inv;
  if constexpr (kMasked) {
    const I4 positive = len > 0;
    scatter(V4(I4(x * inv) & positive), V4(I4(y * inv) & positive), V4(I4(z * inv) & positive), normals, k);
  } else {
    scatter(x * inv, y * inv, z * inv, normals, k);
  }
}

// With sixteen vector registers (AVX2, the baseline) the samples go in blocks: all of a
// block's tangents du first, then dv with the normals. The whole state (the position's, du's
// and dv's differences, three vectors each) would not fit, and spilling it costs more than
// storing du once per sample. With thirty-two (x86-64-v4) it fits, and one pass is faster.
constexpr int kTangentBlock = 64;

// The four rows' output arrays as locals: read through the caller's array of pointers, they
// would be reloaded after every store (a byte copy may alias them).
struct Outputs {
  Vec3r* row[4];
  explicit Outputs(Vec3r* const* p) : row{p[0], p[1], p[2], p[3]} {}
};

FDTESS_INLINE void positions_of(const RowDifferences* const rows[4], int count, Vec3r* const out[4]) {
  Across p = gather(rows, &RowDifferences::position, 0), p1 = gather(rows, &RowDifferences::position, 1);
  Across p2 = gather(rows, &RowDifferences::position, 2);
  const Across p3 = gather(rows, &RowDifferences::position, 3);
  const Outputs o(out);
  for (int k = 0; k < count; ++k) {
    scatter(p.x, p.y, p.z, o.row, k);
    step(p, p1);
    step(p1, p2);
    step(p2, p3);
  }
}

// kMasked: a zero length gives a zero normal. Unmasked it gives NaN, which `check` catches,
// and the caller runs the rows again masked; the masks cost four of the loop's instructions.
template <FourRowVersion kVersion, bool kMasked>
FDTESS_INLINE bool normals_of(const RowDifferences* const rows[4], int count, Vec3r* const out[4]) {
  Across u = gather(rows, &RowDifferences::du, 0), u1 = gather(rows, &RowDifferences::du, 1);
  const Across u2 = gather(rows, &RowDifferences::du, 2);
  Across v = gather(rows, &RowDifferences::dv, 0), v1 = gather(rows, &RowDifferences::dv, 1);
  Across v2 = gather(rows, &RowDifferences::dv, 2);
  const Across v3 = gather(rows, &RowDifferences::dv, 3);
  const Outputs o(out);
  V4 check = {0, 0, 0, 0};
  if constexpr (kVersion == FourRowVersion::kInRegisters) {
    for (int k = 0; k < count; ++k) {
      store_normals<kMasked>(u, v, o.row, k, check);
      step(u, u1);
      step(u1, u2);
      step(v, v1);
      step(v1, v2);
      step(v2, v3);
    }
  } else {
    Across du[kTangentBlock];
    for (int first = 0; first < count; first += kTangentBlock) {
      const int m = count - first < kTangentBlock ? count - first : kTangentBlock;
      for (int k = 0; k < m; ++k) {
        du[k] = u;
        step(u, u1);
        step(u1, u2);
      }
      for (int k = 0; k < m; ++k) {
        store_normals<kMasked>(du[k], v, o.row, first + k, check);
        step(v, v1);
        step(v1, v2);
        step(v2, v3);
      }
    }
  }
  // Each lane sums at most count values near 1: finite unless one was NaN (or overflowed: a
  // length so small that its reciprocal is infinite, whose normal is not unit either).
  const double inf = __builtin_inf();
  return check[0] < inf && check[1] < inf && check[2] < inf && check[3] < inf;
}

template <FourRowVersion kVersion>
FDTESS_INLINE bool four_rows(const RowDifferences* const rows[4], int count, Vec3r* const positions[4],
                             Vec3r* const* normals) {
  positions_of(rows, count, positions);
  if (normals == nullptr) return false;
  // Where a length is not positive and finite, the unmasked pass wrote NaN somewhere.
  return normals_of<kVersion, false>(rows, count, normals) || normals_of<kVersion, true>(rows, count, normals);
}

__attribute__((target_clones("avx2", "default")))
bool four_rows_in_blocks(const RowDifferences* const rows[4], int count, Vec3r* const positions[4],
                         Vec3r* const* normals) {
  return four_rows<FourRowVersion::kTangentsInBlocks>(rows, count, positions, normals);
}

#if FDTESS_X86_SIMD
__attribute__((target("arch=x86-64-v4")))
bool four_rows_in_registers(const RowDifferences* const rows[4], int count, Vec3r* const positions[4],
                            Vec3r* const* normals) {
  return four_rows<FourRowVersion::kInRegisters>(rows, count, positions, normals);
}
#endif

}  // namespace

bool runs_here(FourRowVersion version) {
  return version == FourRowVersion::kTangentsInBlocks || has_x86_64_v4();
}

bool fd_four_rows(FourRowVersion version, const RowDifferences* const rows[4], int count,
                  Vec3r* const positions[4], Vec3r* const* normals) {
#if FDTESS_X86_SIMD
  if (version == FourRowVersion::kInRegisters) return four_rows_in_registers(rows, count, positions, normals);
#endif
  return four_rows_in_blocks(rows, count, positions, normals);
}

bool fd_four_rows(const RowDifferences* const rows[4], int count, Vec3r* const positions[4],
                  Vec3r* const* normals) {
  const FourRowVersion fastest =
      runs_here(FourRowVersion::kInRegisters) ? FourRowVersion::kInRegisters : FourRowVersion::kTangentsInBlocks;
  return fd_four_rows(fastest, rows, count, positions, normals);
}

}  // namespace fdtess
