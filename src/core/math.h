// Math types for twintrace: GLM vectors, rays and the plain hit record.
#pragma once

#include <cstdint>
#include <limits>

#include <glm/glm.hpp>

namespace tt {

using vec3 = glm::vec3;
using dvec3 = glm::dvec3;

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
