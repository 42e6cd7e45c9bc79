// The SSE2-only lane min/max (the portable build's path) against plain std::min/std::max,
// binIndex against its scalar definition, on every build; the 16-lane operations against the
// scalar operations, and the 16-lane ray/sphere and ray/plane tests of the BVH's packets
// (lanes16.h) against core/intersect.h's scalar functions, bit for bit, on random and edge rays
// (grazing, origins on surfaces, tMax exactly at a hit).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "backends/common/simd_records.h"
#include "backends/thesis/lanes16.h"
#include "conformance_support.h"
#include "rays_support.h"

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
    simd::binIndex(simd::set(c, c + 1.0f, c * 0.5f, -c), simd::splat(0.0f), simd::splat(1.0f), 15,
                   out);
    const float lanes[4] = {c, c + 1.0f, c * 0.5f, -c};
    for (int i = 0; i < 4; ++i) {
      const float v = lanes[i];
      // int(v) of a float out of int range is undefined in C++; cvttps gives INT_MIN there.
      const int t = v >= 2147483648.0f || v < -2147483648.0f ? INT_MIN : int(v);
      EXPECT_EQ(out[i], std::clamp(t, 0, 15)) << v;
    }
  }
}

// Every lane of sphereT / sphereHits / planeT against the scalar test of its ray, for packets of
// 16 (and fewer: idle lanes repeat the last ray) of `rays`; returns the lanes compared.
size_t expectLanesMatchScalar(const Scene& s, const std::vector<Ray>& rays, SphereMethod method) {
  size_t compared = 0, differ = 0;
  for (size_t base = 0; base < rays.size(); base += 16) {
    const int m = int(std::min<size_t>(16, rays.size() - base));
    const Ray* r = rays.data() + base;
    alignas(64) float tmax[16];
    const Lanes16 L(r, m, tmax);
    const simd::f16 TMAX = simd::load16(tmax);
    alignas(64) float inv[3][16];
    simd::store16(inv[0], L.ix), simd::store16(inv[1], L.iy), simd::store16(inv[2], L.iz);
    for (int i = 0; i < m; ++i)
      for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(std::bit_cast<uint32_t>(inv[a][i]), std::bit_cast<uint32_t>(1.0f / r[i].dir[a]));
        const unsigned neg = a == 0 ? L.negX : a == 1 ? L.negY : L.negZ;
        EXPECT_EQ(((neg >> i) & 1) != 0, std::signbit(1.0f / r[i].dir[a]));
      }
    for (const Sphere& sp : s.spheres) {
      alignas(64) float t[16];
      simd::store16(t, lanes::sphereT(method, L, sp.center, sp.radius, L.tmin, TMAX));
      const unsigned hits = lanes::sphereHits(method, L, sp.center, sp.radius, L.tmin, TMAX);
      for (int i = 0; i < m; ++i, ++compared) {
        const float want =
            intersectSphere(method, r[i].org, r[i].dir, sp.center, sp.radius, r[i].tMin, r[i].tMax);
        const bool bad = std::bit_cast<uint32_t>(t[i]) != std::bit_cast<uint32_t>(want) ||
                         (((hits >> i) & 1) != 0) != (want < kInf);
        if (bad && ++differ <= 5)
          ADD_FAILURE() << "sphere lane " << i << ": " << t[i] << " vs scalar " << want;
      }
    }
    for (const Plane& p : s.planes) {
      alignas(64) float t[16];
      simd::store16(t, lanes::planeT(L, p.point, p.normal, L.tmin, TMAX));
      for (int i = 0; i < m; ++i, ++compared) {
        const float want =
            intersectPlane(r[i].org, r[i].dir, p.point, p.normal, r[i].tMin, r[i].tMax);
        if (std::bit_cast<uint32_t>(t[i]) != std::bit_cast<uint32_t>(want) && ++differ <= 5)
          ADD_FAILURE() << "plane lane " << i << ": " << t[i] << " vs scalar " << want;
      }
    }
  }
  EXPECT_EQ(differ, 0u);
  return compared;
}

TEST(Simd, MinOfIsTheSmallestMaskedLane) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-100.0f, 100.0f);
  for (int round = 0; round < 500; ++round) {
    alignas(64) float v[16];
    for (float& x : v) x = round % 5 == 0 ? kInf : u(rng);
    const unsigned m = (unsigned(rng()) & 0xFFFFu) | (1u << (round % 16));
    float want = kInf;
    for (int i = 0; i < 16; ++i)
      if ((m >> i) & 1) want = std::min(want, v[i]);
    EXPECT_EQ(simd::minOf(m, simd::load16(v)), want);
  }
}

TEST(Simd, LaneSphereAndPlaneTestsEqualTheScalarOnes) {
  Scene s = tt::testing::randomScene(60, 3);
  Plane wall;  // an axis plane the axis-parallel rays run along (zero denominators)
  wall.point = vec3(0.0f, 0.0f, 10.0f);
  wall.normal = vec3(0.0f, 0.0f, 1.0f);
  s.planes.push_back(wall);
  Sphere unit;  // tangent rays through their origin on it: q == 0 (both roots 0 in the scalar test)
  unit.center = vec3(0.0f);
  unit.radius = 1.0f;
  s.spheres.push_back(unit);
  std::vector<Ray> tangent;
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {1.0f, -1.0f}) {
      Ray r;
      r.org = vec3(0.0f);
      r.org[axis] = side;
      r.dir = vec3(0.0f);
      r.dir[(axis + 1) % 3] = -side;
      r.tMin = -1.0f;  // so that the roots at 0 count
      tangent.push_back(r);
    }
  for (SphereMethod method : {SphereMethod::Robust, SphereMethod::Naive}) {
    std::vector<Ray> rays = tt::testing::randomRays(s, 800, 5, 0.3f);
    const std::vector<Ray> edge = tt::testing::edgeRays(s, 1600, 6);
    rays.insert(rays.end(), edge.begin(), edge.end());
    rays.resize(rays.size() - 13);
    rays.insert(rays.end(), tangent.begin(), tangent.end());  // (a last packet of 9 lanes)
    size_t hits = 0;
    for (const Ray& r : rays)
      for (const Sphere& sp : s.spheres)
        hits += intersectSphere(method, r.org, r.dir, sp.center, sp.radius, r.tMin, r.tMax) < kInf;
    EXPECT_GT(hits, rays.size() / 4) << "the rays should hit spheres";
    EXPECT_EQ(expectLanesMatchScalar(s, rays, method),
              rays.size() * (s.spheres.size() + s.planes.size()));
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

// (Built at the build's -march: AVX-512, AVX2's halves, or, in the portable and dispatch builds,
// SSE's quarters.)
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
    simd::store16(out, A - B);
    for (int i = 0; i < 16; ++i) expectSameFloat(out[i], va[i] - b, "-", va[i], b);
    simd::store16(out, A * B);
    for (int i = 0; i < 16; ++i) expectSameFloat(out[i], va[i] * b, "*", va[i], b);
    // maxps/minps: the second operand unless the first is strictly greater (smaller).
    simd::store16(out, simd::maxNaNFirst(A, B));
    for (int i = 0; i < 16; ++i) expectSameFloat(out[i], va[i] > b ? va[i] : b, "max", va[i], b);
    simd::store16(out, simd::minNaNFirst(A, B));
    for (int i = 0; i < 16; ++i) expectSameFloat(out[i], va[i] < b ? va[i] : b, "min", va[i], b);
    const unsigned pick = 0xA5C3u ^ bitsOf(b);
    simd::store16(out, simd::select(pick, A, B));
    for (int i = 0; i < 16; ++i)
      expectSameFloat(out[i], (pick >> i) & 1 ? va[i] : b, "select", va[i], b);
    const unsigned lessEq = simd::lessEqualMask(A, B), greater = simd::greaterMask(A, B);
    for (int i = 0; i < 16; ++i) {
      EXPECT_EQ((lessEq >> i) & 1, unsigned(va[i] <= b)) << va[i] << " <= " << b;
      EXPECT_EQ((greater >> i) & 1, unsigned(va[i] > b)) << va[i] << " > " << b;
    }
    simd::store16(out, simd::copySign(A, B));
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
  const unsigned sign = simd::signMask(simd::load16(va));
  for (int i = 0; i < 16; ++i) EXPECT_EQ((sign >> i) & 1, unsigned(std::signbit(va[i]))) << va[i];
  alignas(64) int32_t idx[16];
  for (int i = 0; i < 16; ++i) idx[i] = (i * 7 + 3) % 16;
  simd::store16(out, simd::gather16(va, idx));
  for (int i = 0; i < 16; ++i) expectSameFloat(out[i], va[idx[i]], "gather", va[idx[i]], 0.0f);
  simd::store16(out, -simd::load16(va));
  for (int i = 0; i < 16; ++i) expectSameFloat(out[i], -va[i], "neg", va[i], 0.0f);
  EXPECT_EQ(simd::maxOf16(simd::load16(out)), inf);  // -(-inf)
}

// loadRecords16 (a packet's 16 rays into 8 lane vectors, as Lanes16 loads them): lane i of
// vector j is float j of record i, at an unaligned start too, bit for bit (NaN payloads, -0).
TEST(Simd, LoadRecords16TransposesSixteenRecords) {
  std::vector<float> buf(8 * 16 + 1);
  for (size_t k = 0; k < buf.size(); ++k) buf[k] = float(k) * 0.5f - 3.0f;
  buf[1 + 8 * 5 + 3] = -0.0f;
  buf[1 + 8 * 11 + 7] = std::bit_cast<float>(0x7fc01234u);
  for (const float* p : {buf.data(), buf.data() + 1}) {
    simd::f16 c[8];
    simd::loadRecords16(p, c);
    for (int j = 0; j < 8; ++j) {
      alignas(64) float out[16];
      simd::store16(out, c[j]);
      for (int i = 0; i < 16; ++i)
        EXPECT_EQ(std::bit_cast<uint32_t>(out[i]), std::bit_cast<uint32_t>(p[8 * i + j]))
            << "record " << i << " float " << j;
    }
  }
}

// loadRecordsAt: lane i of vector j is float j of the record at offset off[i], in any order and
// repeated (as loadShadePoints picks its found points' rays), bit for bit.
TEST(Simd, LoadRecordsAtTransposesRecordsAtOffsets) {
  std::vector<float> buf(8 * 40);
  for (size_t k = 0; k < buf.size(); ++k) buf[k] = float(k) * 0.25f - 7.0f;
  buf[8 * 33 + 6] = -0.0f;
  alignas(64) int32_t off[16];
  for (int i = 0; i < 16; ++i) off[i] = 8 * ((i * 7 + 3) % 37);
  off[9] = off[4];
  simd::f16 c[8];
  simd::loadRecordsAt(buf.data(), off, c);
  for (int j = 0; j < 8; ++j) {
    alignas(64) float out[16];
    simd::store16(out, c[j]);
    for (int i = 0; i < 16; ++i)
      EXPECT_EQ(std::bit_cast<uint32_t>(out[i]), std::bit_cast<uint32_t>(buf[size_t(off[i] + j)]))
          << "record " << i << " float " << j;
  }
}

// storeRecords16 writes what loadRecords16 reads: sixteen records of 8 floats, bit for bit, at
// an unaligned start too, leaving the floats around them alone.
TEST(Simd, StoreRecords16IsLoadRecords16Inverse) {
  std::vector<float> in(8 * 16);
  for (size_t k = 0; k < in.size(); ++k) in[k] = float(k) * 0.75f - 11.0f;
  in[8 * 3 + 5] = -0.0f;
  in[8 * 14 + 1] = std::bit_cast<float>(0x7fc04321u);
  simd::f16 c[8];
  simd::loadRecords16(in.data(), c);
  std::vector<float> out(8 * 16 + 2, 42.0f);
  simd::storeRecords16(c, out.data() + 1);
  EXPECT_EQ(out[0], 42.0f);
  EXPECT_EQ(out.back(), 42.0f);
  for (size_t k = 0; k < in.size(); ++k)
    EXPECT_EQ(std::bit_cast<uint32_t>(out[k + 1]), std::bit_cast<uint32_t>(in[k])) << k;
}

// A whole packet's lanes and a part packet's (lanes past m repeating its last ray) hold the
// same rays.
TEST(Simd, Lanes16LoadsWholeAndPartPacketsAlike) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-4.0f, 4.0f);
  std::vector<Ray> rays(16);
  for (Ray& r : rays)
    r = {vec3(u(rng), u(rng), u(rng)), vec3(u(rng), u(rng), u(rng)), u(rng), u(rng)};
  alignas(64) float t16[16], t15[16];
  const Lanes16 whole(rays.data(), 16, t16), part(rays.data(), 15, t15);
  alignas(64) float a[16], b[16];
  for (const auto& [x, y] : {std::pair{&whole.ox, &part.ox},
                             {&whole.oy, &part.oy},
                             {&whole.oz, &part.oz},
                             {&whole.dx, &part.dx},
                             {&whole.dy, &part.dy},
                             {&whole.dz, &part.dz},
                             {&whole.tmin, &part.tmin}}) {
    simd::store16(a, *x);
    simd::store16(b, *y);
    for (int i = 0; i < 15; ++i) EXPECT_EQ(a[i], b[i]) << i;
    EXPECT_EQ(b[15], b[14]);  // a part packet's idle lane repeats its last ray
  }
  for (int i = 0; i < 15; ++i) EXPECT_EQ(t16[i], t15[i]);
  EXPECT_EQ(t16[15], rays[15].tMax);
}

}  // namespace
}  // namespace tt
