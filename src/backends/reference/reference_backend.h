// The reference backend ("reference"): brute force over every object in double (ExactScene),
// t rounded to float only at the seam. Its images come from render/reference.h's
// double-precision integrator (Pipeline picks it by name); this class answers the float
// Backend queries (conformance, stress, shadow caching) with the same exact functions.
#pragma once

#include <memory>

#include "backends/backend.h"

namespace tt {

std::unique_ptr<Backend> makeReferenceBackend(const Scene& scene, const Options& options);

}  // namespace tt
