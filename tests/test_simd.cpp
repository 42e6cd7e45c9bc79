// The SSE2-only lane min/max (the portable build's path) against plain std::min/std::max,
// binIndex against its scalar definition, and the 16-lane operations of the primary tiles'
// sphere test against the scalar operations, bit for bit, on every build.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>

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

uint32_t bitsOf(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// Same float, or both NaN (the NaN's payload is not compared).
void expectSameFloat(float lane, float scalar, const char* op, float a, float b) {
  if (std::isnan(scalar))
    EXPECT_TRUE(std::isnan(lane)) << op << " " << a << " " << b;
  else
    EXPECT_EQ(bitsOf(lane), bitsOf(scalar))
        << op << " " << a << " " << b << ": " << lane << " vs " << scalar;
}

TEST(Simd, SixteenLaneOpsAreTheScalarOps) {
  const float inf = std::numeric_limits<float>::infinity(),
              nan = std::numeric_limits<float>::quiet_NaN();
  const float values[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, -3.25f, 1e-30f, 3e38f,
                          inf,  -inf,  nan,  7.0f,  2.0f, -5e-3f, 1e6f,   16.0f};
  for (float b : values) {
    alignas(64) float va[16], vb[16], out[16];
    for (int i = 0; i < 16; ++i) va[i] = values[i], vb[i] = b;
    const simd::f16 A = simd::load16(va), B = simd::load16(vb);
    simd::store16(out, A + B);
    for (int i = 0; i < 16; ++i) expectSameFloat(out[i], va[i] + b, "+", va[i], b);
    simd::store16(out, A / B);
    for (int i = 0; i < 16; ++i) expectSameFloat(out[i], va[i] / b, "/", va[i], b);
    simd::store16(out, simd::copySign16(A, B));
    for (int i = 0; i < 16; ++i)
      expectSameFloat(out[i], std::copysign(va[i], b), "copysign", va[i], b);
    const unsigned less = simd::lessMask(A, B), equal = simd::equalMask(A, B);
    for (int i = 0; i < 16; ++i) {
      EXPECT_EQ((less >> i) & 1, unsigned(va[i] < b)) << va[i] << " < " << b;
      EXPECT_EQ((equal >> i) & 1, unsigned(va[i] == b)) << va[i] << " == " << b;
    }
  }
  alignas(64) float va[16], out[16];
  for (int i = 0; i < 16; ++i) va[i] = values[i];
  simd::store16(out, simd::sqrt16(simd::load16(va)));
  for (int i = 0; i < 16; ++i) expectSameFloat(out[i], std::sqrt(va[i]), "sqrt", va[i], 0.0f);
  simd::store16(out, simd::neg16(simd::load16(va)));
  for (int i = 0; i < 16; ++i) expectSameFloat(out[i], -va[i], "neg", va[i], 0.0f);
  EXPECT_EQ(simd::maxOf16(simd::load16(out)), inf);  // -(-inf)
}

}  // namespace
}  // namespace tt
