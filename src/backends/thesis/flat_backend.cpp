#include "backends/thesis/flat_backend.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "backends/common/extents.h"
#include "backends/common/primitives.h"
#include "core/frustum.h"

namespace tt {

namespace {

struct FlatOptions {
  bool precompute = false;  // §3.1
  bool cull = false;        // §5.3
  bool cone = true;         // Bloom's cone pre-test
  bool extents = false;     // §6.1
  bool sorted = false;      // §6.1, depth-sorted early exit
};

class FlatBackend final : public Backend {
 public:
  FlatBackend(const Scene& scene, const Config& config) : scene_(scene), prims_(scene, config) {
    opt_.precompute = config.flag("primary.precompute");
    opt_.cull = config.flag("viewfrustumculling.use");
    opt_.cone = config.flag("viewfrustumculling.cone");
    opt_.extents = config.flag("projectionextents.value");
    opt_.sorted = config.flag("projectionextents.sorted");
  }

  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    Hit best;
    best.t = ray.tMax;
    bool found = false;
    for (uint32_t i = 0; i < prims_.spheres.size(); ++i) found |= test(ray, i, best);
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
    for (uint32_t i = 0; i < prims_.spheres.size(); ++i) {
      if (!prims_.casts[i]) continue;
      if (counters) ++counters->objectTests;
      const SphereData& s = prims_.spheres[i];
      if (intersectSphere(prims_.method, ray.org, ray.dir, s.center, s.radius, ray.tMin, ray.tMax) < kInf) {
        object = i;
        return true;
      }
    }
    object = UINT32_MAX;
    return prims_.occludedByPlanes(ray, counters);
  }

  std::string name() const override { return "thesis"; }

  FrameReport beginFrame(const FrameView& view) override {
    view_ = view;
    terms_.clear();
    for (const SphereData& s : prims_.spheres) terms_.push_back(sphereTerms(view.eye, s.center, s.radius));
    visible_.clear();
    const Frustum frustum(view);
    for (uint32_t i = 0; i < prims_.spheres.size(); ++i) {
      const SphereData& s = prims_.spheres[i];
      const bool out = opt_.cull && ((opt_.cone && frustum.coneCulls(s.center, s.radius)) ||
                                     frustum.planesCull(s.center, s.radius));
      if (!out) visible_.push_back(i);
    }
    rects_.clear();
    if (opt_.extents) buildRects(view);
    return FrameReport{prims_.spheres.size() - visible_.size()};
  }

  void intersectPrimary(const Ray* rays, Hit* hits, bool* found, int n,
                        TraceCounters* counters) const override {
    if (opt_.extents) return primaryWithExtents(rays, hits, found, n, counters);
    for (int k = 0; k < n; ++k) {
      if (rays[k].org != view_.eye) {
        found[k] = intersect(rays[k], hits[k], counters);
        continue;
      }
      Hit best;
      best.t = rays[k].tMax;
      bool f = false;
      for (uint32_t i : visible_) f |= testPrimary(rays[k], i, best);
      if (counters) counters->objectTests += visible_.size();
      f |= prims_.intersectPlanes(rays[k], best, counters);
      if (f) hits[k] = best;
      found[k] = f;
    }
  }

 private:
  bool test(const Ray& ray, uint32_t i, Hit& best) const {
    const SphereData& s = prims_.spheres[i];
    const float t = intersectSphere(prims_.method, ray.org, ray.dir, s.center, s.radius, ray.tMin, best.t);
    if (t >= best.t) return false;
    best = Hit{t, i};
    return true;
  }

  // A primary ray (origin = eye): the per-frame terms when switched on, else the full formula.
  bool testPrimary(const Ray& ray, uint32_t i, Hit& best) const {
    if (!opt_.precompute) return test(ray, i, best);
    const float t = intersectSphere(prims_.method, terms_[i], ray.dir, ray.tMin, best.t);
    if (t >= best.t) return false;
    best = Hit{t, i};
    return true;
  }

  void buildRects(const FrameView& view) {
    std::vector<uint8_t> isVisible(prims_.spheres.size(), 0);
    for (uint32_t i : visible_) isVisible[i] = 1;
    for (const ScreenRect& r : projectExtents(scene_, view))
      if (isVisible[r.object]) rects_.push_back(r);
    if (opt_.sorted)
      std::stable_sort(rects_.begin(), rects_.end(),
                       [](const ScreenRect& a, const ScreenRect& b) { return a.depth < b.depth; });
  }

  // Sorted extents visit spheres out of index order: a sphere hit at exactly the best t still
  // wins when its index is lower, as it does in the index-order loop.
  bool testPrimaryTie(const Ray& ray, uint32_t i, Hit& best) const {
    const float tMax = std::nextafter(best.t, kInf);
    const float t = opt_.precompute
                        ? intersectSphere(prims_.method, terms_[i], ray.dir, ray.tMin, tMax)
                        : intersectSphere(prims_.method, ray.org, ray.dir, prims_.spheres[i].center,
                                          prims_.spheres[i].radius, ray.tMin, tMax);
    if (t >= ray.tMax || t > best.t || (t == best.t && i > best.object)) return false;
    best = Hit{t, i};
    return true;
  }

  void primaryWithExtents(const Ray* rays, Hit* hits, bool* found, int n,
                          TraceCounters* counters) const {
    thread_local std::vector<int> px, py;
    thread_local std::vector<const ScreenRect*> tile;  // rectangles overlapping these rays
    px.resize(size_t(n)), py.resize(size_t(n)), tile.clear();
    int x0 = view_.width, x1 = -1, y0 = view_.height, y1 = -1;
    for (int k = 0; k < n; ++k) {
      float fx, fy;
      pixelOf(view_, rays[k].dir, fx, fy);
      px[k] = int(std::lround(fx)), py[k] = int(std::lround(fy));
      x0 = std::min(x0, px[k]), x1 = std::max(x1, px[k]);
      y0 = std::min(y0, py[k]), y1 = std::max(y1, py[k]);
    }
    for (const ScreenRect& r : rects_)
      if (r.x1 >= x0 && r.x0 <= x1 && r.y1 >= y0 && r.y0 <= y1) tile.push_back(&r);
    for (int k = 0; k < n; ++k) {
      if (rays[k].org != view_.eye) {  // extents hold for rays from the eye only
        found[k] = intersect(rays[k], hits[k], counters);
        continue;
      }
      Hit best;
      best.t = rays[k].tMax;
      bool f = false;
      uint64_t tests = 0;
      for (const ScreenRect* r : tile) {
        if (opt_.sorted && r->depth > best.t) break;  // nothing later can be nearer
        if (px[k] < r->x0 || px[k] > r->x1 || py[k] < r->y0 || py[k] > r->y1) continue;
        ++tests;
        f |= opt_.sorted ? testPrimaryTie(rays[k], r->object, best) : testPrimary(rays[k], r->object, best);
      }
      if (counters) counters->objectTests += tests;
      f |= prims_.intersectPlanes(rays[k], best, counters);
      if (f) hits[k] = best;
      found[k] = f;
    }
  }

  const Scene& scene_;
  Primitives prims_;
  FlatOptions opt_;
  FrameView view_;
  std::vector<SphereTerms> terms_;
  std::vector<uint32_t> visible_;
  std::vector<ScreenRect> rects_;
};

}  // namespace

std::unique_ptr<Backend> makeFlatBackend(const Scene& scene, const Config& config) {
  return std::make_unique<FlatBackend>(scene, config);
}

}  // namespace tt
