// float_vertices: the tessellator's double samples rounded to FloatVertex records. It runs once
// for every written vertex, so it has two loops that give the same bits: a portable one, a
// sample at a time, and on x86 machines with AVX2 one that converts four samples per step.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "out/vertex_stream.h"
#include "util/cpu_features.h"

#if FDTESS_X86_SIMD
#include <immintrin.h>
#endif

namespace fdtess {
namespace {

#define FDTESS_INLINE inline __attribute__((always_inline))

// GCC and Clang generic vectors: four doubles in, four floats out, one conversion instruction
// with AVX.
typedef double Doubles4 __attribute__((vector_size(32)));
typedef float Floats4 __attribute__((vector_size(16)));

FDTESS_INLINE Floats4 to_floats(const Vec3r& v) {
  const Doubles4 d = {v.x, v.y, v.z, 0};
  return __builtin_convertvector(d, Floats4);
}

// Whether the three floats of a converted 3-vector (its fourth lane is zero) are all zero,
// either sign, by their bits.
FDTESS_INLINE bool is_zero(const Floats4& v) {
  std::uint64_t lanes[2];
  std::memcpy(lanes, &v, sizeof lanes);
  return ((lanes[0] | lanes[1]) & 0x7fffffff7fffffffull) == 0;
}

// float_vertex's loop for one combination of what the span carries, a sample at a time. The
// 16-byte stores of position and normal each spill one float into the next member, which the
// next store overwrites: the record is written front to back.
template <bool kNormals, bool kUvs>
FDTESS_INLINE void convert_each(const SampleSpan& s, int k0, int k1, UvOrigin origin, FloatVertex* out) {
  static_assert(offsetof(FloatVertex, normal) == 12 && offsetof(FloatVertex, uv) == 24);
  // Locals, so that the stores through `out` do not make the compiler reload them.
  const Vec3r* positions = s.positions;
  const Vec3r* normals = s.normals;
  const Vec2r* uvs = s.uvs;
  const bool flip = origin == UvOrigin::kTop;
  const Floats4 up = {0, 0, 1, 0};
  for (int k = k0; k < k1; ++k, ++out) {
    auto* bytes = reinterpret_cast<unsigned char*>(out);
    const Floats4 p = to_floats(positions[k]);
    std::memcpy(bytes, &p, sizeof p);
    Floats4 n = up;
    if constexpr (kNormals) {
      const Floats4 rounded = to_floats(normals[k]);
      if (!is_zero(rounded)) n = rounded;
    }
    std::memcpy(bytes + 12, &n, sizeof n);
    float uv[2] = {0, 0};
    if constexpr (kUvs) {
      uv[0] = float(uvs[k].x);
      uv[1] = float(flip ? 1 - uvs[k].y : uvs[k].y);
    }
    std::memcpy(bytes + 24, uv, sizeof uv);
  }
}

#if FDTESS_X86_SIMD

static_assert(sizeof(Vec3r) == 3 * sizeof(double) && sizeof(Vec2r) == 2 * sizeof(double));

#define FDTESS_AVX2 inline __attribute__((always_inline, target("avx2")))

// Four consecutive 3-vectors (12 doubles) in three loads and conversions, then regrouped so
// that lanes 0..2 of out[i] are vector i's; lane 3 is the next one's x, left for the next store
// to overwrite. One shuffle per vector instead of a load, a conversion and a shuffle each.
FDTESS_AVX2 void four_to_floats(const Vec3r* v, __m128i out[4]) {
  const double* d = reinterpret_cast<const double*>(v);
  const __m128i a = _mm_castps_si128(_mm256_cvtpd_ps(_mm256_loadu_pd(d)));      // x0 y0 z0 x1
  const __m128i b = _mm_castps_si128(_mm256_cvtpd_ps(_mm256_loadu_pd(d + 4)));  // y1 z1 x2 y2
  const __m128i c = _mm_castps_si128(_mm256_cvtpd_ps(_mm256_loadu_pd(d + 8)));  // z2 x3 y3 z3
  out[0] = a;
  out[1] = _mm_alignr_epi8(b, a, 12);
  out[2] = _mm_alignr_epi8(c, b, 8);
  out[3] = _mm_alignr_epi8(c, c, 4);
}

// Four texture coordinates (8 doubles) as two vectors of (u, v, u, v) floats, v flipped in
// double as float_vertex flips it.
FDTESS_AVX2 void four_uvs(const Vec2r* uv, bool flip, __m128 out[2]) {
  const double* d = reinterpret_cast<const double*>(uv);
  for (int h = 0; h < 2; ++h) {
    __m256d pair = _mm256_loadu_pd(d + 4 * h);
    if (flip) pair = _mm256_blend_pd(pair, _mm256_sub_pd(_mm256_set1_pd(1.0), pair), 0b1010);
    out[h] = _mm256_cvtpd_ps(pair);
  }
}

// convert_each's records, four samples per step (the last one to three by convert_each).
// Where a rounded normal's three floats are all zero, either sign, one test (vptest) puts +Z
// in its place, as is_zero does; with kTestNormals false (the span's unit_normals promise: no
// normal is zero, and a unit normal never rounds to zero) there is none to test.
template <bool kNormals, bool kUvs, bool kTestNormals = kNormals>
__attribute__((target("avx2"))) void convert_by_four(const SampleSpan& s, int k0, int k1, UvOrigin origin,
                                                     FloatVertex* out) {
  const Vec3r* positions = s.positions;
  const Vec3r* normals = s.normals;
  const Vec2r* uvs = s.uvs;
  const bool flip = origin == UvOrigin::kTop;
  const __m128i up = _mm_castps_si128(_mm_setr_ps(0, 0, 1, 0));
  const __m128i magnitude_bits = _mm_setr_epi32(0x7fffffff, 0x7fffffff, 0x7fffffff, 0);
  int k = k0;
  for (; k + 4 <= k1; k += 4, out += 4) {
    __m128i p[4], n[4] = {up, up, up, up};
    four_to_floats(positions + k, p);
    if constexpr (kNormals) four_to_floats(normals + k, n);
    __m128 uv[2] = {_mm_setzero_ps(), _mm_setzero_ps()};
    if constexpr (kUvs) four_uvs(uvs + k, flip, uv);
    for (int i = 0; i < 4; ++i) {
      auto* bytes = reinterpret_cast<unsigned char*>(out + i);
      auto* normal_slot = reinterpret_cast<__m128i*>(bytes + 12);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(bytes), p[i]);
      _mm_storeu_si128(normal_slot, n[i]);
      // Stored over, not selected before: a select costs a register copy per sample.
      if (kTestNormals && _mm_testz_si128(n[i], magnitude_bits)) _mm_storeu_si128(normal_slot, up);
      auto* uv_slot = reinterpret_cast<__m64*>(bytes + 24);
      if (i % 2 == 0)
        _mm_storel_pi(uv_slot, uv[i / 2]);
      else
        _mm_storeh_pi(uv_slot, uv[i / 2]);
    }
  }
  convert_each<kNormals, kUvs>(s, k, k1, origin, out);
}

#endif  // FDTESS_X86_SIMD

template <bool kNormals, bool kUvs>
void convert(const SampleSpan& s, int k0, int k1, UvOrigin origin, FloatVertex* out) {
#if FDTESS_X86_SIMD
  if (has_avx2()) {
    if (kNormals && s.unit_normals) return convert_by_four<kNormals, kUvs, false>(s, k0, k1, origin, out);
    return convert_by_four<kNormals, kUvs>(s, k0, k1, origin, out);
  }
#endif
  convert_each<kNormals, kUvs>(s, k0, k1, origin, out);
}

}  // namespace

void float_vertices(const SampleSpan& s, int k0, int k1, UvOrigin origin, FloatVertex* out) {
  if (s.normals && s.uvs)
    convert<true, true>(s, k0, k1, origin, out);
  else if (s.normals)
    convert<true, false>(s, k0, k1, origin, out);
  else if (s.uvs)
    convert<false, true>(s, k0, k1, origin, out);
  else
    convert<false, false>(s, k0, k1, origin, out);
}

}  // namespace fdtess
