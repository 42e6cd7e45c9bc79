#include "bench/autopreset.h"
#include "core/error.h"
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

void applyNamedPreset(const Scene& scene, Config& config, const std::vector<Preset>& presets,
                      const std::string& name, const util::Progress* progress, std::FILE* out) {
  if (name != "auto") {
    const Preset* p = findPreset(presets, name);
    if (!p) throw InputError("unknown preset '" + name + "' (see twintrace bench --list-presets)");
    applyPreset(config, *p);
    return;
  }
  const AutoPick pick = pickFastestLossless(scene, config, presets, 3, progress);
  if (!pick.preset) throw InputError("--preset auto: no lossless preset could run");
  std::fprintf(out, "auto:");
  for (const auto& [n, ms] : pick.medians) std::fprintf(out, " %s %.2f ms;", n.c_str(), ms);
  std::fprintf(out, "\nauto: picked '%s'\n", pick.preset->name.c_str());
  applyPreset(config, *pick.preset);
}

}  // namespace tt
