#include "backends/common/primitives.h"

#include <algorithm>

#include "core/error.h"

namespace tt {

Primitives::Primitives(const Scene& scene, const Options& options) : method(options.render.sphereMethod) {
  spheres.reserve(scene.spheres.size());
  casts.reserve(scene.spheres.size() + scene.planes.size());
  for (const Sphere& s : scene.spheres) {
    spheres.push_back({s.center, s.radius});
    casts.push_back(s.castShadow);
    anyPrecise |= testedInDouble(s, method);
  }
  if (anyPrecise) {
    for (const Sphere& s : scene.spheres) {
      precise.push_back(testedInDouble(s, method));
      exactCenters.push_back(exactPosition(s.center, s.centerExact));
    }
  }
  for (const Plane& p : scene.planes) {
    planes.push_back({p.point, p.normal});
    casts.push_back(p.castShadow);
  }
}

bool Primitives::intersectPlanes(const Ray& ray, Hit& hit, TraceCounters* counters) const {
  bool found = false;
  const uint32_t base = uint32_t(spheres.size());
  for (uint32_t i = 0; i < planes.size(); ++i) {
    const float t = intersectPlane(ray.org, ray.dir, planes[i].point, planes[i].normal, ray.tMin,
                                   std::min(ray.tMax, hit.t));
    if (t < hit.t) {
      hit = Hit{t, base + i};
      found = true;
    }
  }
  if (counters) counters->objectTests += planes.size();
  return found;
}

bool Primitives::occludedByPlanes(const Ray& ray, TraceCounters* counters) const {
  const uint32_t base = uint32_t(spheres.size());
  for (uint32_t i = 0; i < planes.size(); ++i) {
    if (!casts[base + i]) continue;
    if (counters) ++counters->objectTests;
    if (intersectPlane(ray.org, ray.dir, planes[i].point, planes[i].normal, ray.tMin, ray.tMax) < kInf)
      return true;
  }
  return false;
}

}  // namespace tt
