#include "bench/bench.h"

#include <algorithm>
#include <limits>

#include "core/error.h"
#include "metrics/statistics.h"
#include "render/pipeline.h"
#include "util/files.h"
#include "util/interrupt.h"
#include "util/strings.h"

namespace tt::bench {

static bool sameWork(const RenderStats& a, const RenderStats& b) {
  return a.primaryRays == b.primaryRays && a.shadowRays == b.shadowRays &&
         a.reflectionRays == b.reflectionRays && a.objectTests == b.objectTests &&
         a.boundTests == b.boundTests;
}

static bool sameImage(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() && a.pixels() == b.pixels();
}

std::vector<std::string> notApplicableKeys(const Preset& preset, const Config& config) {
  const BackendEntry& backend = findBackend(config.options().backend);
  std::vector<std::string> keys;
  for (const auto& [key, value] : preset.sets) {
    const Setting* s = findSetting(key);
    const bool isDefault = s && s->defaultValue == value;
    if (s && !isDefault && !settingApplies(*s, backend, config.options().structure.type))
      keys.push_back(key);
  }
  return keys;
}

static void addSceneResults(const BenchPlan& plan, const BenchScene& bs, const util::Progress* progress,
                            std::vector<Result>& results);

std::vector<Result> runBench(const BenchPlan& plan, const util::Progress* progress) {
  std::vector<Result> results;
  for (const BenchScene& bs : plan.scenes) {
    try {
      addSceneResults(plan, bs, progress, results);
    } catch (const util::Interrupted&) {
      break;  // the scenes measured to the end are kept (bench_json marks the run partial)
    }
  }
  return results;
}

// One scene's cells: every backend x preset, measured interleaved, each against the scene's
// lossless reference and the truth.
static void addSceneResults(const BenchPlan& plan, const BenchScene& bs, const util::Progress* progress,
                            std::vector<Result>& results) {
  {
    std::vector<Cell> cells;
    std::vector<std::pair<std::string, const Preset*>> keys;
    for (const std::string& b : plan.backends)
      for (const Preset* p : plan.presets) {
        Cell c;
        c.label = bs.label + " " + b + "/" + p->name;
        c.scene = &bs.scene;
        c.config = bs.config;
        applyPreset(c.config, *p);
        c.config.setBackend(b, "--backends");
        cells.push_back(std::move(c));
        keys.emplace_back(b, p);
      }
    runInterleaved(cells, plan.runs, plan.warmup, progress, plan.orbit);
    for (size_t i = 0; i < cells.size(); ++i)
      if (!cells[i].setupError.empty())
        throw InputError(cells[i].setupError + " (preset '" + keys[i].second->name + "', backend " +
                         keys[i].first + ")");
    // The lossless reference: preset none on the default (hand-written) backend.
    const std::string baseline = defaultBackend().name;
    auto find = [&](const std::string& b, const std::string& p) -> const Cell* {
      for (size_t i = 0; i < cells.size(); ++i)
        if (keys[i].first == b && keys[i].second->name == p) return &cells[i];
      return nullptr;
    };
    Image reference;
    if (const Cell* r = find(baseline, "none")) {
      reference = r->image;
    } else {
      Config rc = bs.config;
      rc.setBackend(baseline, "bench reference");
      for (const Preset* p : plan.presets)
        if (p->name == "none") applyPreset(rc, *p);
      reference = Pipeline(bs.scene, rc).render();
    }
    Config tc = bs.config;  // the truth: the reference backend ignores the presets' switches
    tc.setBackend(referenceBackend().name, "bench truth");
    const Image truth = Pipeline(bs.scene, tc).render();
    for (size_t i = 0; i < cells.size(); ++i) {
      const Cell& c = cells[i];
      Result r;
      r.scene = bs.path;
      r.sceneLabel = bs.label;
      r.backend = keys[i].first;
      r.preset = keys[i].second->name;
      r.lossy = keys[i].second->lossy;
      r.presetComment = keys[i].second->comment;
      r.ms = c.ms;
      r.medianMs = median(c.ms);
      r.minMs = *std::min_element(c.ms.begin(), c.ms.end());
      r.maxMs = *std::max_element(c.ms.begin(), c.ms.end());
      r.stats = c.stats;
      const Cell* none = find(r.backend, "none");
      const Cell* thesis = find(baseline, r.preset);
      r.speedupVsNone = none && none != &c ? pairedSpeedup(c.ms, none->ms) : kNaN;
      r.speedupVsThesis = thesis && thesis != &c ? pairedSpeedup(c.ms, thesis->ms) : kNaN;
      r.noEffect = none && none != &c && sameWork(c.stats, none->stats) && sameImage(c.image, none->image);
      r.error = errorMetrics(reference, c.image, plan.flip);
      r.truth = errorMetrics(truth, c.image, plan.flip);
      if (r.lossy && plan.flip) r.flipMap = flipMapImage(truth, c.image);
      r.notApplicable = notApplicableKeys(*keys[i].second, c.config);
      r.image = c.image;
      results.push_back(std::move(r));
    }
  }
}

std::vector<std::string> thesisScenePaths() {
  std::vector<std::string> paths;
  for (const char* s : {"scenes/scene1_config.xml", "scenes/scene2_config.xml", "scenes/scene3_config.xml"})
    paths.push_back(util::findDataFile(s));
  return paths;
}

}  // namespace tt::bench
