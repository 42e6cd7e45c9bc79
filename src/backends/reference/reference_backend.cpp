#include "backends/reference/reference_backend.h"

#include <cmath>

#include "backends/common/exact_scene.h"

namespace tt {

namespace {

// The double interval of a float ray: (tMin, tMax) as given, kInf as infinity.
double limit(float t) { return std::isinf(t) ? exact::kNone : double(t); }

class ReferenceBackend final : public Backend {
 public:
  explicit ReferenceBackend(const Scene& scene) : exact_(scene) {}
  std::string name() const override { return "reference"; }

  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    if (counters) counters->objectTests += exact_.casts.size();
    ExactHit h;
    const dvec3 d = glm::normalize(dvec3(ray.dir));
    if (!exact_.closest(dvec3(ray.org), d, ray.tMin, limit(ray.tMax), UINT32_MAX, h)) return false;
    const float t = float(h.t);
    if (!(t > ray.tMin && t < ray.tMax)) return false;  // rounded out of the float interval
    hit = Hit{t, h.object};
    return true;
  }

  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    if (counters) counters->objectTests += exact_.casts.size();
    const dvec3 d = glm::normalize(dvec3(ray.dir));
    return exact_.occluded(dvec3(ray.org), d, ray.tMin, limit(ray.tMax), UINT32_MAX);
  }

 private:
  ExactScene exact_;
};

}  // namespace

std::unique_ptr<Backend> makeReferenceBackend(const Scene& scene, const Options& options) {
  (void)options;
  return std::make_unique<ReferenceBackend>(scene);
}

}  // namespace tt
