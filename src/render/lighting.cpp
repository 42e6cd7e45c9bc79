#include "render/lighting.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tt {

// Distance from p to the nearest point of the object, in double, and the size of the numbers
// involved (float rounding of hit points and of the per-point test scales with it).
static double distanceToObject(const Scene& scene, uint32_t object, const vec3& p, double& scale) {
  const dvec3 q(p);
  if (scene.isPlane(object)) {
    const Plane& pl = scene.plane(object);
    scale = glm::length(q) + glm::length(dvec3(pl.point));
    return std::fabs(glm::dot(q - dvec3(pl.point), dvec3(pl.normal)));
  }
  const Sphere& s = scene.spheres[object];
  scale = glm::length(q) + glm::length(dvec3(s.center)) + s.radius;
  return std::max(0.0, glm::length(q - dvec3(s.center)) - double(s.radius));
}

// Whether the light can reach some point of the object. Conservative: the per-point test runs
// in float on rounded hit points, so the range is padded by a relative 1e-4 and by float
// rounding at the scale of the coordinates.
static bool mayReach(const Scene& scene, uint32_t object, const Light& light) {
  double scale = 0.0;
  const double d = distanceToObject(scene, object, light.position, scale);
  const double pad =
      1e-4 * light.range + 16.0 * double(std::numeric_limits<float>::epsilon()) * scale;
  return d <= double(light.range) + pad;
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
      const bool r = mayReach(scene, o, light);
      reaches_[o * lights_ + l] = r;
      any_[o] |= r;
      ambient_[o] += light.ambient * m.ambient;
    }
  }
  if (lights_ > 32) return;
  mask_.assign(n, 0u);
  for (uint32_t o = 0; o < n; ++o)
    for (size_t l = 0; l < lights_; ++l)
      if (any_[o] && reaches_[o * lights_ + l]) mask_[o] |= 1u << l;
}

uint64_t LightReach::unlitCount() const {
  uint64_t n = 0;
  for (uint8_t a : any_) n += !a;
  return n;
}

}  // namespace tt
