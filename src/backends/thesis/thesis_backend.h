// The hand-written tracer ("thesis"): picks the structure named by hierarchy.type, the flat
// baseline of thesis §2.3 (none: every ray against every object), the authored or built
// hierarchies of §5.1-5.2 (scene, spheres, aabb), the octree or the BVH.
#pragma once

#include <memory>

#include "backends/backend.h"

namespace tt {

std::unique_ptr<Backend> makeThesisBackend(const Scene& scene, const Options& options);

}  // namespace tt
