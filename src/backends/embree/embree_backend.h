// Intel Embree 3 behind the seam. This header names no Embree type: only embree_backend.cpp
// includes <embree3/rtcore.h>.
#pragma once

#include <memory>

#include "backends/backend.h"

namespace tt {

// "embree": spheres as Embree user geometry whose callbacks call the same intersectSphere as
// the hand-written tracer; planes (unbounded) are kept beside the BVH.
std::unique_ptr<Backend> makeEmbreeBackend(const Scene& scene, const Options& options);

// "embree-native": RTC_GEOMETRY_TYPE_SPHERE_POINT, Embree's own ray/sphere code. Spheres that
// cast no shadow live in a second geometry that shadow rays mask out.
// Both take embree.quality (build quality), embree.flags (scene flags) and embree.packet (primary
// rays: 1 single, 4/8/16 packets, 0 a coherent rtcIntersect1M stream).
std::unique_ptr<Backend> makeEmbreeNativeBackend(const Scene& scene, const Options& options);

}  // namespace tt
