#include "backends/common/primary_frame.h"

#include <algorithm>
#include <cmath>

#include "core/frustum.h"

namespace tt {

PrimaryOptions::PrimaryOptions(const Config& config)
    : precompute(config.flag("primary.precompute")),
      cull(config.flag("viewfrustumculling.use")),
      cone(config.flag("viewfrustumculling.cone")),
      extents(config.flag("projectionextents.value")),
      sorted(config.flag("projectionextents.sorted")) {}

PrimaryFrame::PrimaryFrame(const Scene& scene, const Primitives& prims, const PrimaryOptions& opt,
                           const FrameView& view)
    : prims_(prims), opt_(opt), view_(view) {
  if (opt.precompute) {
    terms_.reserve(prims.spheres.size());
    for (const SphereData& s : prims.spheres) terms_.push_back(sphereTerms(view.eye, s.center, s.radius));
  }
  const Frustum frustum(view);
  std::vector<uint8_t> isVisible(prims.spheres.size(), 0);
  for (uint32_t i = 0; i < prims.spheres.size(); ++i) {
    const SphereData& s = prims.spheres[i];
    const bool out = opt.cull && ((opt.cone && frustum.coneCulls(s.center, s.radius)) ||
                                  frustum.planesCull(s.center, s.radius));
    if (!out) visible_.push_back(i), isVisible[i] = 1;
  }
  report.culledObjects = prims.spheres.size() - visible_.size();
  if (!opt.extents) return;
  for (const ScreenRect& r : projectExtents(scene, view))
    if (isVisible[r.object]) rects_.push_back(r);
  if (opt.sorted)
    std::stable_sort(rects_.begin(), rects_.end(),
                     [](const ScreenRect& a, const ScreenRect& b) { return a.depth < b.depth; });
}

// A primary ray (origin = eye): the per-frame terms when switched on, else the full formula.
bool PrimaryFrame::test(const Ray& ray, uint32_t i, Hit& best) const {
  const SphereData& s = prims_.spheres[i];
  const float t = opt_.precompute && !prims_.isPrecise(i)
                      ? intersectSphere(prims_.method, terms_[i], ray.dir, ray.tMin, best.t)
                      : prims_.hitSphere(i, s, ray, ray.tMin, best.t);
  if (t >= best.t) return false;
  best = Hit{t, i};
  return true;
}

// Sorted extents visit spheres out of index order: a sphere hit at exactly the best t still
// wins when its index is lower, as it does in the index-order loop.
bool PrimaryFrame::testTie(const Ray& ray, uint32_t i, Hit& best) const {
  const float tMax = std::nextafter(best.t, kInf);
  const SphereData& s = prims_.spheres[i];
  const float t = opt_.precompute && !prims_.isPrecise(i)
                      ? intersectSphere(prims_.method, terms_[i], ray.dir, ray.tMin, tMax)
                      : prims_.hitSphere(i, s, ray, ray.tMin, tMax);
  if (t >= ray.tMax || t > best.t || (t == best.t && i > best.object)) return false;
  best = Hit{t, i};
  return true;
}

bool PrimaryFrame::visibleLoop(const Ray& ray, Hit& hit, TraceCounters* counters) const {
  Hit best;
  best.t = ray.tMax;
  bool f = false;
  for (uint32_t i : visible_) f |= test(ray, i, best);
  if (counters) counters->objectTests += visible_.size();
  f |= prims_.intersectPlanes(ray, best, counters);
  if (f) hit = best;
  return f;
}

void PrimaryFrame::intersectTile(const Backend& backend, const Ray* rays, Hit* hits, bool* found, int n,
                                 TraceCounters* counters) const {
  if (opt_.extents) return extentsTile(backend, rays, hits, found, n, counters);
  for (int k = 0; k < n; ++k)
    found[k] = rays[k].org == view_.eye ? visibleLoop(rays[k], hits[k], counters)
                                        : backend.intersect(rays[k], hits[k], counters);
}

void PrimaryFrame::extentsTile(const Backend& backend, const Ray* rays, Hit* hits, bool* found, int n,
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
      found[k] = backend.intersect(rays[k], hits[k], counters);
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
      f |= opt_.sorted ? testTie(rays[k], r->object, best) : test(rays[k], r->object, best);
    }
    if (counters) counters->objectTests += tests;
    f |= prims_.intersectPlanes(rays[k], best, counters);
    if (f) hits[k] = best;
    found[k] = f;
  }
}

StructureBackend::StructureBackend(const Scene& scene, const Config& config)
    : scene_(scene), prims_(scene, config), primary_(config) {}

std::unique_ptr<FrameData> StructureBackend::beginFrame(const FrameView& view) const {
  if (!primary_.any()) return std::make_unique<FrameData>();
  return std::make_unique<PrimaryFrame>(scene_, prims_, primary_, view);
}

void StructureBackend::intersectMany(const Ray* rays, Hit* hits, bool* found, int n, const RayBatch& batch,
                                     TraceCounters* counters) const {
  const auto* frame = batch.kind == RayBatch::Kind::PrimaryTile ? dynamic_cast<const PrimaryFrame*>(batch.frame)
                                                                 : nullptr;
  if (frame) return frame->intersectTile(*this, rays, hits, found, n, counters);
  intersectBatch(rays, hits, found, n, counters);
}

void StructureBackend::intersectBatch(const Ray* rays, Hit* hits, bool* found, int n,
                                      TraceCounters* counters) const {
  for (int i = 0; i < n; ++i) found[i] = intersect(rays[i], hits[i], counters);
}

}  // namespace tt
