#include "backends/thesis/thesis_backend.h"

#include "backends/primitives.h"

namespace tt {

namespace {

class ThesisBackend final : public Backend {
 public:
  ThesisBackend(const Scene& scene, const Config& config) : prims_(scene, config) {}

  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    Hit best;
    best.t = ray.tMax;
    bool found = false;
    for (uint32_t i = 0; i < prims_.spheres.size(); ++i) {
      const SphereData& s = prims_.spheres[i];
      const float t = intersectSphere(prims_.method, ray.org, ray.dir, s.center, s.radius, ray.tMin, best.t);
      if (t < best.t) {
        best = Hit{t, i, 0};
        found = true;
      }
    }
    if (counters) counters->objectTests += prims_.spheres.size();
    found |= prims_.intersectPlanes(ray, best, counters);
    if (found) hit = best;
    return found;
  }

  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    for (uint32_t i = 0; i < prims_.spheres.size(); ++i) {
      if (!prims_.casts[i]) continue;
      if (counters) ++counters->objectTests;
      const SphereData& s = prims_.spheres[i];
      if (intersectSphere(prims_.method, ray.org, ray.dir, s.center, s.radius, ray.tMin, ray.tMax) < kInf)
        return true;
    }
    return prims_.occludedByPlanes(ray, counters);
  }

  std::string name() const override { return "thesis"; }

 private:
  Primitives prims_;
};

}  // namespace

std::unique_ptr<Backend> makeThesisBackend(const Scene& scene, const Config& config) {
  return std::make_unique<ThesisBackend>(scene, config);
}

}  // namespace tt
