// Math types for twintrace: GLM vectors, rays and the plain hit record.
#pragma once

#include <bit>
#include <cstdint>
#include <glm/glm.hpp>
#include <limits>

namespace tt {

using vec3 = glm::vec3;
using dvec3 = glm::dvec3;

// c ? a : b in integer operations, which GCC does not turn back into a branch around the
// arithmetic that feeds or follows it (a branch keeps a loop from vectorizing).
inline float blend(bool c, float a, float b) {
  const uint32_t m = 0u - uint32_t(c);
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & m) | (std::bit_cast<uint32_t>(b) & ~m));
}

inline constexpr float kInf = std::numeric_limits<float>::infinity();

// A ray with its valid parameter interval (tMin, tMax).
struct Ray {
  vec3 org{0.0f};
  vec3 dir{0.0f, 0.0f, 1.0f};  // unit length
  float tMin = 0.0f;
  float tMax = kInf;
};

// What a backend returns: plain data only. Shading is computed afterwards by shared code.
struct Hit {
  float t = kInf;
  uint32_t object = UINT32_MAX;  // object id: spheres first (Scene::spheres), then planes
};

}  // namespace tt
