// The frame-budget driver (bench --budget): every scene, resolution and backend measured in turn,
// what each measurement teaches about the next (predictions from smaller ones), and the run.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "bench/bench_json.h"
#include "bench/budget.h"
#include "bench/eta.h"
#include "core/error.h"
#include "metrics/statistics.h"
#include "render/pipeline.h"
#include "scene/loader.h"
#include "scene/random_scene.h"
#include "scene/settings.h"
#include "util/interrupt.h"
#include "util/strings.h"

namespace tt::bench {

namespace {

struct OutOfTime {};

struct SceneCase {
  std::string label;
  size_t index = 0;  // in budgetSceneLabels(), before --shard
  int spheres = 0;
  bool generated = false;
  Scene scene;
  Config config;
};

using Clock = std::chrono::steady_clock;
using Series = std::vector<std::pair<double, double>>;  // (x, ms), x ascending

struct Context {
  Context(const BudgetOptions& options, const Preset& nonePreset, const util::Progress* p)
      : o(options), none(nonePreset), progress(p) {}
  const BudgetOptions& o;
  const Preset& none;
  const util::Progress* progress = nullptr;
  Clock::time_point start = Clock::now();
  double deadlineS = 0.0;  // 0: none
  int frames = 0, cellsDone = 0, cellsTotal = 0;
  std::vector<CellCost> order;  // every cell, in measuring order
  CostModel cost;               // the seconds of the cells done: the ETA
  double cellStartS = 0.0;
  std::string label;
  std::map<std::string, Series> byN, byPixels;  // prediction history per (backend, res|N, rung)
  std::map<std::string, Series> lossiestByN, buildByN;

  double farMs() const { return o.farFactor * o.budgetsMs.back(); }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
  void checkTime() const {  // --max-minutes, or a signal (util/interrupt.h): the run stops
    if ((deadlineS > 0 && elapsed() > deadlineS) || util::interrupted()) throw OutOfTime{};
  }
  void tick() {
    ++frames;
    if (!progress || !progress->reportLeft) return;
    progress->reportLeft(label, cellsDone, cellsTotal, elapsed(),
                         cost.left(order, size_t(cellsDone), elapsed() - cellStartS));
  }
};

// Why a run stopped early: the signal that arrived, else --max-minutes.
std::string stopCause() {
  return util::interrupted() ? util::signalName(util::interruptSignal())
                             : std::string("--max-minutes");
}

// One frame's milliseconds. A signal stops the frame at its next tile. With `cutMs` > 0 the frame
// also stops at the first tile that ends past cutMs (*cut is set, the image is not kept): a
// probe need not finish to be far over budget (a flat `none` frame of 1e5 spheres took minutes
// when no smaller N had predicted it).
double frameMs(Context& ctx, const Pipeline& p, Image* keep, double cutMs = 0.0,
               bool* cut = nullptr) {
  ctx.checkTime();
  RenderStats st;
  FrameControl control;
  std::atomic<bool> stop{false};
  const auto start = Clock::now();
  if (cutMs > 0) {
    control.cancel = &stop;
    control.tileDone = [&](const Image&, int, int, int, int) {
      if (util::interrupted() ||
          std::chrono::duration<double, std::milli>(Clock::now() - start).count() > cutMs)
        stop = true;
    };
  } else {
    control.cancel = util::interruptFlag();
  }
  Image img = p.render(&st, control);  // the scene's own camera, as before
  ctx.checkTime();                     // before the frame, cut short by a signal, counts
  const bool stopped = stop.load();
  if (cut) *cut = stopped;
  if (keep && keep->width() == 0 && !stopped) *keep = std::move(img);
  ctx.tick();
  return st.seconds * 1e3;
}

struct Batch {
  std::vector<Timing> timings;
  std::vector<Image> images;  // the first frame of each
};

// Builds every config, renders one probe frame of each (a configuration far over budget stops
// there), then the remaining warm-up frames and `runs` rounds interleaved (A B C A B C ...).
Batch measureConfigs(Context& ctx, const Scene& scene, const std::vector<Config>& configs) {
  const size_t n = configs.size();
  Batch b{std::vector<Timing>(n), std::vector<Image>(n)};
  std::vector<std::unique_ptr<Pipeline>> live(n);
  for (size_t i = 0; i < n; ++i) {
    ctx.checkTime();
    try {
      live[i] = std::make_unique<Pipeline>(scene, configs[i]);
      b.timings[i].buildMs = live[i]->buildMs();
    } catch (const InputError& e) {
      b.timings[i].skipped = e.what();
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (!live[i]) continue;
    bool cut = false;
    const double probe = frameMs(ctx, *live[i], &b.images[i], ctx.farMs(), &cut);
    if (probe <= ctx.farMs() && !cut) continue;
    b.timings[i] = timingOf({probe}, b.timings[i].buildMs);
    b.timings[i].skipped =
        cut ? "one frame stopped at " + msText(probe) + ", far over budget: not timed further"
            : "one frame took " + msText(probe) + ", far over budget: not timed further";
    live[i].reset();
  }
  std::vector<std::vector<double>> ms(n);
  const int warm = std::max(0, ctx.o.warmup - 1);  // the probe was the first warm-up frame
  for (int round = 0; round < warm + ctx.o.runs; ++round)
    for (size_t i = 0; i < n; ++i)
      if (live[i]) {
        const double t = frameMs(ctx, *live[i], nullptr);
        if (round >= warm) ms[i].push_back(t);
      }
  for (size_t i = 0; i < n; ++i)
    if (live[i]) b.timings[i] = timingOf(std::move(ms[i]), b.timings[i].buildMs);
  return b;
}

Config configFor(const Config& cellBase, const Preset& none, const Rung& r) {
  Config c = cellBase;
  const std::string backend = c.options().backend;
  applyPreset(c, none);
  for (const auto& [k, v] : r.sets) c.set(k, v, "budget rung '" + r.name + "'");
  c.setBackend(backend, "--backends");
  return c;
}

// The lossless candidates that differ for this backend: switches the registry says do not apply
// to it are reset to none's value, and configurations that then coincide are timed once.
std::vector<Rung> distinctFor(const std::vector<Rung>& rungs, const Config& cellBase,
                              const Preset& none) {
  std::vector<Rung> out;
  std::vector<std::map<std::string, std::string>> seen;
  const Config plain = configFor(cellBase, none, Rung{});
  for (const Rung& r : rungs) {
    Config c = configFor(cellBase, none, r);
    for (const auto& kv : r.sets) {
      const Setting* s = findSetting(kv.first);
      if (s && !settingApplies(*s, findBackend(c.options().backend), c.options().structure.type))
        c.set(kv.first, plain.str(kv.first), "budget");
    }
    if (std::find(seen.begin(), seen.end(), c.values()) != seen.end()) continue;
    seen.push_back(c.values());
    out.push_back(r);
  }
  return out;
}

std::string key3(const std::string& a, const std::string& b, const std::string& c) {
  return a + "|" + b + "|" + c;
}

// From the history's points below x; NaN with fewer than `minPoints` (one point says nothing
// about how a structure grows with N: overhead dominates small scenes).
double predictFrom(const std::map<std::string, Series>& h, const std::string& key, double x,
                   size_t minPoints) {
  const auto it = h.find(key);
  if (it == h.end()) return kUnmeasured;
  Series below;
  for (const auto& point : it->second)
    if (point.first < x) below.push_back(point);
  std::sort(below.begin(), below.end());
  std::vector<double> xs, ys;
  for (const auto& [px, py] : below) xs.push_back(px), ys.push_back(py);
  return xs.size() < minPoints ? kUnmeasured : predictMs(xs, ys, x);
}

struct ImageSet {  // per (scene, resolution): the reference and the lossy rungs' error
  Image reference;
  bool haveErrors = false;
  ErrorSet errors;
};

class CellMeasurer {
 public:
  CellMeasurer(Context& ctx, const SceneCase& sc, const Resolution& res, const Config& base,
               ImageSet& images, const std::vector<Rung>& lossy)
      : ctx_(ctx), sc_(sc), res_(res), base_(base), images_(images), lossy_(lossy) {}

  // Cached timings are reused; a configuration predicted far over budget is not measured (its
  // prediction joins the history, so the next resolution or N predicts from it), except that in
  // a batch of lossless candidates the least predicted one is probed when it may be the fastest.
  std::vector<Timing> measure(const std::vector<Rung>& rungs) {
    std::vector<Timing> out(rungs.size());
    std::vector<size_t> todo;
    std::vector<double> predicted(rungs.size(), kUnmeasured);  // of the ones skipped on predictions
    size_t least = rungs.size();
    bool anyTimed = false;
    for (size_t i = 0; i < rungs.size(); ++i) {
      if (const Measured* m = cached(rungs[i].name)) {
        out[i] = m->timing;
        anyTimed |= std::isfinite(m->timing.medianMs);
        continue;
      }
      const double p = predict(rungs[i]);
      if (!(p > ctx_.farMs())) {
        todo.push_back(i);
        continue;
      }
      predicted[i] = p;
      out[i].skipped =
          "predicted " + msText(p) + " from smaller scenes or resolutions: not measured";
      out[i].predictedMs = p;
      if (least == rungs.size() || p < predicted[least]) least = i;
    }
    const bool probeLeast = least < rungs.size() && rungs.size() > 1 && !anyTimed &&
                            (todo.empty() || predicted[least] < 2 * ctx_.farMs());
    for (size_t i = 0; i < rungs.size(); ++i)
      if (std::isfinite(predicted[i]) && !(probeLeast && i == least))
        addToHistory(rungs[i], predicted[i]);
    if (probeLeast) {
      out[least].skipped.clear();
      todo.push_back(least);
    }
    measureNew(rungs, todo, out);
    for (size_t i = 0; i < rungs.size(); ++i)
      if (!cached(rungs[i].name)) done_.push_back({rungs[i], out[i]});
    return out;
  }

  std::vector<Rung> ladder(const Rung& base) {
    ensureErrors();
    std::vector<Rung> rungs;
    for (Rung r : lossy_) {
      for (const auto& [name, e] : images_.errors.errors)
        if (name == r.name)
          r.flip = std::isfinite(e.flip) ? e.flip : e.meanAbs, r.pixelsOver = e.pixelsOver;
      rungs.push_back(onTop(base, r));
    }
    orderLadder(rungs);
    return rungs;
  }

  const std::vector<Measured>& measured() const { return done_; }
  const Image& bestLosslessImage() const { return bestImage_; }

 private:
  const Measured* cached(const std::string& name) const {
    for (const Measured& m : done_)
      if (m.rung.name == name) return &m;
    return nullptr;
  }

  void measureNew(const std::vector<Rung>& rungs, const std::vector<size_t>& todo,
                  std::vector<Timing>& out) {
    std::vector<Config> configs;
    for (size_t i : todo) configs.push_back(configFor(base_, ctx_.none, rungs[i]));
    Batch b = measureConfigs(ctx_, sc_.scene, configs);
    for (size_t k = 0; k < todo.size(); ++k) {
      out[todo[k]] = b.timings[k];
      remember(rungs[todo[k]], b.timings[k], b.images[k]);
    }
  }

  // The lower of the extrapolations from smaller resolutions (same scene) and smaller N (same
  // resolution): NaN when neither has enough points.
  double predict(const Rung& r) const {
    const std::string b = backendName(base_.options());
    double p =
        predictFrom(ctx_.byPixels, key3(b, sc_.label, r.name), double(res_.width) * res_.height, 1);
    if (sc_.generated) {
      const double q = predictFrom(ctx_.byN, key3(b, res_.label(), r.name), sc_.spheres, 2);
      p = std::isfinite(p) ? (std::isfinite(q) ? std::min(p, q) : p) : q;
    }
    return p;
  }

  void addToHistory(const Rung& r, double ms) {
    const std::string b = backendName(base_.options());
    ctx_.byPixels[key3(b, sc_.label, r.name)].push_back({double(res_.width) * res_.height, ms});
    if (sc_.generated) ctx_.byN[key3(b, res_.label(), r.name)].push_back({double(sc_.spheres), ms});
  }

  void remember(const Rung& r, const Timing& t, Image& img) {
    if (!std::isfinite(t.medianMs)) return;
    addToHistory(r, t.medianMs);
    if (r.lossy || img.width() == 0 || (bestImage_.width() > 0 && t.medianMs >= bestMs_)) return;
    bestImage_ = std::move(img);
    bestMs_ = t.medianMs;
  }

  void ensureErrors() {
    if (images_.haveErrors) return;
    images_.haveErrors = true;
    images_.errors.scene = sc_.label;
    images_.errors.resolution = res_.label();
    for (const Rung& r : lossy_) {
      ctx_.checkTime();
      Config c = configFor(referenceBase(), ctx_.none, r);
      if (sc_.spheres > 200) c.setStructure(Structure::Bvh, "budget rung image");
      const Image img = Pipeline(sc_.scene, c).render();
      images_.errors.errors.push_back({r.name, errorMetrics(images_.reference, img, ctx_.o.flip)});
      ctx_.tick();  // a frame and its FLIP: counted as one frame of progress
    }
  }

  Config referenceBase() const {
    Config c = base_;
    c.setBackend(defaultBackend().name, "budget reference");
    return c;
  }

  Context& ctx_;
  const SceneCase& sc_;
  Resolution res_;
  Config base_;
  ImageSet& images_;
  const std::vector<Rung>& lossy_;
  std::vector<Measured> done_;
  Image bestImage_;
  double bestMs_ = 0.0;
};

std::string thesisLabel(const std::string& path) {
  return util::split(std::filesystem::path(path).stem().string(), '_').front();
}

// The scenes of the shard (all without --shard), loaded or generated.
std::vector<SceneCase> sceneCases(const BudgetOptions& o) {
  std::vector<SceneCase> out;
  size_t index = 0;
  for (const std::string& path : o.thesisScenes) {
    if (!o.shard.takes(index++)) continue;
    SceneInput in = loadSceneOrConfig(path);
    SceneCase sc;
    sc.label = thesisLabel(path);
    sc.index = index - 1;
    sc.spheres = int(in.scene.spheres.size());
    sc.scene = std::move(in.scene);
    sc.config = in.config;
    out.push_back(std::move(sc));
  }
  for (int n : o.spheres) {
    if (!o.shard.takes(index++)) continue;
    SceneCase sc;
    sc.label = "N=" + std::to_string(n);
    sc.index = index - 1;
    sc.spheres = n;
    sc.generated = true;
    sc.scene = makeRandomScene(n, o.lights, o.seed);
    out.push_back(std::move(sc));
  }
  return out;
}

Config cellBase(const BudgetOptions& o, const SceneCase& sc, const Resolution& r,
                const std::string& backend) {
  Config c = sc.config;
  for (const std::string& s : o.sets) {
    const auto kv = util::splitKeyValue(s);
    if (kv) c.set(kv->key, kv->value, "--set");
  }
  c.setResolution(r.width, r.height, "--resolutions");
  c.setBackend(backend, "--backends");
  return c;
}

// A generated scene whose lossiest rung (or build) at smaller N extrapolates far over budget.
std::string predictedCellSkip(const Context& ctx, const SceneCase& sc, const Resolution& r,
                              const std::string& b) {
  if (!sc.generated) return "";
  const double frame = predictFrom(ctx.lossiestByN, key3(b, r.label(), ""), sc.spheres, 2);
  if (std::isfinite(frame) && frame > ctx.farMs())
    return "predicted " + msText(frame) +
           " at the lossiest setting (extrapolated from smaller N): not measured";
  const double build = predictFrom(ctx.buildByN, b, sc.spheres, 2);
  if (std::isfinite(build) && build > ctx.o.maxBuildMs)
    return "backend build predicted " + msText(build) +
           " (extrapolated from smaller N): not measured";
  return "";
}

CellResult emptyCell(const SceneCase& sc, const Resolution& r, const std::string& b) {
  CellResult c;
  c.scene = sc.label;
  c.spheres = sc.spheres;
  c.resolution = r;
  c.backend = b;
  return c;
}

void allAnswers(CellResult& cell, const BudgetOptions& o, Fit fit, const std::string& note) {
  cell.answers.clear();
  for (double budget : o.budgetsMs) {
    Answer a;
    a.budgetMs = budget;
    a.fit = fit;
    a.note = note;
    cell.answers.push_back(a);
  }
}

void learnFromCell(Context& ctx, const SceneCase& sc, const CellResult& cell) {
  if (!sc.generated) return;
  double build = kUnmeasured;
  for (const Measured& m : cell.measured)
    if (!m.rung.lossy && m.timing.buildMs > 0 && !(m.timing.buildMs >= build))
      build = m.timing.buildMs;
  if (std::isfinite(build))
    ctx.buildByN[cell.backend].push_back({double(sc.spheres), std::max(build, 1e-3)});
  for (const Answer& a : cell.answers)
    if (a.fit == Fit::NoFit && std::isfinite(a.timing.medianMs) && a.rung.lossy) {
      const std::string key = key3(cell.backend, cell.resolution.label(), "");
      ctx.lossiestByN[key].push_back({double(sc.spheres), a.timing.medianMs});
      break;
    }
}

CellResult measureCell(Context& ctx, const SceneCase& sc, const Resolution& r,
                       const std::string& backend, ImageSet& images,
                       const std::vector<Rung>& lossless, const std::vector<Rung>& lossy) {
  CellResult cell = emptyCell(sc, r, backend);
  const std::string skip = predictedCellSkip(ctx, sc, r, backend);
  if (!skip.empty()) {
    allAnswers(cell, ctx.o, Fit::Skipped, skip);
    return cell;
  }
  const Config base = cellBase(ctx.o, sc, r, backend);
  if (images.reference.width() == 0) {
    images.reference = referenceImage(sc.scene, base, ctx.none);
    images.errors.truth = truthDescription(sc.scene, base);
  }
  CellMeasurer m(ctx, sc, r, base, images, lossy);
  const std::vector<Rung> candidates = distinctFor(lossless, base, ctx.none);
  const MeasureFn measure = [&](const std::vector<Rung>& rs) { return m.measure(rs); };
  const LadderFn ladder = [&](const Rung& b) { return m.ladder(b); };
  for (double budget : ctx.o.budgetsMs)
    cell.answers.push_back(searchCell(candidates, ladder, budget, measure));
  cell.measured = m.measured();
  if (m.bestLosslessImage().width() > 0)
    cell.losslessPixelsOver =
        int64_t(errorMetrics(images.reference, m.bestLosslessImage(), false).pixelsOver);
  return cell;
}

// Tab C.1 today: the thesis scenes at 320x240, the four rows interleaved, per backend.
void thesisRows(Context& ctx, BudgetRun& run, const std::vector<SceneCase>& cases,
                const std::vector<Preset>& presets) {
  static const char* names[] = {"none", "thesis-c1-lossless", "thesis-c1-lossy", "thesis-c1-both"};
  static const std::vector<std::vector<double>> published = {
      {0.70, 0.40, 0.34, 0.30}, {0.64, 0.41, 0.20, 0.19}, {5.42, 1.93, 1.77, 1.51}};
  for (size_t s = 0; s < cases.size() && !cases[s].generated; ++s)
    for (const std::string& b : ctx.o.backends) {
      const size_t i = cases[s].index;  // the thesis scene's place, so a shard keeps its figures
      ThesisRow row{
          cases[s].label, b, i < published.size() ? published[i] : std::vector<double>{}, {}};
      std::vector<Config> configs;
      for (const char* n : names) {
        const Preset* p = findPreset(presets, n);
        Rung r;
        r.name = n;
        if (p) r.sets = p->sets;
        configs.push_back(configFor(cellBase(ctx.o, cases[s], {320, 240}, b), ctx.none, r));
      }
      ctx.label = cases[s].label + " " + b + " Tab C.1";
      for (const Timing& t : measureConfigs(ctx, cases[s].scene, configs).timings)
        row.todayMs.push_back(t.medianMs);
      run.thesis.push_back(row);
    }
}

// The cells still to run that the driver will skip, as it now predicts (for the ETA).
void markSkips(Context& ctx, const std::vector<SceneCase>& cases) {
  size_t i = 0;
  for (const SceneCase& sc : cases)
    for (const Resolution& r : ctx.o.resolutions)
      for (const std::string& b : ctx.o.backends)
        if (i++ >= size_t(ctx.cellsDone))
          ctx.order[i - 1].skipped = !predictedCellSkip(ctx, sc, r, b).empty();
}

void measureAll(Context& ctx, BudgetRun& run, const std::vector<SceneCase>& cases,
                const std::vector<Preset>& presets) {
  const std::vector<Rung> lossless = losslessRungs(presets), lossy = lossyRungs(presets);
  bool stopped = false;
  try {
    thesisRows(ctx, run, cases, presets);
  } catch (const OutOfTime&) {
    stopped = true;
  }
  for (const SceneCase& sc : cases)
    for (const Resolution& r : ctx.o.resolutions) {
      ImageSet images;
      for (const std::string& b : ctx.o.backends) {
        ctx.label = sc.label + " " + r.label() + " " + b;
        CellResult cell = emptyCell(sc, r, b);
        if (!stopped) {
          try {
            ctx.cellStartS = ctx.elapsed();
            cell = measureCell(ctx, sc, r, b, images, lossless, lossy);
            cell.seconds = ctx.elapsed() - ctx.cellStartS;
            learnFromCell(ctx, sc, cell);
            ctx.order[size_t(ctx.cellsDone)].skipped =
                !cell.answers.empty() && cell.answers[0].fit == Fit::Skipped;
            ctx.cost.measured(ctx.order[size_t(ctx.cellsDone)], spentOf(cell));
            markSkips(ctx, cases);
          } catch (const OutOfTime&) {
            stopped = true;
          }
        }
        if (stopped) allAnswers(cell, ctx.o, Fit::NotMeasured, "stopped by " + stopCause());
        run.cells.push_back(std::move(cell));
        ++ctx.cellsDone;
      }
      if (images.haveErrors) run.errors.push_back(images.errors);
    }
  if (stopped)
    run.complete = false, run.stopReason = util::interrupted() ? stopCause() + " stopped the run"
                                                               : "--max-minutes reached";
}

}  // namespace

std::vector<std::string> budgetSceneLabels(const BudgetOptions& o) {
  std::vector<std::string> labels;
  for (const std::string& path : o.thesisScenes) labels.push_back(thesisLabel(path));
  for (int n : o.spheres) labels.push_back("N=" + std::to_string(n));
  return labels;
}

BudgetRun runBudget(const BudgetOptions& options, const std::vector<Preset>& presets,
                    const util::Progress* progress) {
  const Preset* none = findPreset(presets, "none");
  if (!none) throw InputError("the presets have no 'none' (the baseline)");
  BudgetRun run;
  run.options = options;
  run.machine = budgetMachine(options);
  run.reference = referenceDescription();
  run.ladder = lossyRungs(presets);
  run.allScenes = budgetSceneLabels(options);
  const std::vector<SceneCase> cases = sceneCases(options);
  Context ctx(options, *none, progress);
  ctx.deadlineS = options.maxMinutes * 60.0;
  for (const SceneCase& sc : cases)
    for (const Resolution& r : options.resolutions)
      for (const std::string& b : options.backends)
        ctx.order.push_back({b, sc.spheres, int64_t(r.width) * r.height, false});
  ctx.cellsTotal = int(ctx.order.size());
  measureAll(ctx, run, cases, presets);
  std::ifstream f("/proc/loadavg");
  std::getline(f, run.machine.loadAfter);
  run.seconds = ctx.elapsed();
  return run;
}

}  // namespace tt::bench
