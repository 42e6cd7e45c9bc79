#include "view/budget.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "metrics/image_metrics.h"
#include "metrics/statistics.h"
#include "render/pipeline.h"
#include "scene/presets.h"
#include "util/files.h"
#include "util/progress.h"

namespace tt::view {

int RungPicker::frame(int renderedRung, double ms, bool moving, double now) {
  if (!moving) {
    if (stillSince_ < 0) stillSince_ = now;
    if (now - stillSince_ >= 0.5) resting_ = true;
    return rung();
  }
  stillSince_ = -1.0, resting_ = false;
  if (renderedRung != rung_) return rung();  // a refining frame: not this rung's time
  recent_.push_back(ms);
  if (recent_.size() > 3) recent_.erase(recent_.begin());
  const double m = median(recent_);
  known_[size_t(rung_)] = {m, now};
  if (recent_.size() < 2 || now - lastChange_ < 1.0) return rung();
  const int last = int(known_.size()) - 1;
  const Known& up = rung_ > 0 ? known_[size_t(rung_ - 1)] : known_[0];
  const bool upFits = up.ms < 0 || now - up.at > 5.0 || up.ms < 0.9 * budget_;
  int next = rung_;
  if (m > budget_ && rung_ < last)
    next = rung_ + 1;
  else if (m < 0.5 * budget_ && rung_ > 0 && upFits)
    next = rung_ - 1;
  if (next != rung_) rung_ = next, lastChange_ = now, recent_.clear();
  return rung();
}

std::vector<Rung> measuredLadder(FrameLoop& loop) {
  const std::vector<Preset> presets = loadPresets(util::findDataFile("tools/presets.txt"));
  const Preset* fast = findPreset(presets, "fast");
  if (!fast) throw std::invalid_argument("tools/presets.txt has no preset 'fast'");
  Rung base;
  base.name = "fast", base.sets = fast->sets;
  std::vector<Rung> ladder = lossyRungs(presets);
  for (Rung& r : ladder) r = onTop(base, r);
  util::progressNote("[view] measuring the error of " + std::to_string(ladder.size()) +
                     " lossy rungs against preset fast (one frame each)");
  const Model& m = *loop.model();
  auto render = [&](const Rung& r) {
    Config c = m.config;
    for (const auto& [k, v] : r.sets) c.set(k, v, "view --budget");
    return Pipeline(m.scene, c).render(loop.controller().home());
  };
  const Image lossless = render(base);
  for (Rung& r : ladder) {
    const ErrorMetrics e = errorMetrics(lossless, render(r), true);
    r.flip = e.flip, r.pixelsOver = e.pixelsOver;
  }
  orderLadder(ladder);
  ladder.insert(ladder.begin(), base);
  return ladder;
}

std::vector<std::pair<std::string, std::string>> rungSwitches(const std::vector<Rung>& ladder,
                                                              size_t rung,
                                                              const Config& modelConfig) {
  std::set<std::string> keys;
  for (const Rung& r : ladder)
    for (const auto& kv : r.sets) keys.insert(kv.first);
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& k : keys) {
    std::string value = modelConfig.str(k);
    for (const auto& [key, v] : ladder[rung].sets)
      if (key == k) value = v;
    out.emplace_back(k, value);
  }
  return out;
}

std::string budgetLine(double budgetMs, const std::vector<Rung>& ladder, int rung, double ms) {
  const Rung& r = ladder[size_t(rung)];
  char line[300];
  std::snprintf(line, sizeof line, "budget %.1f ms: rung %d/%zu %s (F%.3f vs lossless), %.2f ms",
                budgetMs, rung, ladder.size() - 1, r.name.c_str(), r.flip, ms);
  return line;
}

std::vector<int> runBudgetHeadless(FrameLoop& loop, double budgetMs, int frames,
                                   const CameraPath& path) {
  const std::vector<Rung> ladder = measuredLadder(loop);
  const Config base = loop.model()->config;
  RungPicker picker(budgetMs, int(ladder.size()));
  std::vector<int> rungs;
  int applied = -1;
  double clock = 0.0;
  Camera last = path.at(0, frames);
  for (int i = 0; i < frames; ++i) {
    const int want = picker.rung();
    if (want != applied && loop.setOverrides(rungSwitches(ladder, size_t(want), base)))
      applied = want;
    const Camera cam = path.at(i, frames);
    loop.controller().set(cam);
    loop.request();
    const std::optional<Frame> f = loop.wait();
    if (!f) throw std::runtime_error("view --budget: a frame did not finish");
    rungs.push_back(applied);
    clock += f->msA() / 1000.0;
    picker.frame(applied, f->msA(), i > 0 && !sameCamera(cam, last), clock);
    last = cam;
    std::printf("frame %d: %s\n", i, budgetLine(budgetMs, ladder, applied, f->msA()).c_str());
  }
  std::fflush(stdout);
  return rungs;
}

}  // namespace tt::view
