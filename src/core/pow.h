// x^y in float for the Phong highlight, one function for every path: the scalar tracer calls it
// ray by ray and the SoA lanes in a loop that the compiler vectorizes (no libm call, no table, no
// branch), so both give the same bits on every ISA (-ffp-contract=off: no fused steps).
#pragma once

#include <bit>
#include <cstdint>

#include "core/math.h"

namespace tt {

// x^y for 2^-126 <= x < inf and finite y; 0 where x is smaller (subnormal, which the render
// threads read as 0 anyway: denormals-are-zero), 0 or negative, or NaN. Results below 2^-126 are
// 0 (or a subnormal within an ulp), those above 2^127 inf. Evaluated in double (log by the atanh
// series on x's mantissa in [sqrt 1/2, sqrt 2), 2^f by its Taylor series on |f| <= 1/2, each within
// ~1e-14 relative) and rounded to float once, so it is within 1 ulp of the exact value (std::pow's
// powf is within 0.82 ulp).
inline float powPositive(float x, float y) {
  const uint32_t bits = std::bit_cast<uint32_t>(x);
  // bits = 2^e * m with m in [sqrt 1/2, sqrt 2): e from the bits' distance to sqrt(1/2)'s
  const uint32_t shifted = bits - 0x3f3504f3u;
  const int32_t e = int32_t(shifted) >> 23;
  const double m = double(std::bit_cast<float>(bits - (shifted & 0xff800000u)));
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;  // ln m = 2 atanh(s), |s| <= 0.1716
  double p = 1.0 / 15.0;
  p = p * s2 + 1.0 / 13.0, p = p * s2 + 1.0 / 11.0, p = p * s2 + 1.0 / 9.0;
  p = p * s2 + 1.0 / 7.0, p = p * s2 + 1.0 / 5.0, p = p * s2 + 1.0 / 3.0, p = p * s2 + 1.0;
  constexpr double kLog2e = 1.4426950408889634, kLn2 = 0.6931471805599453;
  const double z = double(y) * (double(e) + 2.0 * s * p * kLog2e);  // y log2 x
  const float zf = float(z);  // (the checks in float: 32-bit masks, as x's)
  const bool under = !(zf >= -126.0f), over = zf > 127.0f;  // NaN z (never for 0 < x) as under
  // No select on z itself (the vectorizer would meet a branch): huge or NaN z make a NaN q below,
  // which the selects at the end replace, and n is clamped only for its conversion to int.
  const double n = (z + 0x1.8p52) - 0x1.8p52;  // z rounded to an integer, |z - n| <= 1/2
  const double u = (z - n) * kLn2;             // 2^(z - n) = e^u, |u| <= 0.3466
  double q = 1.0 / 39916800.0;                 // e^u to u^11 / 11!
  q = q * u + 1.0 / 3628800.0, q = q * u + 1.0 / 362880.0, q = q * u + 1.0 / 40320.0;
  q = q * u + 1.0 / 5040.0, q = q * u + 1.0 / 720.0, q = q * u + 1.0 / 120.0;
  q = q * u + 1.0 / 24.0, q = q * u + 1.0 / 6.0, q = q * u + 0.5, q = q * u + 1.0;
  q = q * u + 1.0;
  const float nf = float(n), nc = blend(nf < -126.0f, -126.0f, blend(nf > 127.0f, 127.0f, nf));
  const int32_t ni = int32_t(blend(nc == nc, nc, 0.0f));  // clamped (NaN: 0) before converting
  const float scale = std::bit_cast<float>(uint32_t(ni + 127) << 23);  // 2^n, exact
  const float r = float(q) * scale;  // exact unless subnormal: float(q) is the one rounding
  return blend((x >= 0x1p-126f) & !under, blend(over, kInf, r), 0.0f);
}

}  // namespace tt
