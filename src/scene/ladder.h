// The quality ladder (issue 15, shared by bench --budget and view --budget): the lossless presets
// of tools/presets.txt, and the lossy rungs on top of one (the lossy presets' lossy switches,
// larger sub-sampling grids and thresholds, then the last resorts: less reflection, no shadows),
// ordered by their measured error.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scene/presets.h"

namespace tt {

// One configuration: a lossless preset, or a lossless base with lossy switches on top.
struct Rung {
  std::string name;
  std::vector<std::pair<std::string, std::string>> sets;  // applied over the cell's config + none
  bool lossy = false;
  int tier =
      0;  // lossy: 0 = the thesis's lossy switches, 1 = last resorts (less reflection, no shadows)
  bool probeFirst =
      false;          // lossy: the cheapest rung by construction, timed first (see searchCell)
  double flip = 0.0;  // mean FLIP against the reference image (0 for lossless)
  uint64_t pixelsOver = 0;  // pixels with a channel over 1/255 against the reference
};

// The lossy ladder on top of `base`: base's switches, then the rung's (name "base+rung").
Rung onTop(const Rung& base, const Rung& lossy);
// Orders lossy rungs: tier, then FLIP, then pixels over 1/255, then name (stable).
void orderLadder(std::vector<Rung>& rungs);
// The lossy rungs: the lossy presets of `presets` with their lossless switches removed
// (duplicates dropped), then larger sub-sampling grids and thresholds, then the last resorts.
std::vector<Rung> lossyRungs(const std::vector<Preset>& presets);
// The lossless presets that load (their switches exist), as rungs.
std::vector<Rung> losslessRungs(const std::vector<Preset>& presets);

}  // namespace tt
