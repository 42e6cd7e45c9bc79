// Linear float RGB colour.
#pragma once

#include <glm/glm.hpp>

namespace tt {
using Color = glm::vec3;
}  // namespace tt
