// Origins of secondary rays: moved off the surface so they do not hit it again (shadow acne).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "core/math.h"

namespace tt {

enum class OffsetMethod { None, Epsilon, IntegerUlp };

// Ray Tracing Gems ch. 6 (Wächter & Binder): move p along n by a number of ulps that scales
// with |p|, and by a fixed absolute amount close to the origin. n points to the side the new
// ray leaves towards.
inline vec3 offsetRayOrigin(const vec3& p, const vec3& n) {
  constexpr float kOrigin = 1.0f / 32.0f;
  constexpr float kFloatScale = 1.0f / 65536.0f;
  constexpr float kIntScale = 256.0f;
  vec3 out;
  for (int i = 0; i < 3; ++i) {
    const int32_t ofi = static_cast<int32_t>(kIntScale * n[i]);
    const int32_t bits = std::bit_cast<int32_t>(p[i]);
    const float pi = std::bit_cast<float>(bits + (p[i] < 0.0f ? -ofi : ofi));
    out[i] = std::fabs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : pi;
  }
  return out;
}

inline vec3 offsetRayOrigin(OffsetMethod m, const vec3& p, const vec3& n, float epsilon) {
  switch (m) {
    case OffsetMethod::None: return p;
    case OffsetMethod::Epsilon: return p + epsilon * n;
    case OffsetMethod::IntegerUlp: return offsetRayOrigin(p, n);
  }
  return p;
}

}  // namespace tt
