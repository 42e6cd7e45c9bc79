#include "render/lighting.h"

#include <algorithm>
#include <cmath>

namespace tt {

static float distanceToObject(const Scene& scene, uint32_t object, const vec3& p) {
  if (scene.isPlane(object)) {
    const Plane& pl = scene.plane(object);
    return std::fabs(glm::dot(p - pl.point, pl.normal));
  }
  const Sphere& s = scene.spheres[object];
  return std::max(0.0f, glm::length(p - s.center) - s.radius);
}

LightReach::LightReach(const Scene& scene) : lights_(scene.lights.size()) {
  const uint32_t n = scene.objectCount();
  reaches_.assign(size_t(n) * lights_, 0);
  any_.assign(n, 0);
  ambient_.assign(n, Color(0.0f));
  for (uint32_t o = 0; o < n; ++o) {
    const Material& m = scene.materials[scene.materialOf(o)];
    for (size_t l = 0; l < lights_; ++l) {
      const Light& light = scene.lights[l];
      // Padded by a relative 1e-4 so float rounding in the per-point test never disagrees.
      const bool r = distanceToObject(scene, o, light.position) <= light.range * (1.0f + 1e-4f);
      reaches_[o * lights_ + l] = r;
      any_[o] |= r;
      ambient_[o] += light.ambient * m.ambient;
    }
  }
}

uint64_t LightReach::unlitCount() const {
  uint64_t n = 0;
  for (uint8_t a : any_) n += !a;
  return n;
}

}  // namespace tt
