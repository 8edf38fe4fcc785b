#include "tess/row_kernel.h"

#include <cmath>
#include <cstring>

// The helpers below take and give 32-byte vectors by reference, and are always inlined into
// each clone of fd_row: no call passes a vector across the two clones' calling conventions.

namespace fdtess {
namespace {

#define FDTESS_INLINE inline __attribute__((always_inline))

// GCC's generic vectors: one 256-bit register with AVX, two 128-bit halves on the baseline.
typedef double V4 __attribute__((vector_size(32)));
typedef long long I4 __attribute__((vector_size(32)));

FDTESS_INLINE void load(V4& r, const Lane4& v) { std::memcpy(&r, &v, sizeof r); }
FDTESS_INLINE void save(Lane4& out, const V4& v) { std::memcpy(static_cast<void*>(&out), &v, sizeof v); }

// Stores lanes x, y, z at `out` and lane w over the next element's x (see kRowKernelSlack).
FDTESS_INLINE void store(Vec3r* out, const V4& v) { std::memcpy(static_cast<void*>(out), &v, sizeof v); }

// normalized(cross(a, b)) of util/vec3.h, lane by lane in the same order.
// Lanes (x, y, z, w) reordered: GCC and Clang name the same shuffle differently.
#if defined(__clang__)
#define FDTESS_SHUFFLE(v, a, b, c, d) __builtin_shufflevector(v, v, a, b, c, d)
#else
#define FDTESS_SHUFFLE(v, a, b, c, d) __builtin_shuffle(v, I4{a, b, c, d})
#endif

FDTESS_INLINE void unit_normal(V4& n, const V4& a, const V4& b) {
  const V4 a_yzx = FDTESS_SHUFFLE(a, 1, 2, 0, 3), a_zxy = FDTESS_SHUFFLE(a, 2, 0, 1, 3);
  const V4 b_yzx = FDTESS_SHUFFLE(b, 1, 2, 0, 3), b_zxy = FDTESS_SHUFFLE(b, 2, 0, 1, 3);
  const V4 c = a_yzx * b_zxy - a_zxy * b_yzx;
  const V4 sq = c * c;
  const double len = std::sqrt(sq[0] + sq[1] + sq[2]);
  if (!(len > 0)) {
    n = V4{0, 0, 0, 0};
    return;
  }
  const double inv = 1.0 / len;
  n = c * inv;
}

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

__attribute__((target_clones("avx2", "default")))
void fd_row(RowDifferences& d, int count, Vec3r* positions, Vec3r* normals) {
  V4 p, p1, p2, p3;
  load(p, d.position[0]);
  load(p1, d.position[1]);
  load(p2, d.position[2]);
  load(p3, d.position[3]);
  if (normals == nullptr) {
    for (int k = 0; k < count; ++k) {
      store(positions + k, p);
      p += p1;
      p1 += p2;
      p2 += p3;
    }
  } else {
    V4 u, u1, u2, v, v1, v2, v3, n;
    load(u, d.du[0]);
    load(u1, d.du[1]);
    load(u2, d.du[2]);
    load(v, d.dv[0]);
    load(v1, d.dv[1]);
    load(v2, d.dv[2]);
    load(v3, d.dv[3]);
    for (int k = 0; k < count; ++k) {
      store(positions + k, p);
      unit_normal(n, u, v);
      store(normals + k, n);
      p += p1;
      p1 += p2;
      p2 += p3;
      u += u1;
      u1 += u2;
      v += v1;
      v1 += v2;
      v2 += v3;
    }
    save(d.du[0], u);
    save(d.du[1], u1);
    save(d.dv[0], v);
    save(d.dv[1], v1);
    save(d.dv[2], v2);
  }
  save(d.position[0], p);
  save(d.position[1], p1);
  save(d.position[2], p2);
}

namespace {
FDTESS_INLINE void add_lanes(Lane4* a, const Lane4* b, int count) {
  for (int k = 0; k < count; ++k) {
    V4 x, y;
    load(x, a[k]);
    load(y, b[k]);
    x += y;
    save(a[k], x);
  }
}
}  // namespace

__attribute__((target_clones("avx2", "default")))
void step_rows(RowStarts& rows, bool tangents) {
  for (int k = 0; k < 3; ++k) {
    RowDifferences& a = rows.d[k];
    const RowDifferences& b = rows.d[k + 1];
    add_lanes(a.position, b.position, 4);
    if (!tangents) continue;
    add_lanes(a.du, b.du, 3);
    add_lanes(a.dv, b.dv, 4);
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
