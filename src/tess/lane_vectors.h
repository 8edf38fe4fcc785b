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

}  // namespace fdtess::lanes
