#pragma once
// The row kernels' vocabulary (row_kernel.cpp, four_row_kernel.cpp): GCC's generic vectors of
// four doubles, one 256-bit register with AVX and two 128-bit halves on the baseline, and the
// moves between them and the kernels' structs. Each helper is always inlined into each
// target_clones clone of a kernel: no call passes a vector across the clones' calling
// conventions.
#include <cstring>

#include "tess/row_kernel.h"

namespace fdtess::lanes {

#define FDTESS_INLINE inline __attribute__((always_inline))

typedef double V4 __attribute__((vector_size(32)));
typedef long long I4 __attribute__((vector_size(32)));

FDTESS_INLINE void load(V4& r, const Lane4& v) { std::memcpy(&r, &v, sizeof r); }
FDTESS_INLINE void save(Lane4& out, const V4& v) { std::memcpy(static_cast<void*>(&out), &v, sizeof v); }

// Stores lanes x, y, z at `out` and lane w over the next element's x (see kRowKernelSlack).
FDTESS_INLINE void store(Vec3r* out, const V4& v) { std::memcpy(static_cast<void*>(out), &v, sizeof v); }

// Lanes (x, y, z, w) reordered: GCC and Clang name the same shuffle differently.
#if defined(__clang__)
#define FDTESS_SHUFFLE(v, a, b, c, d) __builtin_shufflevector(v, v, a, b, c, d)
#define FDTESS_SHUFFLE2(v, w, a, b, c, d) __builtin_shufflevector(v, w, a, b, c, d)
#else
#define FDTESS_SHUFFLE(v, a, b, c, d) __builtin_shuffle(v, ::fdtess::lanes::I4{a, b, c, d})
#define FDTESS_SHUFFLE2(v, w, a, b, c, d) __builtin_shuffle(v, w, ::fdtess::lanes::I4{a, b, c, d})
#endif

// The lengths of four 3-vectors (lane w left out), one per lane of `len`: x, y and z of the four
// transposed into one vector each, the squared lengths summed x, y, z as util/vec3.h's dot,
// then their square roots (one vector instruction in a file built without errno for sqrt).
FDTESS_INLINE void lengths_of_four(const V4& c0, const V4& c1, const V4& c2, const V4& c3, V4& len) {
  const V4 xz01 = FDTESS_SHUFFLE2(c0, c1, 0, 4, 2, 6), yw01 = FDTESS_SHUFFLE2(c0, c1, 1, 5, 3, 7);
  const V4 xz23 = FDTESS_SHUFFLE2(c2, c3, 0, 4, 2, 6), yw23 = FDTESS_SHUFFLE2(c2, c3, 1, 5, 3, 7);
  const V4 x = FDTESS_SHUFFLE2(xz01, xz23, 0, 1, 4, 5), z = FDTESS_SHUFFLE2(xz01, xz23, 2, 3, 6, 7);
  const V4 y = FDTESS_SHUFFLE2(yw01, yw23, 0, 1, 4, 5);
  const V4 squared = x * x + y * y + z * z;
  len = V4{__builtin_sqrt(squared[0]), __builtin_sqrt(squared[1]), __builtin_sqrt(squared[2]),
           __builtin_sqrt(squared[3])};
}

}  // namespace fdtess::lanes
