// The `auto` preset (issue 4): per scene, time every lossless preset for a few interleaved
// frames and keep the fastest. All candidates give the baseline image, so the pick is free.
#pragma once

#include <string>
#include <vector>

#include "bench/harness.h"
#include "scene/presets.h"

namespace tt {

struct AutoPick {
  const Preset* preset = nullptr;  // the fastest lossless preset
  std::vector<std::pair<std::string, double>> medians;  // every candidate, median ms
};

// Candidates: the lossless presets of `presets` whose switches exist ("none" included).
AutoPick pickFastestLossless(const Scene& scene, const Config& config,
                             const std::vector<Preset>& presets, int runs = 3,
                             const util::Progress* progress = nullptr);

}  // namespace tt
