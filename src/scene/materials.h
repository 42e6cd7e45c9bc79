// The built-in material library (published Phong values: gold, silver, chrome, ...).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace tt {

const std::vector<Material>& builtinMaterials();
std::optional<Material> findBuiltinMaterial(const std::string& name);

}  // namespace tt
