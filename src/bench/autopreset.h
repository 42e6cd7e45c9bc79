// The `auto` preset (issue 4): per scene, time every lossless preset for a few interleaved
// frames and keep the fastest. All candidates give the baseline image, so the pick is free.
#pragma once

#include <cstdio>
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

// render --preset NAME: applies preset `name` of `presets` to `config`, or with "auto" the
// fastest lossless one for `scene`, printing the candidates' medians and the pick to `out`.
// Throws InputError for a name that is not a preset, or when no lossless preset could run.
void applyNamedPreset(const Scene& scene, Config& config, const std::vector<Preset>& presets,
                      const std::string& name, const util::Progress* progress, std::FILE* out);

}  // namespace tt
