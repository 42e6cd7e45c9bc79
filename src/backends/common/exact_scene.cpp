#include "backends/common/exact_scene.h"

namespace tt {

ExactScene::ExactScene(const Scene& scene) {
  for (const Sphere& s : scene.spheres) {
    spheres.push_back({exactPosition(s.center, s.centerExact), double(s.radius)});
    casts.push_back(s.castShadow);
  }
  for (const Plane& p : scene.planes) {
    planes.push_back({exactPosition(p.point, p.pointExact), glm::normalize(dvec3(p.normal))});
    casts.push_back(p.castShadow);
  }
}

double ExactScene::hitOf(uint32_t id, const dvec3& o, const dvec3& d, double tMin, double tMax,
                         uint32_t self) const {
  if (isPlane(id)) {
    if (id == self) return exact::kNone;
    const Flat& p = planes[id - spheres.size()];
    return exact::intersectPlane(o, d, p.point, p.normal, tMin, tMax);
  }
  const Ball& s = spheres[id];
  if (id == self) return exact::leaveSphere(o, d, s.center, tMax);
  return exact::intersectSphere(o, d, s.center, s.radius, tMin, tMax);
}

bool ExactScene::closest(const dvec3& o, const dvec3& d, double tMin, double tMax, uint32_t self,
                         ExactHit& hit) const {
  ExactHit best{tMax, UINT32_MAX};
  const uint32_t n = uint32_t(casts.size());
  for (uint32_t id = 0; id < n; ++id) {
    const double t = hitOf(id, o, d, tMin, best.t, self);
    if (t < best.t) best = {t, id};
  }
  if (best.object == UINT32_MAX) return false;
  hit = best;
  return true;
}

bool ExactScene::occluded(const dvec3& o, const dvec3& d, double tMin, double tMax, uint32_t self) const {
  const uint32_t n = uint32_t(casts.size());
  for (uint32_t id = 0; id < n; ++id)
    if (casts[id] && hitOf(id, o, d, tMin, tMax, self) < exact::kNone) return true;
  return false;
}

}  // namespace tt
