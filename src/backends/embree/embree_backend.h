// Intel Embree 3 behind the seam. This header names no Embree type: only embree_backend.cpp
// includes <embree3/rtcore.h>.
#pragma once

#include <memory>

#include "backends/backend.h"

namespace tt {

// "embree": spheres as Embree user geometry whose callbacks call the same intersectSphere as
// the hand-written tracer; planes (unbounded) are kept beside the BVH.
std::unique_ptr<Backend> makeEmbreeBackend(const Scene& scene, const Config& config);

}  // namespace tt
