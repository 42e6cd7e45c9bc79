// Embree's own ray/sphere formula (RTC_GEOMETRY_TYPE_SPHERE_POINT), for the numerical stress
// study: one sphere at a time, rays traced through a one-primitive Embree scene. Part of the
// backend seam: this header names no Embree type; backends/embree/embree_sphere_probe.cpp does.
#pragma once

#include <cstddef>
#include <memory>

#include "core/math.h"

namespace tt {

class EmbreeSphereProbe {
 public:
  EmbreeSphereProbe();  // throws std::runtime_error when Embree has no point geometry
  ~EmbreeSphereProbe();
  EmbreeSphereProbe(const EmbreeSphereProbe&) = delete;
  EmbreeSphereProbe& operator=(const EmbreeSphereProbe&) = delete;

  // Makes (c, r) the probe's one sphere.
  void setSphere(const vec3& c, float r);
  // Closest t of the ray against the sphere with t in [tMin, tMax] (Embree's bounds), kInf on
  // a miss. Embree reports the far root for an origin inside, like intersectSphere.
  float intersect(const vec3& o, const vec3& d, float tMin, float tMax) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tt
