// core/pow.h's powPositive, the Phong highlight's x^y on every path: within one ulp of the exact
// (double) value and correctly rounded nearly always, on the shading's inputs (x in (0, 1],
// shininess 0-200, whole and not) and on the whole float range of x; its edges (x = 1, y = 0,
// x <= 0, NaN, subnormal, results past the float range); and the same bits from a loop the
// compiler vectorizes as from the scalar calls (the lanes and the tracer must agree).
#include <gtest/gtest.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/pow.h"

namespace tt {
namespace {

// |got - exact| in units of the last place at float(exact).
double ulps(float got, double exact) {
  const float near = float(exact);
  const float up = std::nextafter(std::abs(near), std::numeric_limits<float>::infinity());
  return std::abs(double(got) - exact) / (double(up) - double(std::abs(near)));
}

// Over n pairs: the worst error in ulps and how many results are not float(exact).
struct Accuracy {
  double worst = 0;
  int64_t misrounded = 0, n = 0;
};

template <class Make>
Accuracy accuracyOver(int n, Make make) {
  std::mt19937 rng(20261225);
  Accuracy a;
  for (int i = 0; i < n; ++i) {
    const auto [x, y] = make(rng);
    const double exact = std::pow(double(x), double(y));
    if (exact < 0x1p-125 || exact > 0x1p126) continue;  // the edges have their own test
    const float got = powPositive(x, y);
    a.worst = std::max(a.worst, ulps(got, exact));
    a.misrounded += got != float(exact);
    ++a.n;
  }
  return a;
}

TEST(Pow, WithinOneUlpAndCorrectlyRoundedOnShadingInputs) {
  const Accuracy a = accuracyOver(2000000, [](std::mt19937& g) {
    std::uniform_real_distribution<float> ux(0.0f, 1.0f), uy(0.0f, 200.0f);
    float x = ux(g), y = uy(g);
    if (g() % 3 == 0) y = std::floor(y);     // whole shininess, as the scenes have
    if (g() % 4 == 0) x = 1.0f - x * 1e-3f;  // r·v near 1: the highlight's centre
    return std::pair{x, y};
  });
  EXPECT_GT(a.n, 1000000);
  EXPECT_LE(a.worst, 1.0);
  EXPECT_LE(a.misrounded, a.n / 10000) << a.misrounded << " of " << a.n;
}

TEST(Pow, WithinOneUlpOverTheWholeRangeOfX) {
  const Accuracy a = accuracyOver(1000000, [](std::mt19937& g) {
    std::uniform_int_distribution<uint32_t> bits(0x00800000u, 0x7f7fffffu);  // positive normals
    std::uniform_real_distribution<float> uy(-4.0f, 4.0f);
    return std::pair{std::bit_cast<float>(bits(g)), uy(g)};
  });
  EXPECT_GT(a.n, 100000);
  EXPECT_LE(a.worst, 1.0);
  EXPECT_LE(a.misrounded, a.n / 10000) << a.misrounded << " of " << a.n;
}

TEST(Pow, Edges) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (float y : {0.0f, 1.0f, 7.5f, 128.0f, -3.0f}) EXPECT_EQ(powPositive(1.0f, y), 1.0f) << y;
  for (float x : {0x1p-126f, 0.25f, 0.999f, 1.0f, 3.0f, 1e30f}) {
    EXPECT_EQ(powPositive(x, 0.0f), 1.0f) << x;
    EXPECT_EQ(powPositive(x, 1.0f), x) << x;
  }
  EXPECT_EQ(powPositive(0.5f, 2.0f), 0.25f);
  EXPECT_EQ(powPositive(2.0f, 10.0f), 1024.0f);
  EXPECT_EQ(powPositive(0.5f, 126.0f), 0x1p-126f);
  for (float x : {0.0f, -0.0f, -0.5f, -2.0f, nan, 0x1p-127f, 0x1p-149f})
    EXPECT_EQ(powPositive(x, 2.0f), 0.0f) << x;
  EXPECT_EQ(powPositive(0.5f, 200.0f), 0.0f);  // 2^-200: below the float range
  EXPECT_EQ(powPositive(1e-30f, 1e6f), 0.0f);
  EXPECT_EQ(powPositive(2.0f, 200.0f), inf);
  EXPECT_EQ(powPositive(0.5f, -200.0f), inf);
}

// Sixteen lanes at a time, as phongLanes' loop (vectorized at -O3, the Release builds'; an -O2
// build such as the asan preset's compares scalar with scalar), against one call at a time
// through a pointer the compiler cannot see into.
void powLanes(const float* __restrict x, const float* __restrict y, float* __restrict out) {
  for (int k = 0; k < 16; ++k) out[k] = powPositive(x[k], y[k]);
}

float (*volatile scalarPow)(float, float) = [](float x, float y) { return powPositive(x, y); };

int lanesThatDiffer(const std::vector<float>& x, const std::vector<float>& y) {
  std::vector<float> out(x.size());
  for (size_t k = 0; k < x.size(); k += 16) powLanes(&x[k], &y[k], &out[k]);
  int differ = 0;
  for (size_t k = 0; k < x.size(); ++k)
    differ += std::bit_cast<uint32_t>(out[k]) != std::bit_cast<uint32_t>(scalarPow(x[k], y[k]));
  return differ;
}

TEST(Pow, TheVectorizedLoopGivesTheScalarBits) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> ux(-0.1f, 1.1f), uy(0.0f, 300.0f);
  const int n = 16 * 6250;
  std::vector<float> x(n), y(n);
  for (int k = 0; k < n; ++k) x[k] = ux(rng), y[k] = uy(rng);
  x[5] = 0.0f, x[6] = std::numeric_limits<float>::quiet_NaN(), x[7] = 0x1p-130f, x[8] = 1.0f;
  EXPECT_EQ(lanesThatDiffer(x, y), 0);
  // and under the render threads' flush-to-zero and denormals-are-zero
  const unsigned csr = _mm_getcsr();
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  const int underFtz = lanesThatDiffer(x, y);
  _mm_setcsr(csr);
  EXPECT_EQ(underFtz, 0);
}

}  // namespace
}  // namespace tt
