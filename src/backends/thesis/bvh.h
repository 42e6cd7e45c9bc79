// The hand-written BVH for the thesis backend (hierarchy.type=bvh): a binned-SAH build over the
// spheres' boxes, collapsed into a 4-wide node layout (bvh_build.h), traversed with an SSE slab
// test (IEEE infinities for zero direction components, tMax padded as in Ize 2013), closest-hit
// traversal in front-to-back order and any-hit shadow traversal with early exit (bvh.cpp).
// Planes stay beside it.
#pragma once

#include <cstddef>
#include <memory>

#include "backends/backend.h"

namespace tt {

struct BvhStats {
  double buildSeconds = 0.0;
  size_t bytes = 0;  // nodes + reordered sphere data
  size_t nodes = 0;  // 4-wide nodes
  size_t leaves = 0;
  int depth = 0;
};

std::unique_ptr<Backend> makeBvhBackend(const Scene& scene, const Options& options);

// Build statistics when `backend` is a BVH backend, nullptr otherwise.
const BvhStats* bvhStatsOf(const Backend& backend);

}  // namespace tt
