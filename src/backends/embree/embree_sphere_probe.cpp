#include "backends/sphere_probe.h"

#include <embree3/rtcore.h>

#include <stdexcept>

namespace tt {

struct EmbreeSphereProbe::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
};

EmbreeSphereProbe::EmbreeSphereProbe() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw std::runtime_error("embree: cannot create device");
  if (!rtcGetDeviceProperty(impl_->device, RTC_DEVICE_PROPERTY_POINT_GEOMETRY_SUPPORTED)) {
    rtcReleaseDevice(impl_->device);
    impl_->device = nullptr;
    throw std::runtime_error("embree: this build has no point (sphere) geometry");
  }
}

EmbreeSphereProbe::~EmbreeSphereProbe() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

void EmbreeSphereProbe::setSphere(const vec3& c, float r) {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  impl_->scene = rtcNewScene(impl_->device);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
  v[0] = c.x;
  v[1] = c.y;
  v[2] = c.z;
  v[3] = r;
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
}

float EmbreeSphereProbe::intersect(const vec3& o, const vec3& d, float tMin, float tMax) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = o.x;
  rh.ray.org_y = o.y;
  rh.ray.org_z = o.z;
  rh.ray.dir_x = d.x;
  rh.ray.dir_y = d.y;
  rh.ray.dir_z = d.z;
  rh.ray.tnear = tMin;
  rh.ray.tfar = tMax;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? kInf : rh.ray.tfar;
}

}  // namespace tt
