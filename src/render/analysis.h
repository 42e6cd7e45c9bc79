// Skip what a scene doesn't need: before rendering, look at the scene and the config and turn
// off work that cannot change the image. Every decision is a note that `render --explain` prints.
#pragma once

#include <string>
#include <vector>

#include "backends/table.h"
#include "render/renderer.h"
#include "scene/config.h"
#include "scene/scene.h"

namespace tt {

struct Analysis {
  std::vector<std::string> skipped;       // work turned off, and why
  std::vector<std::string> notApplicable;  // switches that mean nothing for this backend
};

// Applies the lossless skips to `settings` and `config` (config analysis.use=0 turns them off)
// and lists switches that do not apply to `backend`.
Analysis analyseScene(const Scene& scene, const BackendEntry& backend, Config& config, RenderOptions& settings);

}  // namespace tt
