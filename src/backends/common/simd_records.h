// Records of 8 floats (a Ray each) to and from 16 lanes: a packet's rays into lane vectors
// (loadRecords16, loadRecordsAt), lane vectors back into rays (storeRecords16), by whole-record
// loads and stores and register transposes on every ISA path of simd.h. Bit for bit: the floats
// are moved, never computed.
#pragma once

#include <cstdint>

#include "backends/common/simd.h"

namespace tt::simd {

// kRecordIndex[m - 1][i]: the float offset of record min(i, m - 1) in an array of records of 8
// floats (rays).
struct RecordIndexTable {
  alignas(64) int32_t v[16][16];
  constexpr RecordIndexTable() : v{} {
    for (int m = 0; m < 16; ++m)
      for (int i = 0; i < 16; ++i) v[m][i] = 8 * (i < m ? i : m);
  }
  constexpr const int32_t* operator[](int m) const { return v[m]; }
};
inline constexpr RecordIndexTable kRecordIndex{};

#if defined(__AVX2__)
// out[j] lane i = r[i] lane j: an 8x8 transpose in registers (its own inverse).
inline void transpose8x8(const __m256* r, __m256* out) {
  __m256 t[8], u[8];
  for (int i = 0; i < 8; i += 2)
    t[i] = _mm256_unpacklo_ps(r[i], r[i + 1]), t[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);
  for (int i = 0; i < 8; i += 4) {
    u[i] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(1, 0, 1, 0));
    u[i + 1] = _mm256_shuffle_ps(t[i], t[i + 2], _MM_SHUFFLE(3, 2, 3, 2));
    u[i + 2] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(1, 0, 1, 0));
    u[i + 3] = _mm256_shuffle_ps(t[i + 1], t[i + 3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  for (int j = 0; j < 4; ++j) {
    out[j] = _mm256_permute2f128_ps(u[j], u[j + 4], 0x20);
    out[j + 4] = _mm256_permute2f128_ps(u[j], u[j + 4], 0x31);
  }
}
#endif

#if defined(__AVX512F__)

// out[j] lane i = p[off[i] + j]: 16 records of 8 floats (a Ray each) into 8 vectors: records i
// and i + 8 side by side in one register, the AVX2 path's 8x8 transpose in each 256-bit half,
// then one cross-lane shuffle (masked forms: GCC 12 warns on the plain ones' undefined inputs).
// On an AMD EPYC with AVX-512 (Zen 4/5 class) eight 16-lane gathers took 52 ns, this 9 ns.
inline void loadRecordsAt(const float* p, const int32_t* off, f16 out[8]) {
  constexpr __mmask16 all = 0xFFFF;
  __m512 r[8], t[8], u[8];
  for (int i = 0; i < 8; ++i) {
    const __m256d lo = _mm256_castps_pd(_mm256_loadu_ps(p + off[i]));
    const __m256d hi = _mm256_castps_pd(_mm256_loadu_ps(p + off[i + 8]));
    const __m512d zero = _mm512_setzero_pd();
    const __m512d low = _mm512_mask_insertf64x4(zero, __mmask8(0xFF), zero, lo, 0);
    r[i] = _mm512_castpd_ps(_mm512_mask_insertf64x4(low, __mmask8(0xFF), low, hi, 1));
  }
  for (int i = 0; i < 8; i += 2) {
    t[i] = _mm512_maskz_unpacklo_ps(all, r[i], r[i + 1]);
    t[i + 1] = _mm512_maskz_unpackhi_ps(all, r[i], r[i + 1]);
  }
  for (int i = 0; i < 8; i += 4) {
    u[i] = _mm512_maskz_shuffle_ps(all, t[i], t[i + 2], _MM_SHUFFLE(1, 0, 1, 0));
    u[i + 1] = _mm512_maskz_shuffle_ps(all, t[i], t[i + 2], _MM_SHUFFLE(3, 2, 3, 2));
    u[i + 2] = _mm512_maskz_shuffle_ps(all, t[i + 1], t[i + 3], _MM_SHUFFLE(1, 0, 1, 0));
    u[i + 3] = _mm512_maskz_shuffle_ps(all, t[i + 1], t[i + 3], _MM_SHUFFLE(3, 2, 3, 2));
  }
  // u[j]'s 128-bit lanes: columns j and j + 4 of records 0-3, then of records 8-11; u[j + 4]'s
  // the same of records 4-7 and 12-15. out[j] takes lanes 0, 2 of each, out[j + 4] lanes 1, 3.
  const __m512i even = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
  const __m512i odd = _mm512_setr_epi32(4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31);
  for (int j = 0; j < 4; ++j) {
    out[j] = {_mm512_maskz_permutex2var_ps(all, u[j], even, u[j + 4])};
    out[j + 4] = {_mm512_maskz_permutex2var_ps(all, u[j], odd, u[j + 4])};
  }
}
// Record i of 8 floats at p + 8 * i = lane i of in[0..7], for 16 consecutive records (the inverse
// of loadRecords16): each register's halves through the AVX2 path's 8x8 transposes.
inline void storeRecords16(const f16 in[8], float* p) {
  __m256 lo[8], hi[8], a[8], b[8];
  for (int j = 0; j < 8; ++j) {
    lo[j] = _mm256_castpd_ps(_mm512_maskz_extractf64x4_pd(0xF, _mm512_castps_pd(in[j].v), 0));
    hi[j] = _mm256_castpd_ps(_mm512_maskz_extractf64x4_pd(0xF, _mm512_castps_pd(in[j].v), 1));
  }
  transpose8x8(lo, a);
  transpose8x8(hi, b);
  for (int i = 0; i < 8; ++i)
    _mm256_storeu_ps(p + 8 * i, a[i]), _mm256_storeu_ps(p + 64 + 8 * i, b[i]);
}

#elif defined(__AVX2__)

// out[j] lane i = p[off[i] + j]: 16 records of 8 floats (a Ray each) into 8 vectors, as two 8x8
// transposes of whole-record loads (on AMD Zen 3 sixteen 8-lane gathers cost more).
inline void transpose8(const float* p, const int32_t* off, __m256* out) {
  __m256 r[8];
  for (int i = 0; i < 8; ++i) r[i] = _mm256_loadu_ps(p + off[i]);
  transpose8x8(r, out);
}
inline void loadRecordsAt(const float* p, const int32_t* off, f16 out[8]) {
  __m256 lo[8], hi[8];
  transpose8(p, off, lo);
  transpose8(p, off + 8, hi);
  for (int j = 0; j < 8; ++j) out[j] = {lo[j], hi[j]};
}
// Record i of 8 floats at p + 8 * i = lane i of in[0..7], for 16 consecutive records (the inverse
// of loadRecords16: two 8x8 transposes, whole-record stores).
inline void storeRecords16(const f16 in[8], float* p) {
  __m256 lo[8], hi[8], a[8], b[8];
  for (int j = 0; j < 8; ++j) lo[j] = in[j].lo, hi[j] = in[j].hi;
  transpose8x8(lo, a);
  transpose8x8(hi, b);
  for (int i = 0; i < 8; ++i)
    _mm256_storeu_ps(p + 8 * i, a[i]), _mm256_storeu_ps(p + 64 + 8 * i, b[i]);
}

#elif TT_SIMD_SSE

// out[j] lane i = p[off[i] + j]: 16 records of 8 floats (a Ray each) into 8 vectors, as 4x4
// transposes of half-record loads.
inline void loadRecordsAt(const float* p, const int32_t* off, f16 out[8]) {
  for (int q = 0; q < 4; ++q) {
    const int32_t* o = off + 4 * q;
    for (int h = 0; h < 2; ++h) {
      __m128 a = _mm_loadu_ps(p + o[0] + 4 * h), b = _mm_loadu_ps(p + o[1] + 4 * h);
      __m128 c = _mm_loadu_ps(p + o[2] + 4 * h), d = _mm_loadu_ps(p + o[3] + 4 * h);
      _MM_TRANSPOSE4_PS(a, b, c, d);
      out[4 * h].q[q] = a, out[4 * h + 1].q[q] = b, out[4 * h + 2].q[q] = c,
              out[4 * h + 3].q[q] = d;
    }
  }
}
// Record i of 8 floats at p + 8 * i = lane i of in[0..7], for 16 consecutive records (the inverse
// of loadRecords16: 4x4 transposes per quarter).
inline void storeRecords16(const f16 in[8], float* p) {
  for (int q = 0; q < 4; ++q) {
    float* r = p + 32 * q;
    for (int h = 0; h < 2; ++h) {
      __m128 a = in[4 * h].q[q], b = in[4 * h + 1].q[q], c = in[4 * h + 2].q[q],
             d = in[4 * h + 3].q[q];
      _MM_TRANSPOSE4_PS(a, b, c, d);
      _mm_storeu_ps(r + 4 * h, a), _mm_storeu_ps(r + 8 + 4 * h, b);
      _mm_storeu_ps(r + 16 + 4 * h, c), _mm_storeu_ps(r + 24 + 4 * h, d);
    }
  }
}

#else

inline void loadRecordsAt(const float* p, const int32_t* off, f16 out[8]) {
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 16; ++i) out[j].v[i] = p[off[i] + j];
}
inline void storeRecords16(const f16 in[8], float* p) {
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 16; ++i) p[8 * i + j] = in[j].v[i];
}

#endif

// out[j] lane i = p[8 * i + j]: 16 consecutive records of 8 floats into 8 vectors.
inline void loadRecords16(const float* p, f16 out[8]) {
  loadRecordsAt(p, kRecordIndex[15], out);
}
// The first m (1..16) records of 8 floats at p into 8 vectors, lanes past m repeating record
// m - 1 (whole-record loads and transposes, as a whole packet).
inline void loadRecords16(const float* p, int m, f16 out[8]) {
  loadRecordsAt(p, kRecordIndex[m - 1], out);
}

}  // namespace tt::simd
