#include "bench/autopreset.h"
#include "metrics/statistics.h"

namespace tt {

AutoPick pickFastestLossless(const Scene& scene, const Config& config,
                             const std::vector<Preset>& presets, int runs, const util::Progress* progress) {
  std::vector<bench::Cell> cells;
  std::vector<const Preset*> used;
  for (const Preset& p : presets) {
    if (p.lossy || !p.error.empty()) continue;
    bench::Cell c;
    c.label = p.name;
    c.scene = &scene;
    c.config = config;
    applyPreset(c.config, p);
    cells.push_back(std::move(c));
    used.push_back(&p);
  }
  bench::runInterleaved(cells, runs, 1, progress);
  AutoPick pick;
  double best = 0.0;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (cells[i].ms.empty()) continue;
    const double m = median(cells[i].ms);
    pick.medians.push_back({used[i]->name, m});
    if (!pick.preset || m < best) pick.preset = used[i], best = m;
  }
  return pick;
}

}  // namespace tt
