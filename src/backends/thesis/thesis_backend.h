// The hand-written tracer: the thesis's baseline (§2.3), every ray against every object.
#pragma once

#include <memory>

#include "backends/backend.h"

namespace tt {

std::unique_ptr<Backend> makeThesisBackend(const Scene& scene, const Config& config);

}  // namespace tt
