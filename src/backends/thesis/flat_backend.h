// The thesis's flat tracer (§2.3): every ray against every object, with the thesis's per-frame
// primary-ray optimizations as switches: sphere terms (§3.1), view frustum culling with Bloom's
// cone pre-test (§5.3) and projective extents, plain or depth-sorted with early exit (§6.1).
#pragma once

#include <memory>

#include "backends/backend.h"

namespace tt {

std::unique_ptr<Backend> makeFlatBackend(const Scene& scene, const Options& options);

}  // namespace tt
