#pragma once
// What the processor offers beyond the baseline the program is built for, asked once. The hot
// loops that use x86 intrinsics pick their AVX2 or AVX-512 version by this, and keep a portable one.
#if defined(__x86_64__) || defined(__i386__)
#define FDTESS_X86_SIMD 1
#endif

namespace fdtess {

inline bool has_avx2() {
#if FDTESS_X86_SIMD
  static const bool supported = __builtin_cpu_supports("avx2");
  return supported;
#else
  return false;
#endif
}

// AVX-512 Foundation, with the operating system saving its registers.
inline bool has_avx512f() {
#if FDTESS_X86_SIMD
  static const bool supported = __builtin_cpu_supports("avx512f");
  return supported;
#else
  return false;
#endif
}

// The x86-64-v4 level (AVX-512 F, BW, CD, DQ and VL), which code built for
// target("arch=x86-64-v4") needs.
inline bool has_x86_64_v4() {
#if FDTESS_X86_SIMD
  static const bool supported = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                                __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
                                __builtin_cpu_supports("avx512vl");
  return supported;
#else
  return false;
#endif
}

}  // namespace fdtess
