#include "backends/embree/embree_backend.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "backends/common/primitives.h"
#include "core/bounds.h"
#include "core/error.h"

namespace tt {

namespace {

void onDeviceError(void*, RTCError code, const char* message) {
  std::fprintf(stderr, "embree error %d: %s\n", int(code), message ? message : "");
}

// A user geometry's spheres: every sphere (ids empty: primID is the object id) or, for
// embree-native, the precise spheres that Embree's float SPHERE_POINT cannot hold (ids[primID]).
struct SphereSet {
  const Primitives* prims = nullptr;
  std::vector<uint32_t> ids;
  uint32_t id(unsigned primID) const { return ids.empty() ? primID : ids[primID]; }
};

void sphereBounds(const RTCBoundsFunctionArguments* args) {
  // The userPtr given to rtcSetGeometryBoundsFunction is ignored by this build: use the
  // geometry's user data.
  const auto* set = static_cast<const SphereSet*>(args->geometryUserPtr);
  const SphereData& s = set->prims->spheres[set->id(args->primID)];
  const Aabb box = sphereBox(s.center, s.radius);  // the padding rule of core/bounds.h
  RTCBounds* b = args->bounds_o;
  b->lower_x = box.lo.x;
  b->lower_y = box.lo.y;
  b->lower_z = box.lo.z;
  b->upper_x = box.hi.x;
  b->upper_y = box.hi.y;
  b->upper_z = box.hi.z;
}

float laneHit(const Primitives& prims, uint32_t id, RTCRayN* ray, unsigned N, unsigned i) {
  const vec3 o(RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i));
  const vec3 d(RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i));
  return prims.hitSphere(id, prims.spheres[id], o, d, RTCRayN_tnear(ray, N, i),
                         RTCRayN_tfar(ray, N, i));
}

void sphereIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto* set = static_cast<const SphereSet*>(args->geometryUserPtr);
  const uint32_t id = set->id(args->primID);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const float t = laneHit(*set->prims, id, ray, args->N, i);
    if (t == kInf) continue;
    RTCRayN_tfar(ray, args->N, i) = t;
    RTCHitN_geomID(hit, args->N, i) = args->geomID;
    RTCHitN_primID(hit, args->N, i) = args->primID;
    RTCHitN_instID(hit, args->N, i, 0) = args->context->instID[0];
    RTCHitN_u(hit, args->N, i) = 0.0f;
    RTCHitN_v(hit, args->N, i) = 0.0f;
    RTCHitN_Ng_x(hit, args->N, i) = 0.0f;
    RTCHitN_Ng_y(hit, args->N, i) = 0.0f;
    RTCHitN_Ng_z(hit, args->N, i) = 1.0f;
  }
}

void sphereOccluded(const RTCOccludedFunctionNArguments* args) {
  const auto* set = static_cast<const SphereSet*>(args->geometryUserPtr);
  const uint32_t id = set->id(args->primID);
  if (!set->prims->casts[id]) return;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    if (laneHit(*set->prims, id, args->ray, args->N, i) < kInf)
      RTCRayN_tfar(args->ray, args->N, i) = -kInf;  // signals "occluded"
  }
}

RTCRay toEmbree(const Ray& r) {
  RTCRay out{};
  out.org_x = r.org.x;
  out.org_y = r.org.y;
  out.org_z = r.org.z;
  out.dir_x = r.dir.x;
  out.dir_y = r.dir.y;
  out.dir_z = r.dir.z;
  out.tnear = r.tMin;
  out.tfar = r.tMax;
  out.mask = 0xFFFFFFFFu;  // this Embree build has ray masks on: without it nothing is hit
  out.flags = 0;
  out.time = 0.0f;
  return out;
}

// Ray masks (this Embree build has them on): every geometry answers closest-hit rays; only the
// geometry of shadow-casting spheres answers shadow rays.
constexpr unsigned kMaskSeen = 1u, kMaskCasts = 2u;

// The values are checked by the settings registry when they are set.
RTCBuildQuality qualityOf(const EmbreeOptions& o) {
  if (o.quality == EmbreeQuality::Low) return RTC_BUILD_QUALITY_LOW;
  if (o.quality == EmbreeQuality::High) return RTC_BUILD_QUALITY_HIGH;
  return RTC_BUILD_QUALITY_MEDIUM;
}

RTCSceneFlags sceneFlagsOf(const EmbreeOptions& o) {
  int flags = RTC_SCENE_FLAG_NONE;
  if (o.compact) flags |= RTC_SCENE_FLAG_COMPACT;
  if (o.robust) flags |= RTC_SCENE_FLAG_ROBUST;
  return RTCSceneFlags(flags);
}

// Lane i of an Embree ray packet (RTCRayN layout: one array per field) from our ray.
template <class Packet>
void setLane(Packet& p, int i, const Ray& r, unsigned mask) {
  p.org_x[i] = r.org.x;
  p.org_y[i] = r.org.y;
  p.org_z[i] = r.org.z;
  p.dir_x[i] = r.dir.x;
  p.dir_y[i] = r.dir.y;
  p.dir_z[i] = r.dir.z;
  p.tnear[i] = r.tMin;
  p.tfar[i] = r.tMax;
  p.time[i] = 0.0f;
  p.mask[i] = mask;
  p.id[i] = unsigned(i);
  p.flags[i] = 0;
}

// Embree's packet types by width: rays with hits (closest hit) and rays (occlusion).
template <int N>
struct Packet;
template <>
struct Packet<4> {
  using RayHit = RTCRayHit4;
  using Rays = RTCRay4;
};
template <>
struct Packet<8> {
  using RayHit = RTCRayHit8;
  using Rays = RTCRay8;
};
template <>
struct Packet<16> {
  using RayHit = RTCRayHit16;
  using Rays = RTCRay16;
};

inline void rtcOccludedN(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRay4* r) {
  rtcOccluded4(valid, scene, ctx, r);
}
inline void rtcOccludedN(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRay8* r) {
  rtcOccluded8(valid, scene, ctx, r);
}
inline void rtcOccludedN(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRay16* r) {
  rtcOccluded16(valid, scene, ctx, r);
}

inline void rtcIntersectN(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRayHit4* rh) {
  rtcIntersect4(valid, scene, ctx, rh);
}
inline void rtcIntersectN(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRayHit8* rh) {
  rtcIntersect8(valid, scene, ctx, rh);
}
inline void rtcIntersectN(const int* valid, RTCScene scene, RTCIntersectContext* ctx, RTCRayHit16* rh) {
  rtcIntersect16(valid, scene, ctx, rh);
}

// "embree": user-geometry spheres whose callbacks call intersectSphere. "embree-native":
// RTC_GEOMETRY_TYPE_SPHERE_POINT, Embree's own ray/sphere code (compared with the others by test),
// but precise spheres (Primitives::isPrecise) are user geometry calling the shared double test.
class EmbreeBackend final : public Backend {
 public:
  EmbreeBackend(const Scene& scene, const Options& options, bool native)
      : prims_(scene, options), native_(native), packet_(options.embree.packet),
        shadowPacket_(options.embree.shadowPacket) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("embree: cannot create device");
    rtcSetDeviceErrorFunction(device_, onDeviceError, nullptr);
    scene_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(scene_, qualityOf(options.embree));
    rtcSetSceneFlags(scene_, sceneFlagsOf(options.embree));
    quality_ = qualityOf(options.embree);
    if (!prims_.spheres.empty()) {
      if (native_) {
        attachPoints(true);
        attachPoints(false);
        std::vector<uint32_t> precise;
        for (uint32_t i = 0; i < prims_.spheres.size(); ++i)
          if (prims_.isPrecise(i)) precise.push_back(i);
        if (!precise.empty()) attachSpheres(std::move(precise));
      } else {
        attachSpheres({});
      }
    }
    rtcCommitScene(scene_);
  }
  ~EmbreeBackend() override {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  EmbreeBackend(const EmbreeBackend&) = delete;
  EmbreeBackend& operator=(const EmbreeBackend&) = delete;

  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray = toEmbree(ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx, &rh);
    return finish(ray, rh.hit.geomID, rh.hit.primID, rh.ray.tfar, hit, counters);
  }

  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = toEmbree(ray);
    r.mask = kMaskCasts;
    rtcOccluded1(scene_, &ctx, &r);
    if (r.tfar == -kInf) return true;
    return prims_.occludedByPlanes(ray, counters);
  }

  // A tile of primary rays: coherent packets (embree.packet: 4 | 8 | 16) or a coherent stream.
  // Reflection rays of a tile: 16-wide packets without the coherent flag. Not for
  // SPHERE_POINT: Embree's packet sphere kernel rounds differently from its single-ray one (tens
  // of pixels differ on the thesis scenes), so native keeps rtcIntersect1 for them.
  // embree.packet=1: single rays for both.
  void intersectMany(const Ray* rays, Hit* hits, bool* found, int n, const RayBatch& batch,
                     TraceCounters* counters) const override {
    if (packet_ == 1) return Backend::intersectMany(rays, hits, found, n, batch, counters);
    if (batch.kind == RayBatch::Kind::PrimaryTile) {
      switch (packet_) {
        case 4: return packets<4>(rays, hits, found, n, counters);
        case 8: return packets<8>(rays, hits, found, n, counters);
        case 16: return packets<16>(rays, hits, found, n, counters);
        default: return stream(rays, hits, found, n, counters);
      }
    }
    if (native_) return Backend::intersectMany(rays, hits, found, n, batch, counters);
    packets<16>(rays, hits, found, n, counters, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
  }

  // Shadow rays of a tile (batched light by light), coherent context: packets of
  // embree.shadowpacket rays (4 | 8 | 16), a stream (0) or single rays (1), independent of the
  // primary rays' embree.packet.
  void occludedMany(const Ray* rays, bool* blocked, int n, TraceCounters* counters) const override {
    switch (shadowPacket_) {
      case 1: return Backend::occludedMany(rays, blocked, n, counters);
      case 4: return occludedPackets<4>(rays, blocked, n, counters);
      case 8: return occludedPackets<8>(rays, blocked, n, counters);
      case 16: return occludedPackets<16>(rays, blocked, n, counters);
      default: return occludedStream(rays, blocked, n, counters);
    }
  }

  std::string name() const override { return native_ ? "embree-native" : "embree"; }

 private:
  // Closest of Embree's sphere hit (if any) and the planes beside the BVH.
  bool finish(const Ray& ray, unsigned geomID, unsigned primID, float tfar, Hit& hit,
              TraceCounters* counters) const {
    Hit best;
    best.t = ray.tMax;
    bool found = false;
    if (geomID != RTC_INVALID_GEOMETRY_ID) {
      best = Hit{tfar, ids_[geomID][primID]};
      found = true;
    }
    found |= prims_.intersectPlanes(ray, best, counters);
    if (found) hit = best;
    return found;
  }

  template <int N>
  void packets(const Ray* rays, Hit* hits, bool* found, int n, TraceCounters* counters,
               RTCIntersectContextFlags flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = flags;
    for (int base = 0; base < n; base += N) {
      const int m = std::min(N, n - base);
      alignas(64) typename Packet<N>::RayHit rh;
      alignas(64) int valid[N];
      for (int i = 0; i < N; ++i) {
        const Ray& r = rays[base + std::min(i, m - 1)];
        valid[i] = i < m ? -1 : 0;
        setLane(rh.ray, i, r, 0xFFFFFFFFu);
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersectN(valid, scene_, &ctx, &rh);
      for (int i = 0; i < m; ++i)
        found[base + i] = finish(rays[base + i], rh.hit.geomID[i], rh.hit.primID[i],
                                 rh.ray.tfar[i], hits[base + i], counters);
    }
  }

  template <int N>
  void occludedPackets(const Ray* rays, bool* blocked, int n, TraceCounters* counters) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int base = 0; base < n; base += N) {
      const int m = std::min(N, n - base);
      alignas(64) typename Packet<N>::Rays p;
      alignas(64) int valid[N];
      for (int i = 0; i < N; ++i) {
        const Ray& r = rays[base + std::min(i, m - 1)];
        valid[i] = i < m ? -1 : 0;
        setLane(p, i, r, kMaskCasts);
      }
      rtcOccludedN(valid, scene_, &ctx, &p);
      for (int i = 0; i < m; ++i)
        blocked[base + i] = p.tfar[i] == -kInf || prims_.occludedByPlanes(rays[base + i], counters);
    }
  }

  void occludedStream(const Ray* rays, bool* blocked, int n, TraceCounters* counters) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    constexpr int kMax = 256;
    RTCRay r[kMax];
    for (int base = 0; base < n; base += kMax) {
      const int m = std::min(kMax, n - base);
      for (int i = 0; i < m; ++i) {
        r[i] = toEmbree(rays[base + i]);
        r[i].mask = kMaskCasts;
      }
      rtcOccluded1M(scene_, &ctx, r, unsigned(m), sizeof(RTCRay));
      for (int i = 0; i < m; ++i)
        blocked[base + i] = r[i].tfar == -kInf || prims_.occludedByPlanes(rays[base + i], counters);
    }
  }

  void stream(const Ray* rays, Hit* hits, bool* found, int n, TraceCounters* counters) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    constexpr int kMax = 256;
    RTCRayHit rh[kMax];
    for (int base = 0; base < n; base += kMax) {
      const int m = std::min(kMax, n - base);
      for (int i = 0; i < m; ++i) {
        rh[i] = RTCRayHit{};
        rh[i].ray = toEmbree(rays[base + i]);
        rh[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh[i].hit.primID = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect1M(scene_, &ctx, rh, unsigned(m), sizeof(RTCRayHit));
      for (int i = 0; i < m; ++i)
        found[base + i] = finish(rays[base + i], rh[i].hit.geomID, rh[i].hit.primID,
                                 rh[i].ray.tfar, hits[base + i], counters);
    }
  }

  // User-geometry spheres calling the shared test: `only` (empty: every sphere).
  void attachSpheres(std::vector<uint32_t> only) {
    sets_.push_back(std::make_unique<SphereSet>(SphereSet{&prims_, std::move(only)}));
    const SphereSet& set = *sets_.back();
    const size_t count = set.ids.empty() ? prims_.spheres.size() : set.ids.size();
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, unsigned(count));
    rtcSetGeometryUserData(geom, sets_.back().get());
    rtcSetGeometryBoundsFunction(geom, sphereBounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, sphereIntersect);
    rtcSetGeometryOccludedFunction(geom, sphereOccluded);  // skips spheres that cast no shadow
    rtcSetGeometryBuildQuality(geom, quality_);
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    std::vector<uint32_t>& ids = idsOf(id);
    ids.resize(count);
    for (uint32_t i = 0; i < ids.size(); ++i) ids[i] = set.id(i);
  }

  // One SPHERE_POINT geometry for the spheres that cast shadows and one for those that don't.
  void attachPoints(bool casting) {
    std::vector<uint32_t> ids;
    for (uint32_t i = 0; i < prims_.spheres.size(); ++i)
      if (bool(prims_.casts[i]) == casting && !prims_.isPrecise(i)) ids.push_back(i);
    if (ids.empty()) return;
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), ids.size()));
    for (size_t k = 0; k < ids.size(); ++k) {
      const SphereData& s = prims_.spheres[ids[k]];
      v[4 * k + 0] = s.center.x;
      v[4 * k + 1] = s.center.y;
      v[4 * k + 2] = s.center.z;
      v[4 * k + 3] = s.radius;
    }
    rtcSetGeometryMask(geom, casting ? kMaskSeen | kMaskCasts : kMaskSeen);
    rtcSetGeometryBuildQuality(geom, quality_);
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
    idsOf(id) = std::move(ids);
  }

  std::vector<uint32_t>& idsOf(unsigned geomID) {
    if (ids_.size() <= geomID) ids_.resize(geomID + 1);
    return ids_[geomID];
  }

  Primitives prims_;
  std::vector<std::unique_ptr<SphereSet>> sets_;  // the user geometries' data
  bool native_;
  int packet_;
  int shadowPacket_;
  RTCBuildQuality quality_ = RTC_BUILD_QUALITY_MEDIUM;
  std::vector<std::vector<uint32_t>> ids_;  // per geometry: primID -> object id
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace

std::unique_ptr<Backend> makeEmbreeBackend(const Scene& scene, const Options& options) {
  return std::make_unique<EmbreeBackend>(scene, options, false);
}

std::unique_ptr<Backend> makeEmbreeNativeBackend(const Scene& scene, const Options& options) {
  return std::make_unique<EmbreeBackend>(scene, options, true);
}

}  // namespace tt
