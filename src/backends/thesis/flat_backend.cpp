#include "backends/thesis/flat_backend.h"

#include "backends/common/primary_frame.h"
#include "backends/common/primitives.h"

namespace tt {

namespace {

class FlatBackend final : public StructureBackend {
 public:
  FlatBackend(const Scene& scene, const Options& options)
      : StructureBackend(scene, options) {}

  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    return prims_.anyPrecise ? closest<true>(ray, hit, counters) : closest<false>(ray, hit, counters);
  }

  // One branch per ray on Primitives::anyPrecise, not one per sphere test.
  template <bool kAnyPrecise>
  bool closest(const Ray& ray, Hit& hit, TraceCounters* counters) const {
    Hit best;
    best.t = ray.tMax;
    bool found = false;
    for (uint32_t i = 0; i < prims_.spheres.size(); ++i) found |= test<kAnyPrecise>(ray, i, best);
    if (counters) counters->objectTests += prims_.spheres.size();
    found |= prims_.intersectPlanes(ray, best, counters);
    if (found) hit = best;
    return found;
  }

  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    uint32_t object;
    return occluder(ray, object, counters);
  }

  bool occluder(const Ray& ray, uint32_t& object, TraceCounters* counters) const override {
    return prims_.anyPrecise ? any<true>(ray, object, counters) : any<false>(ray, object, counters);
  }

  template <bool kAnyPrecise>
  bool any(const Ray& ray, uint32_t& object, TraceCounters* counters) const {
    for (uint32_t i = 0; i < prims_.spheres.size(); ++i) {
      if (!prims_.casts[i]) continue;
      if (counters) ++counters->objectTests;
      const SphereData& s = prims_.spheres[i];
      if (prims_.hitSphereIf<kAnyPrecise>(i, s, ray, ray.tMin, ray.tMax) < kInf) {
        object = i;
        return true;
      }
    }
    object = UINT32_MAX;
    return prims_.occludedByPlanes(ray, counters);
  }

  std::string name() const override { return "thesis"; }

 private:
  template <bool kAnyPrecise>
  bool test(const Ray& ray, uint32_t i, Hit& best) const {
    const SphereData& s = prims_.spheres[i];
    const float t = prims_.hitSphereIf<kAnyPrecise>(i, s, ray, ray.tMin, best.t);
    if (t >= best.t) return false;
    best = Hit{t, i};
    return true;
  }

};

}  // namespace

std::unique_ptr<Backend> makeFlatBackend(const Scene& scene, const Options& options) {
  return std::make_unique<FlatBackend>(scene, options);
}

}  // namespace tt
