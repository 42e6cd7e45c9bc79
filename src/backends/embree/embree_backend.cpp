#include "backends/embree/embree_backend.h"

#include <embree3/rtcore.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "backends/primitives.h"

namespace tt {

namespace {

void onDeviceError(void*, RTCError code, const char* message) {
  std::fprintf(stderr, "embree error %d: %s\n", int(code), message ? message : "");
}

void sphereBounds(const RTCBoundsFunctionArguments* args) {
  // The userPtr given to rtcSetGeometryBoundsFunction is ignored by this build: use the
  // geometry's user data.
  const auto* prims = static_cast<const Primitives*>(args->geometryUserPtr);
  const SphereData& s = prims->spheres[args->primID];
  RTCBounds* b = args->bounds_o;
  b->lower_x = s.center.x - s.radius;
  b->lower_y = s.center.y - s.radius;
  b->lower_z = s.center.z - s.radius;
  b->upper_x = s.center.x + s.radius;
  b->upper_y = s.center.y + s.radius;
  b->upper_z = s.center.z + s.radius;
}

float laneHit(const Primitives& prims, unsigned primID, RTCRayN* ray, unsigned N, unsigned i) {
  const vec3 o(RTCRayN_org_x(ray, N, i), RTCRayN_org_y(ray, N, i), RTCRayN_org_z(ray, N, i));
  const vec3 d(RTCRayN_dir_x(ray, N, i), RTCRayN_dir_y(ray, N, i), RTCRayN_dir_z(ray, N, i));
  const SphereData& s = prims.spheres[primID];
  return intersectSphere(prims.method, o, d, s.center, s.radius, RTCRayN_tnear(ray, N, i),
                         RTCRayN_tfar(ray, N, i));
}

void sphereIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto* prims = static_cast<const Primitives*>(args->geometryUserPtr);
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const float t = laneHit(*prims, args->primID, ray, args->N, i);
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
  const auto* prims = static_cast<const Primitives*>(args->geometryUserPtr);
  if (!prims->casts[args->primID]) return;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    if (laneHit(*prims, args->primID, args->ray, args->N, i) < kInf)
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

class EmbreeBackend final : public Backend {
 public:
  EmbreeBackend(const Scene& scene, const Config& config) : prims_(scene, config) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("embree: cannot create device");
    rtcSetDeviceErrorFunction(device_, onDeviceError, nullptr);
    scene_ = rtcNewScene(device_);
    if (!prims_.spheres.empty()) attachSpheres();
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
    Hit best;
    best.t = ray.tMax;
    bool found = false;
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      best = Hit{rh.ray.tfar, rh.hit.primID, 0};
      found = true;
    }
    found |= prims_.intersectPlanes(ray, best, counters);
    if (found) hit = best;
    return found;
  }

  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r = toEmbree(ray);
    rtcOccluded1(scene_, &ctx, &r);
    if (r.tfar == -kInf) return true;
    return prims_.occludedByPlanes(ray, counters);
  }

  std::string name() const override { return "embree"; }

 private:
  void attachSpheres() {
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, unsigned(prims_.spheres.size()));
    rtcSetGeometryUserData(geom, const_cast<Primitives*>(&prims_));
    rtcSetGeometryBoundsFunction(geom, sphereBounds, nullptr);
    rtcSetGeometryIntersectFunction(geom, sphereIntersect);
    rtcSetGeometryOccludedFunction(geom, sphereOccluded);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);
    rtcReleaseGeometry(geom);
  }

  Primitives prims_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace

std::unique_ptr<Backend> makeEmbreeBackend(const Scene& scene, const Config& config) {
  return std::make_unique<EmbreeBackend>(scene, config);
}

}  // namespace tt
