// core/offset.h's one-float steps: nextFloatUp/Down against std::nextafter, and stepAway (the
// branch-free form surfaceLanes uses) against them, on the special values and random bits.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/offset.h"

namespace tt {
namespace {

uint32_t bitsOf(float v) {
  return std::bit_cast<uint32_t>(v);
}

// The floats where the steps have special cases, and their neighbours.
std::vector<float> specialValues() {
  constexpr float inf = std::numeric_limits<float>::infinity();
  std::vector<float> v;
  for (uint32_t b : {0x00000000u, 0x80000000u, 0x00000001u, 0x80000001u, 0x007fffffu, 0x00800000u,
                     0x7f7fffffu, 0xff7fffffu, 0x7f800000u, 0xff800000u, 0x7fc00000u, 0xffc00001u,
                     0x7f800001u, 0x3f800000u, 0xbf800000u})
    v.push_back(std::bit_cast<float>(b));
  v.push_back(inf);
  v.push_back(-inf);
  return v;
}

TEST(Offset, NextFloatUpAndDownAreNextafter) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  for (float v : specialValues()) {
    if (std::isnan(v)) {
      EXPECT_EQ(bitsOf(nextFloatUp(v)), bitsOf(v));
      EXPECT_EQ(bitsOf(nextFloatDown(v)), bitsOf(v));
      continue;
    }
    EXPECT_EQ(bitsOf(nextFloatUp(v)), bitsOf(std::nextafter(v, inf))) << bitsOf(v);
    EXPECT_EQ(bitsOf(nextFloatDown(v)), bitsOf(std::nextafter(v, -inf))) << bitsOf(v);
  }
}

// stepAway(v, offset) = offset > 0 ? nextFloatUp(v) : offset < 0 ? nextFloatDown(v) : v, bit for
// bit, NaN payloads and signed zeros included.
TEST(Offset, StepAwayIsTheStepTheOffsetsSignPicks) {
  const auto expected = [](float v, float offset) {
    return offset > 0.0f ? nextFloatUp(v) : offset < 0.0f ? nextFloatDown(v) : v;
  };
  std::vector<float> values = specialValues();
  std::mt19937 rng(12);
  for (int i = 0; i < 200000; ++i) values.push_back(std::bit_cast<float>(uint32_t(rng())));
  const float offsets[] = {1.0f,
                           -1.0f,
                           0.0f,
                           -0.0f,
                           std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(),
                           std::numeric_limits<float>::denorm_min(),
                           -std::numeric_limits<float>::denorm_min()};
  for (float v : values)
    for (float offset : offsets)
      ASSERT_EQ(bitsOf(stepAway(v, offset)), bitsOf(expected(v, offset)))
          << "v bits " << std::hex << bitsOf(v) << " offset " << offset;
}

}  // namespace
}  // namespace tt
