#include "tess/row_kernel.h"

#include "tess/lane_vectors.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <utility>

namespace fdtess {
namespace {

using namespace lanes;

Lane4 lane4(const Vec3r& v) { return {v.x, v.y, v.z, 0}; }
Vec3r vec3(const Lane4& v) { return {v.x, v.y, v.z}; }

void add(Lane4& a, const Lane4& b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
}

}  // namespace

RowDifferences RowDifferences::from(const CubicFd<double>& position, const QuadraticFd<double>& du,
                                    const CubicFd<double>& dv) {
  return {{lane4(position.f), lane4(position.d1), lane4(position.d2), lane4(position.d3)},
          {lane4(du.f), lane4(du.d1), lane4(du.d2)},
          {lane4(dv.f), lane4(dv.d1), lane4(dv.d2), lane4(dv.d3)}};
}

void RowDifferences::step() {
  for (int k = 0; k < 3; ++k) add(position[k], position[k + 1]);
  for (int k = 0; k < 2; ++k) add(du[k], du[k + 1]);
  for (int k = 0; k < 3; ++k) add(dv[k], dv[k + 1]);
}

namespace {

// Normals are finished in blocks of samples: the first pass forward-differences the block,
// writing the positions and the raw cross products; the second takes the lengths, square roots
// and reciprocals four samples to a vector. One sample at a time, the square root and the
// divide bound the kernel (the slowest instructions in it, and they do not fully pipeline);
// four to a vector they cost about a quarter as much per sample. The operations per sample are
// the same, so are the bits.
constexpr int kNormalBlock = 64;

// Steps the position's differences `count` times without writing a sample.
FDTESS_INLINE void skip_positions(V4& p, V4& p1, V4& p2, const V4& p3, int count) {
  for (int k = 0; k < count; ++k) {
    p += p1;
    p1 += p2;
    p2 += p3;
  }
}

// Unit normals of four raw cross products c[0..4) into normals[0..count), count <= 4: the
// squared lengths from a transpose (x, y and z of the four in one vector each), then the
// square roots and reciprocals in one vector each. Clears the lanes of `positive` whose length
// is not positive: their normals written here are not yet right (see finish_normals).
FDTESS_INLINE void finish_four(const V4* c, int count, Vec3r* normals, I4& positive) {
  V4 len;
  lengths_of_four(c[0], c[1], c[2], c[3], len);
  const V4 inv = 1.0 / len;
  store(normals, c[0] * inv[0]);
  if (count > 1) store(normals + 1, c[1] * inv[1]);
  if (count > 2) store(normals + 2, c[2] * inv[2]);
  if (count > 3) store(normals + 3, c[3] * inv[3]);
  positive &= len > 0;
}

// The unit normals of `count` raw cross products; `cross` has room for 3 more. Where a length
// is not positive the normal is zero, as normalized() of util/vec3.h gives: one test for the
// whole block, and the rare block that has such a sample is done again one sample at a time.
FDTESS_INLINE void finish_normals(V4* cross, int count, Vec3r* normals) {
  for (int l = 0; l < 3; ++l) cross[count + l] = V4{1, 0, 0, 0};  // unit lanes past the end
  I4 positive = {-1, -1, -1, -1};
  int k = 0;
  for (; k + 4 <= count; k += 4) finish_four(cross + k, 4, normals + k, positive);
  if (k < count) finish_four(cross + k, count - k, normals + k, positive);
  if (__builtin_expect((positive[0] & positive[1] & positive[2] & positive[3]) == -1, 1)) return;
  for (k = 0; k < count; ++k) {
    const V4 c = cross[k], sq = c * c;
    const double len = __builtin_sqrt(sq[0] + sq[1] + sq[2]);
    store(normals + k, len > 0 ? c * (1.0 / len) : V4{0, 0, 0, 0});
  }
}

}  // namespace

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
void fd_row(const RowDifferences& d, int skip, int count, Vec3r* positions, Vec3r* normals, RowDifferences* next) {
  V4 p, p1, p2, p3;
  load(p, d.position[0]);
  load(p1, d.position[1]);
  load(p2, d.position[2]);
  load(p3, d.position[3]);
  if (normals == nullptr) {
    skip_positions(p, p1, p2, p3, skip);
    for (int k = 0; k < count; ++k) {
      store(positions + k, p);
      p += p1;
      p1 += p2;
      p2 += p3;
    }
  } else {
    V4 u, u1, u2, v, v1, v2, v3;
    load(u, d.du[0]);
    load(u1, d.du[1]);
    load(u2, d.du[2]);
    load(v, d.dv[0]);
    load(v1, d.dv[1]);
    load(v2, d.dv[2]);
    load(v3, d.dv[3]);
    // The step written out here and in the loop below: folded into one helper on a struct of
    // registers, GCC 12 keeps less in registers (mixed mesh at depth 6: 59.9 -> 65.2
    // instructions per sample).
    for (int k = 0; k < skip; ++k) {
      p += p1;
      p1 += p2;
      p2 += p3;
      u += u1;
      u1 += u2;
      v += v1;
      v1 += v2;
      v2 += v3;
    }
    V4 cross[kNormalBlock + 3];  // not Lane4, whose initialisers would clear it on every call
    for (int first = 0; first < count; first += kNormalBlock) {
      const int m = std::min(count - first, kNormalBlock);
#pragma GCC unroll 4
      for (int k = 0; k < m; ++k) {
        store(positions + first + k, p);
        // cross(u, v) as (z, x, y) from one shuffle of each, then put in order: the same
        // products and differences as util/vec3.h's cross.
        const V4 c_zxy = u * FDTESS_SHUFFLE(v, 1, 2, 0, 3) - FDTESS_SHUFFLE(u, 1, 2, 0, 3) * v;
        const V4 c = FDTESS_SHUFFLE(c_zxy, 1, 2, 0, 3);
        cross[k] = c;
        p += p1;
        p1 += p2;
        p2 += p3;
        u += u1;
        u1 += u2;
        v += v1;
        v1 += v2;
        v2 += v3;
      }
      finish_normals(cross, m, normals + first);
    }
    if (next != nullptr) {
      save(next->du[0], u);
      save(next->du[1], u1);
      save(next->du[2], u2);
      save(next->dv[0], v);
      save(next->dv[1], v1);
      save(next->dv[2], v2);
      save(next->dv[3], v3);
    }
  }
  if (next != nullptr) {
    save(next->position[0], p);
    save(next->position[1], p1);
    save(next->position[2], p2);
    save(next->position[3], p3);
  }
}

namespace {

// The maps from a B-spline segment's 4 control points to its forward-difference start values
// with step h: value[k] = sum_b m[k][b] p[b] (f, Δf, Δ²f, Δ³f) and slope[k] = sum_b n[k][b] p[b]
// (f', Δf', Δ²f'). Read off cubic_start and derivative_start of bspline_coefficients
// (forward_difference.h), so the formulas live there alone: column b is the start values of
// the segment whose control point b is 1 and the others 0.
struct DifferenceMaps {
  double m[4][4];
  double n[3][4];
};

DifferenceMaps difference_maps(double h) {
  DifferenceMaps d{};
  for (int b = 0; b < 4; ++b) {
    Vec3r unit[4] = {};
    unit[b] = {1, 0, 0};
    const CubicCoefficients<double> c = bspline_coefficients(unit);
    const CubicFd<double> value = cubic_start(c, h);
    const QuadraticFd<double> slope = derivative_start(c, h);
    const Vec3r values[4] = {value.f, value.d1, value.d2, value.d3}, slopes[3] = {slope.f, slope.d1, slope.d2};
    for (int k = 0; k < 4; ++k) d.m[k][b] = values[k].x;
    for (int k = 0; k < 3; ++k) d.n[k][b] = slopes[k].x;
  }
  return d;
}

// The maps with each weight in all four lanes, so that the passes below multiply by a vector
// straight from memory instead of broadcasting a scalar first.
struct LaneMaps {
  V4 m[4][4];
  V4 n[3][4];
};

// Per lattice size 2^0 .. 2^12 (face_plan.h's kMaxDepth).
const LaneMaps& difference_maps_of(int size) {
  static const auto table = [] {
    std::array<LaneMaps, 13> t{};
    for (int e = 0; e < 13; ++e) {
      const DifferenceMaps d = difference_maps(1.0 / (1 << e));
      for (int k = 0; k < 4; ++k)
        for (int b = 0; b < 4; ++b) {
          t[e].m[k][b] = V4{d.m[k][b], d.m[k][b], d.m[k][b], d.m[k][b]};
          if (k < 3) t[e].n[k][b] = V4{d.n[k][b], d.n[k][b], d.n[k][b], d.n[k][b]};
        }
    }
    return t;
  }();
  return table[std::countr_zero(static_cast<unsigned>(size))];
}

// A Vec3r into lanes x, y, z of a zeroed vector (24 bytes: a full-width load would read past it).
FDTESS_INLINE void load3(V4& r, const Vec3r& v) {
  r = V4{0, 0, 0, 0};
  std::memcpy(&r, &v, sizeof v);
}

// out = sum_i w[i] in[i], four terms.
FDTESS_INLINE void combine(V4& out, const V4* w, const V4* in) {
  out = w[0] * in[0] + w[1] * in[1] + w[2] * in[2] + w[3] * in[3];
}

// Member `s` of a row's differences, counted through position[4], du[3], dv[4].
constexpr int kMembers = 11;
FDTESS_INLINE Lane4& member(RowDifferences& d, int s) {
  return s < 4 ? d.position[s] : s < 7 ? d.du[s - 4] : d.dv[s - 7];
}

// Member `kMember` of rows.d[0 .. 4), `count` steps in registers, its value before each step
// copied to out[r] (out may be null); `stepped` false copies without stepping. The positions'
// and du's differences are cubic (d[2] += d[3]); dv's are quadratic (d[3].dv is zero and not
// added).
template <int kMember>
FDTESS_INLINE void step_member(RowStarts& rows, bool stepped, RowDifferences* out, int count) {
  constexpr bool kCubic = kMember < 7;
  V4 d0, d1, d2, d3{};
  load(d0, member(rows.d[0], kMember));
  load(d1, member(rows.d[1], kMember));
  load(d2, member(rows.d[2], kMember));
  if (kCubic) load(d3, member(rows.d[3], kMember));
  for (int r = 0; r < count; ++r) {
    if (out != nullptr) save(member(out[r], kMember), d0);
    if (!stepped) continue;
    d0 += d1;
    d1 += d2;
    if (kCubic) d2 += d3;
  }
  if (!stepped) return;
  save(member(rows.d[0], kMember), d0);
  save(member(rows.d[1], kMember), d1);
  if (kCubic) save(member(rows.d[2], kMember), d2);
}

template <int... kMember>
FDTESS_INLINE void step_members(RowStarts& rows, bool tangents, RowDifferences* out, int count,
                                std::integer_sequence<int, kMember...>) {
  (step_member<kMember>(rows, kMember < 4 || tangents, out, count), ...);
}

// Every member; one row at a time is the common case (the lattice buffer's rows), its loop
// unrolled.
FDTESS_INLINE void step_all_members(RowStarts& rows, bool tangents, RowDifferences* out, int count) {
  constexpr auto kAll = std::make_integer_sequence<int, kMembers>{};
  if (count == 1) step_members(rows, tangents, out, 1, kAll);
  else step_members(rows, tangents, out, count, kAll);
}

}  // namespace

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
void step_rows(RowStarts& rows, bool tangents, int count) {
  step_all_members(rows, tangents, nullptr, count);
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
void copy_and_step_rows(RowStarts& rows, bool tangents, RowDifferences* out, int count) {
  step_all_members(rows, tangents, out, count);
}

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
void start_patch_rows(const Vec3r* grid, int size, bool tangents, RowStarts& rows) {
  const LaneMaps& d = difference_maps_of(size);
  // Outer loop's starts: column a's k-th difference in v (q) and its slope's (r).
  V4 q[4][4], r[3][4];
  for (int a = 0; a < 4; ++a) {
    V4 p[4];
    for (int b = 0; b < 4; ++b) load3(p[b], grid[4 * b + a]);
    for (int k = 0; k < 4; ++k) combine(q[k][a], d.m[k], p);
    if (tangents)
      for (int k = 0; k < 3; ++k) combine(r[k][a], d.n[k], p);
  }
  // Inner loop's starts: each of those, differenced along u.
  for (int k = 0; k < 4; ++k) {
    RowDifferences& row = rows.d[k];
    V4 v;
    for (int l = 0; l < 4; ++l) {
      combine(v, d.m[l], q[k]);
      save(row.position[l], v);
    }
    if (!tangents) {
      for (Lane4& x : row.du) x = Lane4{};
      for (Lane4& x : row.dv) x = Lane4{};
      continue;
    }
    for (int l = 0; l < 3; ++l) {
      combine(v, d.n[l], q[k]);
      save(row.du[l], v);
    }
    for (int l = 0; l < 4; ++l) {
      if (k < 3) combine(v, d.m[l], r[k]);
      else v = V4{0, 0, 0, 0};  // the slopes are quadratic in v
      save(row.dv[l], v);
    }
  }
}

void fd_row_reference(RowDifferences& d, int count, Vec3r* positions, Vec3r* normals) {
  for (int k = 0; k < count; ++k) {
    positions[k] = vec3(d.position[0]);
    if (normals != nullptr) normals[k] = normalized(cross(vec3(d.du[0]), vec3(d.dv[0])));
    if (normals != nullptr) {
      d.step();
    } else {
      for (int m = 0; m < 3; ++m) add(d.position[m], d.position[m + 1]);
    }
  }
}

}  // namespace fdtess
