#include "backends/common/primary_frame.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "backends/common/lane_sphere.h"
#include "backends/common/simd_records.h"
#include "core/frustum.h"

namespace tt {

PrimaryFrame::PrimaryFrame(const Scene& scene, const Primitives& prims, const PrimaryOptions& opt,
                           const FrameView& view)
    : prims_(prims), opt_(opt), view_(view) {
  if (opt.precompute) {
    terms_.reserve(prims.spheres.size());
    for (const SphereData& s : prims.spheres)
      terms_.push_back(sphereTerms(view.eye, s.center, s.radius));
  }
  const Frustum frustum(view);
  std::vector<uint8_t> isVisible(prims.spheres.size(), 0);
  visible_.reserve(prims.spheres.size());
  for (uint32_t i = 0; i < prims.spheres.size(); ++i) {
    const SphereData& s = prims.spheres[i];
    const bool out = opt.cull && ((opt.cone && frustum.coneCulls(s.center, s.radius)) ||
                                  frustum.planesCull(s.center, s.radius));
    if (!out) visible_.push_back(i), isVisible[i] = 1;
  }
  report.culledObjects = prims.spheres.size() - visible_.size();
  if (!opt.extents) return;
  rects_ = projectExtents(scene, view);
  if (opt.cull)
    rects_.erase(std::remove_if(rects_.begin(), rects_.end(),
                                [&](const ScreenRect& r) { return !isVisible[r.object]; }),
                 rects_.end());
  // Binned, each bin is sorted by itself (smaller sorts than the whole list: at 1e5 spheres the
  // whole list's sort was a sixth of the frame's set-up); rects_ then stays in index order.
  rectsSorted_ = opt.sorted && !opt.binnedOn();
  if (rectsSorted_)
    std::stable_sort(rects_.begin(), rects_.end(),
                     [](const ScreenRect& a, const ScreenRect& b) { return a.depth < b.depth; });
  if (opt.binnedOn()) binExtents();
}

// A bin is kBin x kBin pixels, the renderer's tile, so a row of a tile is one bin's; a packet
// of rays over more than one bin takes the scalar path.
static constexpr int kBin = 16;

void PrimaryFrame::binExtents() {
  gridW_ = (view_.width + kBin - 1) / kBin, gridH_ = (view_.height + kBin - 1) / kBin;
  binStart_.assign(size_t(gridW_) * size_t(gridH_) + 1, 0);
  for (const ScreenRect& r : rects_)
    for (int by = r.y0 / kBin; by <= r.y1 / kBin; ++by)
      for (int bx = r.x0 / kBin; bx <= r.x1 / kBin; ++bx)
        ++binStart_[size_t(by) * size_t(gridW_) + size_t(bx) + 1];
  for (size_t b = 1; b < binStart_.size(); ++b) binStart_[b] += binStart_[b - 1];
  bins_.resize(binStart_.back());
  std::vector<uint32_t> fill(binStart_.begin(), binStart_.end() - 1);
  for (const ScreenRect& r : rects_) {
    const SphereData& s = prims_.spheres[r.object];
    const SphereTerms k = sphereTerms(view_.eye, s.center, s.radius);
    const BinSphere e{k.f.x, k.f.y, k.f.z, k.c,  k.r2,     r.depth,
                      r.x0,  r.y0,  r.x1,  r.y1, r.object, uint32_t(prims_.isPrecise(r.object))};
    for (int by = r.y0 / kBin; by <= r.y1 / kBin; ++by)
      for (int bx = r.x0 / kBin; bx <= r.x1 / kBin; ++bx)
        bins_[fill[size_t(by) * size_t(gridW_) + size_t(bx)]++] = e;
  }
  if (opt_.sorted)  // any order of equal depths: the lanes keep the lowest id of equal t
    for (size_t b = 0; b + 1 < binStart_.size(); ++b)
      std::sort(bins_.begin() + binStart_[b], bins_.begin() + binStart_[b + 1],
                [](const BinSphere& x, const BinSphere& y) { return x.depth < y.depth; });
  for (const PlaneData& p : prims_.planes)
    planes_.push_back(
        {p.normal.x, p.normal.y, p.normal.z, glm::dot(p.point - view_.eye, p.normal)});
}

// Up to 16 primary rays (m) in SIMD lanes against their bin's spheres and the planes: every lane
// operation is intersectSphere's / intersectPlane's on the per-frame terms, and a lane keeps the
// lexicographic minimum of (t, object id), so each lane answers exactly Backend::intersect.
static_assert(sizeof(Ray) == 8 * sizeof(float) && offsetof(Ray, dir) == 3 * sizeof(float) &&
                  offsetof(Ray, tMin) == 6 * sizeof(float) &&
                  offsetof(Ray, tMax) == 7 * sizeof(float),
              "binnedPacket loads a Ray as eight floats");

// False (nothing written) when a ray is not from the eye or the rays span more than one bin.
bool PrimaryFrame::binnedPacket(const Ray* r, Hit* hits, bool* found, int m,
                                TraceCounters* counters) const {
  using namespace simd;
  f16 c[8];  // the rays' lanes (idle lanes repeat the last ray), their origins compared in lanes
  loadRecords16(&r->org.x, m, c);
  const unsigned atEye = equalMask(c[0], splat16(view_.eye.x)) &
                         equalMask(c[1], splat16(view_.eye.y)) &
                         equalMask(c[2], splat16(view_.eye.z));
  if (atEye != 0xFFFFu) return false;
  const f16 DX = c[3], DY = c[4], DZ = c[5], TMIN = c[6], TMAX = c[7];
  // The rays' pixels (pixelOf, lane by lane), as bounds.
  const auto dot = [&](const vec3& a) {
    return DX * splat16(a.x) + DY * splat16(a.y) + DZ * splat16(a.z);
  };
  const f16 z = -(dot(view_.n));
  const f16 fx = ((dot(view_.u) / (z * splat16(view_.tanX)) + splat16(1.0f)) * splat16(0.5f) *
                  splat16(float(view_.width))) -
                 splat16(0.5f);
  const f16 fy = ((splat16(1.0f) - dot(view_.v) / (z * splat16(view_.tanY))) * splat16(0.5f) *
                  splat16(float(view_.height))) -
                 splat16(0.5f);
  const float loX = minOf(0xFFFF, fx), hiX = maxOf16(fx), loY = minOf(0xFFFF, fy),
              hiY = maxOf16(fy);
  if (!(loX > -1.0f && hiX < float(view_.width) && loY > -1.0f && hiY < float(view_.height)))
    return false;
  const int x0 = std::max(0, int(std::lround(loX))),
            x1 = std::min(view_.width - 1, int(std::lround(hiX)));
  const int y0 = std::max(0, int(std::lround(loY))),
            y1 = std::min(view_.height - 1, int(std::lround(hiY)));
  if (x0 / kBin != x1 / kBin || y0 / kBin != y1 / kBin) return false;
  const size_t bin = size_t(y0 / kBin) * size_t(gridW_) + size_t(x0 / kBin);

  const unsigned all = m == 16 ? 0xFFFFu : (1u << m) - 1;
  const f16 zero = splat16(0.0f), inf = splat16(kInf);
  f16 B = TMAX;  // each lane's best t; only ever lowered below tMax
  uint32_t obj[16];
  std::fill(obj, obj + 16, UINT32_MAX);
  uint64_t tests = 0;
  for (uint32_t k = binStart_[bin]; k < binStart_[bin + 1]; ++k) {
    const BinSphere& s = bins_[k];
    const unsigned alive = lessEqualMask(splat16(s.depth), B) & all;  // lanes it may still improve
    if (!alive) {
      if (opt_.sorted) break;  // every later sphere is at least as deep
      continue;
    }
    if (s.y1 < y0 || s.y0 > y1 || s.x1 < x0 || s.x0 > x1) continue;
    tests += unsigned(__builtin_popcount(alive));
    f16 T;
    unsigned valid;
    if (s.precise) [[unlikely]] {
      alignas(64) float t[16];
      for (int i = 0; i < 16; ++i)
        t[i] = (alive >> i) & 1 ? prims_.hitSphere(s.object, prims_.spheres[s.object], r[i],
                                                   r[i].tMin, r[i].tMax)
                                : kInf;
      T = load16(t);
      valid = lessMask(T, inf) & alive;
    } else {
      const f16 FX = splat16(s.fx), FY = splat16(s.fy), FZ = splat16(s.fz), C = splat16(s.c);
      const lanes::SphereDisc sd =
          lanes::sphereDisc(prims_.method, FX, FY, FZ, C, s.r2, DX, DY, DZ);
      const unsigned ok = lanes::realRoots(sd) & alive;
      if (!ok) continue;  // no lane's ray meets the sphere: no roots to take
      T = lanes::rootT(lanes::sphereRoots(prims_.method, sd, C), TMIN, TMAX);
      valid = lessMask(T, inf) & ok;  // a root inside (tMin, tMax) is below tMax <= inf
    }
    // Nearer, or as near with a lower id (sorted bins visit spheres out of id order).
    unsigned win = lessMask(T, B) & valid;
    for (unsigned tie = equalMask(T, B) & valid; tie; tie &= tie - 1)
      if (s.object < obj[__builtin_ctz(tie)]) win |= 1u << __builtin_ctz(tie);
    if (!win) continue;
    B = select(win, T, B);
    for (unsigned w = win; w; w &= w - 1) obj[__builtin_ctz(w)] = s.object;
  }
  // The planes after the spheres, strictly nearer (Primitives::intersectPlanes).
  const uint32_t base = uint32_t(prims_.spheres.size());
  for (uint32_t p = 0; p < planes_.size(); ++p) {
    const PlaneTerms& pl = planes_[p];
    const f16 denom = splat16(pl.nx) * DX + splat16(pl.ny) * DY + splat16(pl.nz) * DZ;
    const f16 T = splat16(pl.num) / denom;
    const unsigned win = ~equalMask(denom, zero) & lessMask(TMIN, T) & lessMask(T, B) & all;
    if (!win) continue;
    B = select(win, T, B);
    for (unsigned w = win; w; w &= w - 1) obj[__builtin_ctz(w)] = base + p;
  }
  if (counters) counters->objectTests += tests + uint64_t(m) * planes_.size();
  alignas(64) float best[16];
  store16(best, B);
  for (int i = 0; i < m; ++i) {
    found[i] = obj[i] != UINT32_MAX;
    if (found[i]) hits[i] = Hit{best[i], obj[i]};
  }
  return true;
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

void PrimaryFrame::intersectTile(const Backend& backend, const Ray* rays, Hit* hits, bool* found,
                                 int n, TraceCounters* counters) const {
  if (opt_.extents && opt_.binnedOn()) {
    for (int base = 0; base < n; base += 16) {
      const int m = std::min(16, n - base);
      if (!binnedPacket(rays + base, hits + base, found + base, m, counters))
        extentsTile(backend, rays + base, hits + base, found + base, m, counters);
    }
    return;
  }
  if (opt_.extents) return extentsTile(backend, rays, hits, found, n, counters);
  for (int k = 0; k < n; ++k)
    found[k] = rays[k].org == view_.eye ? visibleLoop(rays[k], hits[k], counters)
                                        : backend.intersect(rays[k], hits[k], counters);
}

void PrimaryFrame::extentsTile(const Backend& backend, const Ray* rays, Hit* hits, bool* found,
                               int n, TraceCounters* counters) const {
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
      if (rectsSorted_ && r->depth > best.t) break;  // nothing later can be nearer
      if (px[k] < r->x0 || px[k] > r->x1 || py[k] < r->y0 || py[k] > r->y1) continue;
      ++tests;
      f |= rectsSorted_ ? testTie(rays[k], r->object, best) : test(rays[k], r->object, best);
    }
    if (counters) counters->objectTests += tests;
    f |= prims_.intersectPlanes(rays[k], best, counters);
    if (f) hits[k] = best;
    found[k] = f;
  }
}

StructureBackend::StructureBackend(const Scene& scene, const Options& options)
    : scene_(scene), prims_(scene, options), primary_(options) {}

std::unique_ptr<FrameData> StructureBackend::beginFrame(const FrameView& view) const {
  if (!primary_.any()) return std::make_unique<FrameData>();
  PrimaryOptions opt = primary_;
  // §6.1 on a structure with packets of its own runs in lanes too (the path it replaces): its
  // extents binned per tile, or, where the bins do not pay, the structure's packets.
  if (opt.extents && opt.binned == BinnedExtents::Off && hasPrimaryPackets())
    opt.binned = BinnedExtents::Auto;
  if (opt.extents && opt.binned == BinnedExtents::Auto &&
      !PrimaryOptions::binsPay(prims_.spheres.size(), size_t(view.width) * size_t(view.height)))
    return std::make_unique<FrameData>();  // the structure's own batches answer primary tiles
  return std::make_unique<PrimaryFrame>(scene_, prims_, opt, view);
}

void StructureBackend::intersectMany(const Ray* rays, Hit* hits, bool* found, int n,
                                     const RayBatch& batch, TraceCounters* counters) const {
  const auto* frame = batch.kind == RayBatch::Kind::PrimaryTile
                          ? dynamic_cast<const PrimaryFrame*>(batch.frame)
                          : nullptr;
  if (frame && !frame->extentsOn() && primaryPackets(*frame, rays, hits, found, n, counters))
    return;
  if (frame) return frame->intersectTile(*this, rays, hits, found, n, counters);
  intersectBatch(rays, hits, found, n, counters);
}

void StructureBackend::intersectBatch(const Ray* rays, Hit* hits, bool* found, int n,
                                      TraceCounters* counters) const {
  for (int i = 0; i < n; ++i) found[i] = intersect(rays[i], hits[i], counters);
}

}  // namespace tt
