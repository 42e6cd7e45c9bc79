// The SSE2-only lane min/max (the portable build's path) against plain std::min/std::max, and
// binIndex against its scalar definition, on every build.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>

#include "backends/common/simd.h"

namespace tt {
namespace {

#if TT_SIMD_SSE
TEST(Simd, Sse2MinMaxEpi32MatchScalar) {
  const int values[] = {INT_MIN, INT_MIN + 1, -70000, -1, 0, 1, 7, 65536, INT_MAX - 1, INT_MAX};
  for (int a : values)
    for (int b : values) {
      alignas(16) int lo[4], hi[4];
      const __m128i va = _mm_setr_epi32(a, b, a, INT_MIN);
      const __m128i vb = _mm_setr_epi32(b, a, a, b);
      _mm_store_si128(reinterpret_cast<__m128i*>(lo), simd::sse2MinEpi32(va, vb));
      _mm_store_si128(reinterpret_cast<__m128i*>(hi), simd::sse2MaxEpi32(va, vb));
      alignas(16) int ia[4], ib[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(ia), va);
      _mm_store_si128(reinterpret_cast<__m128i*>(ib), vb);
      for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(lo[i], std::min(ia[i], ib[i])) << ia[i] << " " << ib[i];
        EXPECT_EQ(hi[i], std::max(ia[i], ib[i])) << ia[i] << " " << ib[i];
      }
    }
}
#endif

TEST(Simd, BinIndexClampsLikeScalar) {
  const float cs[] = {-1e9f, -3.5f, -0.2f, 0.0f, 0.3f, 2.9f, 7.0f, 15.99f, 16.0f, 1e9f};
  for (float c : cs) {
    int out[4];
    simd::binIndex(simd::set(c, c + 1.0f, c * 0.5f, -c), simd::splat(0.0f), simd::splat(1.0f), 15, out);
    const float lanes[4] = {c, c + 1.0f, c * 0.5f, -c};
    for (int i = 0; i < 4; ++i) {
      const float v = lanes[i];
      // int(v) of a float out of int range is undefined in C++; cvttps gives INT_MIN there.
      const int t = v >= 2147483648.0f || v < -2147483648.0f ? INT_MIN : int(v);
      EXPECT_EQ(out[i], std::clamp(t, 0, 15)) << v;
    }
  }
}

}  // namespace
}  // namespace tt
