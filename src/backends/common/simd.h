// The one place the hand-written structures touch SIMD: a 4-lane float vector on SSE (always there
// on x86-64), with a plain-array fallback elsewhere, for the BVH's slab test and build; and 16
// lanes for packets of rays (the BVH's packets and thesis/lanes16.h's ray/sphere and ray/plane
// tests, the per-frame primary tiles of primary_frame.cpp). Every lane operation is the IEEE
// operation of the scalar code (no FMA: -ffp-contract=off), so a lane answers bit for bit what the
// scalar formula answers.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <immintrin.h>
#define TT_SIMD_SSE 1
#endif

namespace tt::simd {

#if TT_SIMD_SSE

struct f4 {
  __m128 v;
};
inline f4 load(const float* p) { return {_mm_load_ps(p)}; }  // 16-byte aligned
inline f4 splat(float x) { return {_mm_set1_ps(x)}; }
inline f4 operator-(f4 a, f4 b) { return {_mm_sub_ps(a.v, b.v)}; }
inline f4 operator*(f4 a, f4 b) { return {_mm_mul_ps(a.v, b.v)}; }
// maxps/minps return the SECOND operand when either is NaN: put the value that may be NaN
// (0 * inf, a ray starting exactly on a slab plane with a zero direction component) first, so
// that slab is ignored rather than poisoning the interval.
inline f4 maxNaNFirst(f4 maybeNaN, f4 b) { return {_mm_max_ps(maybeNaN.v, b.v)}; }
inline f4 minNaNFirst(f4 maybeNaN, f4 b) { return {_mm_min_ps(maybeNaN.v, b.v)}; }
// Bit i set where a[i] <= b[i].
inline unsigned lessEqualMask(f4 a, f4 b) { return unsigned(_mm_movemask_ps(_mm_cmple_ps(a.v, b.v))); }
inline void store(float* p, f4 a) { _mm_store_ps(p, a.v); }
inline f4 set(float x, float y, float z, float w = 0.0f) { return {_mm_setr_ps(x, y, z, w)}; }
inline f4 operator+(f4 a, f4 b) { return {_mm_add_ps(a.v, b.v)}; }
// Signed 32-bit lane min/max: SSE4.1's pminsd/pmaxsd, or on plain SSE2 (the portable build) a
// compare and a blend by and/andnot/or, which gives the same lanes.
inline __m128i sse2MinEpi32(__m128i a, __m128i b) {
  const __m128i aLess = _mm_cmplt_epi32(a, b);
  return _mm_or_si128(_mm_and_si128(aLess, a), _mm_andnot_si128(aLess, b));
}
inline __m128i sse2MaxEpi32(__m128i a, __m128i b) {
  const __m128i aMore = _mm_cmpgt_epi32(a, b);
  return _mm_or_si128(_mm_and_si128(aMore, a), _mm_andnot_si128(aMore, b));
}
#if defined(__SSE4_1__)
inline __m128i minEpi32(__m128i a, __m128i b) { return _mm_min_epi32(a, b); }
inline __m128i maxEpi32(__m128i a, __m128i b) { return _mm_max_epi32(a, b); }
#else
inline __m128i minEpi32(__m128i a, __m128i b) { return sse2MinEpi32(a, b); }
inline __m128i maxEpi32(__m128i a, __m128i b) { return sse2MaxEpi32(a, b); }
#endif
// Per lane: clamp(int((c - lo) * scale), 0, top) (the build's bin of a centroid).
inline void binIndex(f4 c, f4 lo, f4 scale, int top, int* out) {
  const __m128i i = _mm_cvttps_epi32(_mm_mul_ps(_mm_sub_ps(c.v, lo.v), scale.v));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out),
                   minEpi32(maxEpi32(i, _mm_setzero_si128()), _mm_set1_epi32(top)));
}
inline f4 min(f4 a, f4 b) { return {_mm_min_ps(a.v, b.v)}; }
inline f4 max(f4 a, f4 b) { return {_mm_max_ps(a.v, b.v)}; }
// Lanes x, y, z of a and +0 in w, by a bitwise and (no floating-point operation on w).
inline f4 zeroW(f4 a) { return {_mm_and_ps(a.v, _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0)))}; }
// a where `take`, else b: a bitwise select (no floating-point operation, no branch).
inline f4 select(bool take, f4 a, f4 b) {
  const __m128 m = _mm_castsi128_ps(_mm_set1_epi32(-int(take)));
  return {_mm_or_ps(_mm_and_ps(m, a.v), _mm_andnot_ps(m, b.v))};
}

#else

struct f4 {
  float v[4];
};
inline f4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
inline f4 splat(float x) { return {{x, x, x, x}}; }
inline f4 operator-(f4 a, f4 b) { return {{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2], a.v[3] - b.v[3]}}; }
inline f4 operator*(f4 a, f4 b) { return {{a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2], a.v[3] * b.v[3]}}; }
inline f4 maxNaNFirst(f4 a, f4 b) {
  f4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];  // NaN compares false
  return r;
}
inline f4 minNaNFirst(f4 a, f4 b) {
  f4 r;
  for (int i = 0; i < 4; ++i) r.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return r;
}
inline unsigned lessEqualMask(f4 a, f4 b) {
  unsigned m = 0;
  for (int i = 0; i < 4; ++i) m |= unsigned(a.v[i] <= b.v[i]) << i;
  return m;
}
inline void store(float* p, f4 a) {
  for (int i = 0; i < 4; ++i) p[i] = a.v[i];
}
inline f4 set(float x, float y, float z, float w = 0.0f) { return {{x, y, z, w}}; }
inline f4 operator+(f4 a, f4 b) { return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2], a.v[3] + b.v[3]}}; }
inline void binIndex(f4 c, f4 lo, f4 scale, int top, int* out) {
  for (int i = 0; i < 4; ++i) out[i] = std::min(std::max(int((c.v[i] - lo.v[i]) * scale.v[i]), 0), top);
}
inline f4 min(f4 a, f4 b) {
  for (int i = 0; i < 4; ++i) a.v[i] = b.v[i] < a.v[i] ? b.v[i] : a.v[i];
  return a;
}
inline f4 max(f4 a, f4 b) {
  for (int i = 0; i < 4; ++i) a.v[i] = b.v[i] > a.v[i] ? b.v[i] : a.v[i];
  return a;
}
inline f4 zeroW(f4 a) {
  a.v[3] = 0.0f;
  return a;
}
inline f4 select(bool take, f4 a, f4 b) { return take ? a : b; }

#endif

// 16 lanes (one ray per lane) for the BVH's packets (primary tiles, shadow and reflection
// rays): AVX-512 when the build targets it, two 8-lane halves on AVX2, four 4-lane quarters on
// SSE2 / SSE4.2, a plain loop elsewhere.
// Masks are 16-bit lane sets.
#if defined(__AVX512F__)

struct f16 {
  __m512 v;
};
inline f16 load16(const float* p) { return {_mm512_load_ps(p)}; }  // 64-byte aligned
// Any alignment (load16's unaligned form), on every path.
inline f16 loadu16(const float* p) {
  return {_mm512_loadu_ps(p)};
}
inline f16 splat16(float x) { return {_mm512_set1_ps(x)}; }
inline f16 operator-(f16 a, f16 b) { return {_mm512_sub_ps(a.v, b.v)}; }
inline f16 operator*(f16 a, f16 b) { return {_mm512_mul_ps(a.v, b.v)}; }
// (maskz forms: GCC 12's plain _mm512_max_ps trips -Wmaybe-uninitialized on its undefined source.)
inline f16 maxNaNFirst(f16 maybeNaN, f16 b) { return {_mm512_maskz_max_ps(__mmask16(0xFFFF), maybeNaN.v, b.v)}; }
inline f16 minNaNFirst(f16 maybeNaN, f16 b) { return {_mm512_maskz_min_ps(__mmask16(0xFFFF), maybeNaN.v, b.v)}; }
inline unsigned lessEqualMask(f16 a, f16 b) { return unsigned(_mm512_cmp_ps_mask(a.v, b.v, _CMP_LE_OQ)); }
// Lanes in m take a, the others b.
inline f16 select(unsigned m, f16 a, f16 b) { return {_mm512_mask_blend_ps(__mmask16(m), b.v, a.v)}; }
inline f16 operator+(f16 a, f16 b) { return {_mm512_add_ps(a.v, b.v)}; }
inline f16 operator/(f16 a, f16 b) { return {_mm512_div_ps(a.v, b.v)}; }
inline f16 sqrt16(f16 a) { return {_mm512_maskz_sqrt_ps(__mmask16(0xFFFF), a.v)}; }
// -a by the sign bit (as unary minus: -(+0) = -0).
inline f16 operator-(f16 a) {
  return {_mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a.v), _mm512_set1_epi32(INT32_MIN)))};
}
// |mag| with the sign bit of sgn (std::copysign).
inline f16 copySign(f16 mag, f16 sgn) {
  const __m512i s = _mm512_set1_epi32(INT32_MIN);
  const __m512i m = _mm512_maskz_andnot_epi32(__mmask16(0xFFFF), s, _mm512_castps_si512(mag.v));
  return {_mm512_castsi512_ps(_mm512_or_si512(m, _mm512_and_si512(s, _mm512_castps_si512(sgn.v))))};
}
// Bit i set where a[i] < b[i], a[i] > b[i], a[i] == b[i] (false on NaN, as the C++ operators).
inline unsigned lessMask(f16 a, f16 b) { return unsigned(_mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)); }
inline unsigned greaterMask(f16 a, f16 b) { return unsigned(_mm512_cmp_ps_mask(a.v, b.v, _CMP_GT_OQ)); }
inline unsigned equalMask(f16 a, f16 b) { return unsigned(_mm512_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ)); }
// Bit i set where a[i]'s sign bit is (std::signbit).
inline unsigned signMask(f16 a) {
  return unsigned(_mm512_cmplt_epi32_mask(_mm512_castps_si512(a.v), _mm512_setzero_si512()));
}
inline void store16(float* p, f16 a) { _mm512_store_ps(p, a.v); }  // 64-byte aligned
// Smallest of the lanes in m (m != 0). (A tree of minima: of +0 and -0 either may come back;
// callers only compare the result.)
// (maskz forms throughout, as above.)
inline float minOf(unsigned m, f16 a) {
  const __mmask16 all = 0xFFFF;
  __m512 x = _mm512_mask_mov_ps(_mm512_set1_ps(__builtin_inff()), __mmask16(m), a.v);
  x = _mm512_maskz_min_ps(all, x, _mm512_maskz_shuffle_f32x4(all, x, x, _MM_SHUFFLE(1, 0, 3, 2)));
  x = _mm512_maskz_min_ps(all, x, _mm512_maskz_shuffle_f32x4(all, x, x, _MM_SHUFFLE(2, 3, 0, 1)));
  x = _mm512_maskz_min_ps(all, x, _mm512_maskz_permute_ps(all, x, _MM_SHUFFLE(1, 0, 3, 2)));
  x = _mm512_maskz_min_ps(all, x, _mm512_maskz_permute_ps(all, x, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm512_cvtss_f32(x);
}
// Lane i: base[idx[i]] (idx: 16 ints, 64-byte aligned).
inline f16 gather16(const float* base, const int32_t* idx) {
  return {_mm512_mask_i32gather_ps(_mm512_setzero_ps(), __mmask16(0xFFFF), _mm512_load_si512(idx), base, 4)};
}

#elif defined(__AVX2__)

// Two 8-lane halves (AVX2 has no 16-lane registers); the same lane answers as the AVX-512 and
// plain paths (maxps/minps: the second operand when either is NaN), so the same image.
struct f16 {
  __m256 lo, hi;
};
inline f16 load16(const float* p) { return {_mm256_load_ps(p), _mm256_load_ps(p + 8)}; }  // 32-byte aligned
inline f16 loadu16(const float* p) {
  return {_mm256_loadu_ps(p), _mm256_loadu_ps(p + 8)};
}
inline f16 splat16(float x) {
  const __m256 v = _mm256_set1_ps(x);
  return {v, v};
}
inline f16 operator-(f16 a, f16 b) { return {_mm256_sub_ps(a.lo, b.lo), _mm256_sub_ps(a.hi, b.hi)}; }
inline f16 operator*(f16 a, f16 b) { return {_mm256_mul_ps(a.lo, b.lo), _mm256_mul_ps(a.hi, b.hi)}; }
inline f16 maxNaNFirst(f16 maybeNaN, f16 b) {
  return {_mm256_max_ps(maybeNaN.lo, b.lo), _mm256_max_ps(maybeNaN.hi, b.hi)};
}
inline f16 minNaNFirst(f16 maybeNaN, f16 b) {
  return {_mm256_min_ps(maybeNaN.lo, b.lo), _mm256_min_ps(maybeNaN.hi, b.hi)};
}
inline unsigned lessEqualMask(f16 a, f16 b) {
  const unsigned lo = unsigned(_mm256_movemask_ps(_mm256_cmp_ps(a.lo, b.lo, _CMP_LE_OQ)));
  const unsigned hi = unsigned(_mm256_movemask_ps(_mm256_cmp_ps(a.hi, b.hi, _CMP_LE_OQ)));
  return lo | (hi << 8);
}
// All-ones in the lanes whose bit of m (8 bits) is set.
inline __m256 laneMask8(unsigned m) {
  const __m256i bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  const __m256i set = _mm256_and_si256(_mm256_set1_epi32(int(m & 0xFF)), bits);
  return _mm256_castsi256_ps(_mm256_cmpeq_epi32(set, bits));
}
// Lanes in m take a, the others b.
inline f16 select(unsigned m, f16 a, f16 b) {
  return {_mm256_blendv_ps(b.lo, a.lo, laneMask8(m)), _mm256_blendv_ps(b.hi, a.hi, laneMask8(m >> 8))};
}
inline f16 operator+(f16 a, f16 b) { return {_mm256_add_ps(a.lo, b.lo), _mm256_add_ps(a.hi, b.hi)}; }
inline f16 operator/(f16 a, f16 b) { return {_mm256_div_ps(a.lo, b.lo), _mm256_div_ps(a.hi, b.hi)}; }
inline f16 sqrt16(f16 a) { return {_mm256_sqrt_ps(a.lo), _mm256_sqrt_ps(a.hi)}; }
inline f16 operator-(f16 a) {
  const __m256 s = _mm256_set1_ps(-0.0f);
  return {_mm256_xor_ps(a.lo, s), _mm256_xor_ps(a.hi, s)};
}
inline f16 copySign(f16 mag, f16 sgn) {
  const __m256 s = _mm256_set1_ps(-0.0f);
  return {_mm256_or_ps(_mm256_andnot_ps(s, mag.lo), _mm256_and_ps(s, sgn.lo)),
          _mm256_or_ps(_mm256_andnot_ps(s, mag.hi), _mm256_and_ps(s, sgn.hi))};
}
template <int kCmp>
inline unsigned compareMask(f16 a, f16 b) {
  const unsigned lo = unsigned(_mm256_movemask_ps(_mm256_cmp_ps(a.lo, b.lo, kCmp)));
  const unsigned hi = unsigned(_mm256_movemask_ps(_mm256_cmp_ps(a.hi, b.hi, kCmp)));
  return lo | (hi << 8);
}
inline unsigned lessMask(f16 a, f16 b) { return compareMask<_CMP_LT_OQ>(a, b); }
inline unsigned greaterMask(f16 a, f16 b) { return compareMask<_CMP_GT_OQ>(a, b); }
inline unsigned equalMask(f16 a, f16 b) { return compareMask<_CMP_EQ_OQ>(a, b); }
inline unsigned signMask(f16 a) { return unsigned(_mm256_movemask_ps(a.lo)) | (unsigned(_mm256_movemask_ps(a.hi)) << 8); }
inline void store16(float* p, f16 a) {  // 32-byte aligned
  _mm256_store_ps(p, a.lo);
  _mm256_store_ps(p + 8, a.hi);
}
// Smallest of the lanes in m (m != 0). (A tree of minima: of +0 and -0 either may come back;
// callers only compare the result.)
inline float minOf(unsigned m, f16 a) {
  const f16 v = select(m, a, splat16(__builtin_inff()));
  __m256 x = _mm256_min_ps(v.lo, v.hi);
  x = _mm256_min_ps(x, _mm256_permute2f128_ps(x, x, 1));
  x = _mm256_min_ps(x, _mm256_shuffle_ps(x, x, _MM_SHUFFLE(1, 0, 3, 2)));
  x = _mm256_min_ps(x, _mm256_shuffle_ps(x, x, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm256_cvtss_f32(x);
}
// Lane i: base[idx[i]] (idx: 16 ints, 32-byte aligned).
inline f16 gather16(const float* base, const int32_t* idx) {
  const __m256i* i = reinterpret_cast<const __m256i*>(idx);
  return {_mm256_i32gather_ps(base, _mm256_load_si256(i), 4), _mm256_i32gather_ps(base, _mm256_load_si256(i + 1), 4)};
}

#elif TT_SIMD_SSE

// Four 4-lane quarters on SSE2 / SSE4.2 (the portable build's lower paths), as AVX2 uses two
// halves: the same lane answers (minps/maxps: the second operand when either is NaN; ordered
// compares), so the same image.
struct f16 {
  __m128 q[4];
};
template <class Op>
inline f16 quarters(f16 a, f16 b, Op op) {
  return {{op(a.q[0], b.q[0]), op(a.q[1], b.q[1]), op(a.q[2], b.q[2]), op(a.q[3], b.q[3])}};
}
template <class Op>
inline unsigned quarterMasks(f16 a, f16 b, Op cmp) {
  unsigned m = 0;
  for (int i = 0; i < 4; ++i) m |= unsigned(_mm_movemask_ps(cmp(a.q[i], b.q[i]))) << (4 * i);
  return m;
}
inline f16 load16(const float* p) {  // 16-byte aligned
  return {{_mm_load_ps(p), _mm_load_ps(p + 4), _mm_load_ps(p + 8), _mm_load_ps(p + 12)}};
}
inline f16 loadu16(const float* p) {
  return {{_mm_loadu_ps(p), _mm_loadu_ps(p + 4), _mm_loadu_ps(p + 8), _mm_loadu_ps(p + 12)}};
}
inline f16 splat16(float x) {
  const __m128 v = _mm_set1_ps(x);
  return {{v, v, v, v}};
}
inline f16 operator-(f16 a, f16 b) {
  return quarters(a, b, [](__m128 x, __m128 y) { return _mm_sub_ps(x, y); });
}
inline f16 operator*(f16 a, f16 b) {
  return quarters(a, b, [](__m128 x, __m128 y) { return _mm_mul_ps(x, y); });
}
inline f16 operator+(f16 a, f16 b) {
  return quarters(a, b, [](__m128 x, __m128 y) { return _mm_add_ps(x, y); });
}
inline f16 operator/(f16 a, f16 b) {
  return quarters(a, b, [](__m128 x, __m128 y) { return _mm_div_ps(x, y); });
}
inline f16 maxNaNFirst(f16 maybeNaN, f16 b) {
  return quarters(maybeNaN, b, [](__m128 x, __m128 y) { return _mm_max_ps(x, y); });
}
inline f16 minNaNFirst(f16 maybeNaN, f16 b) {
  return quarters(maybeNaN, b, [](__m128 x, __m128 y) { return _mm_min_ps(x, y); });
}
inline unsigned lessEqualMask(f16 a, f16 b) {
  return quarterMasks(a, b, [](__m128 x, __m128 y) { return _mm_cmple_ps(x, y); });
}
inline unsigned lessMask(f16 a, f16 b) {
  return quarterMasks(a, b, [](__m128 x, __m128 y) { return _mm_cmplt_ps(x, y); });
}
inline unsigned greaterMask(f16 a, f16 b) {
  return lessMask(b, a);
}
inline unsigned equalMask(f16 a, f16 b) {
  return quarterMasks(a, b, [](__m128 x, __m128 y) { return _mm_cmpeq_ps(x, y); });
}
inline unsigned signMask(f16 a) {
  return quarterMasks(a, a, [](__m128 x, __m128) { return x; });
}
// All-ones in the lanes whose bit of m (4 bits) is set.
inline __m128 laneMask4(unsigned m) {
  const __m128i bits = _mm_setr_epi32(1, 2, 4, 8);
  return _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(int(m & 0xF)), bits), bits));
}
inline __m128 blend4(__m128 mask, __m128 a, __m128 b) {  // a where mask, else b
#if defined(__SSE4_1__)
  return _mm_blendv_ps(b, a, mask);
#else
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
#endif
}
// Lanes in m take a, the others b.
inline f16 select(unsigned m, f16 a, f16 b) {
  for (int i = 0; i < 4; ++i) b.q[i] = blend4(laneMask4(m >> (4 * i)), a.q[i], b.q[i]);
  return b;
}
inline f16 sqrt16(f16 a) {
  for (__m128& x : a.q) x = _mm_sqrt_ps(x);
  return a;
}
inline f16 operator-(f16 a) {
  for (__m128& x : a.q) x = _mm_xor_ps(x, _mm_set1_ps(-0.0f));
  return a;
}
inline f16 copySign(f16 mag, f16 sgn) {
  const __m128 s = _mm_set1_ps(-0.0f);
  return quarters(mag, sgn, [s](__m128 m, __m128 g) {
    return _mm_or_ps(_mm_andnot_ps(s, m), _mm_and_ps(s, g));
  });
}
inline void store16(float* p, f16 a) {  // 16-byte aligned
  for (int i = 0; i < 4; ++i) _mm_store_ps(p + 4 * i, a.q[i]);
}
// Smallest of the lanes in m (m != 0). (A tree of minima: of +0 and -0 either may come back;
// callers only compare the result.)
inline float minOf(unsigned m, f16 a) {
  const f16 v = select(m, a, splat16(__builtin_inff()));
  __m128 x = _mm_min_ps(_mm_min_ps(v.q[0], v.q[1]), _mm_min_ps(v.q[2], v.q[3]));
  x = _mm_min_ps(x, _mm_shuffle_ps(x, x, _MM_SHUFFLE(1, 0, 3, 2)));
  x = _mm_min_ps(x, _mm_shuffle_ps(x, x, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_cvtss_f32(x);
}
// Lane i: base[idx[i]].
inline f16 gather16(const float* base, const int32_t* idx) {
  f16 r;
  for (int i = 0; i < 4; ++i) {
    const int32_t* k = idx + 4 * i;
    r.q[i] = _mm_setr_ps(base[k[0]], base[k[1]], base[k[2]], base[k[3]]);
  }
  return r;
}

#else

struct f16 {
  float v[16];
};
inline f16 load16(const float* p) {
  f16 r;
  for (int i = 0; i < 16; ++i) r.v[i] = p[i];
  return r;
}
inline f16 loadu16(const float* p) {
  return load16(p);
}
inline f16 splat16(float x) {
  f16 r;
  for (float& e : r.v) e = x;
  return r;
}
inline f16 operator-(f16 a, f16 b) {
  for (int i = 0; i < 16; ++i) a.v[i] -= b.v[i];
  return a;
}
inline f16 operator*(f16 a, f16 b) {
  for (int i = 0; i < 16; ++i) a.v[i] *= b.v[i];
  return a;
}
inline f16 maxNaNFirst(f16 a, f16 b) {
  for (int i = 0; i < 16; ++i) b.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
  return b;
}
inline f16 minNaNFirst(f16 a, f16 b) {
  for (int i = 0; i < 16; ++i) b.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return b;
}
inline unsigned lessEqualMask(f16 a, f16 b) {
  unsigned m = 0;
  for (int i = 0; i < 16; ++i) m |= unsigned(a.v[i] <= b.v[i]) << i;
  return m;
}
inline f16 select(unsigned m, f16 a, f16 b) {
  for (int i = 0; i < 16; ++i) b.v[i] = ((m >> i) & 1) ? a.v[i] : b.v[i];
  return b;
}
inline f16 operator+(f16 a, f16 b) {
  for (int i = 0; i < 16; ++i) a.v[i] += b.v[i];
  return a;
}
inline f16 operator/(f16 a, f16 b) {
  for (int i = 0; i < 16; ++i) a.v[i] /= b.v[i];
  return a;
}
inline f16 sqrt16(f16 a) {
  for (float& e : a.v) e = std::sqrt(e);
  return a;
}
inline f16 operator-(f16 a) {
  for (float& e : a.v) e = -e;
  return a;
}
inline f16 copySign(f16 mag, f16 sgn) {
  for (int i = 0; i < 16; ++i) mag.v[i] = std::copysign(mag.v[i], sgn.v[i]);
  return mag;
}
inline unsigned lessMask(f16 a, f16 b) {
  unsigned m = 0;
  for (int i = 0; i < 16; ++i) m |= unsigned(a.v[i] < b.v[i]) << i;
  return m;
}
inline unsigned greaterMask(f16 a, f16 b) { return lessMask(b, a); }
inline unsigned equalMask(f16 a, f16 b) {
  unsigned m = 0;
  for (int i = 0; i < 16; ++i) m |= unsigned(a.v[i] == b.v[i]) << i;
  return m;
}
inline unsigned signMask(f16 a) {
  unsigned m = 0;
  for (int i = 0; i < 16; ++i) m |= unsigned(std::signbit(a.v[i])) << i;
  return m;
}
inline void store16(float* p, f16 a) {
  for (int i = 0; i < 16; ++i) p[i] = a.v[i];
}
inline float minOf(unsigned m, f16 a) {
  float r = a.v[__builtin_ctz(m)];
  for (int i = 0; i < 16; ++i)
    if (((m >> i) & 1) && a.v[i] < r) r = a.v[i];
  return r;
}
inline f16 gather16(const float* base, const int32_t* idx) {
  f16 r;
  for (int i = 0; i < 16; ++i) r.v[i] = base[idx[i]];
  return r;
}
#endif

// Largest of the 16 lanes.
inline float maxOf16(f16 a) {
  alignas(64) float t[16];
  store16(t, a);
  float r = t[0];
  for (int i = 1; i < 16; ++i) r = std::max(r, t[i]);
  return r;
}

}  // namespace tt::simd
