#include "bench/bench_command.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "backends/table.h"
#include "bench/bench_json.h"
#include "core/error.h"
#include "scene/loader.h"
#include "util/files.h"
#include "util/interrupt.h"

namespace tt::bench {

BenchScene loadBenchScene(const std::string& path, const std::vector<std::string>& sets) {
  SceneInput in = loadSceneOrConfig(path);
  BenchScene bs;
  bs.path = path;
  bs.label = std::filesystem::path(path).stem().string();
  bs.scene = std::move(in.scene);
  bs.config = std::move(in.config);
  for (const std::string& s : sets) bs.config.assign(s, "--set");
  return bs;
}

nlohmann::json readBaseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the baseline");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
}

int runBenchPlan(const BenchPlan& plan, const BenchOutputs& o, const util::Progress* progress,
                 std::FILE* out) {
  std::vector<Result> results = runBench(plan, progress);
  printTable(plan, results, out);
  if (util::interrupted())
    std::fprintf(out, "PARTIAL RUN: %s stopped it; the scenes above were measured to the end\n",
                 util::signalName(util::interruptSignal()).c_str());
  if (!o.json.empty()) writeJson(plan, results, o.json);
  if (!o.csv.empty()) writeCsv(results, o.csv);
  if (!o.report.empty()) {
    writeReport(plan, results, o.report);
    std::fprintf(out, "\nreport: %s/index.html\n", o.report.c_str());
  }
  if (o.baselinePath.empty()) return 0;
  const nlohmann::json now = benchJson(plan, results);
  const GateResult gate = compareRuns(o.baseline, now, o.maxSlowdown, o.baselinePath);
  printGate(gate, o.maxSlowdown, out);
  if (!o.junit.empty())
    util::writeTextAtomically(o.junit, gateJunit(gate, o.maxSlowdown, now.at("context")));
  return gate.slower;
}

void printPresets(const std::vector<Preset>& presets, std::FILE* out) {
  for (const Preset& p : presets) {
    std::string sets;
    for (const auto& [k, v] : p.sets) sets += " " + k + "=" + v;
    std::fprintf(out, "%-18s %-8s%s%s\n", p.name.c_str(), p.lossy ? "lossy" : "lossless",
                 sets.c_str(), p.error.empty() ? "" : ("   [unavailable: " + p.error + "]").c_str());
  }
}

void runThesisCommand(const ThesisOptions& t, const std::string& tablesFile,
                      const std::vector<Preset>& presets, const util::Progress* progress,
                      std::FILE* out) {
  const auto tables = loadThesisTables(util::findDataFile(tablesFile));
  std::fprintf(out,
               "thesis tables (%s): 2004 = Pentium III 863 MHz, seconds/frame; ours = ms/frame, "
               "median of %d runs after %d warm-up\n",
               tablesFile.c_str(), t.runs, t.warmup);
  runThesisTables(tables, presets, t, out, progress);
}

namespace {

// "none" first, then the presets --presets names (all whose switches exist by default).
std::vector<const Preset*> selectPresets(const std::vector<std::string>& names,
                                         const std::vector<Preset>& presets,
                                         const std::string& presetsPath) {
  const Preset* none = findPreset(presets, "none");
  if (!none) throw InputError(presetsPath + ": no preset 'none' (the lossless reference)");
  std::vector<const Preset*> out = {none};
  if (names.empty() || (names.size() == 1 && names[0] == "all")) {
    for (const Preset& p : presets) {
      if (&p == none) continue;
      if (!p.error.empty()) {
        std::fprintf(stderr, "bench: skipping preset '%s': %s\n", p.name.c_str(), p.error.c_str());
        continue;
      }
      out.push_back(&p);
    }
    return out;
  }
  for (const std::string& n : names) {
    const Preset* p = findPreset(presets, n);
    if (!p) throw InputError(presetsPath + ": no preset '" + n + "'");  // the CLI checked the names
    if (!p->error.empty()) throw InputError(p->error);
    if (p != none) out.push_back(p);
  }
  return out;
}

int runPlan(BenchCommand& c, const std::vector<Preset>& presets, const std::string& presetsPath,
            const util::Progress* progress, std::FILE* out) {
  BenchOutputs& o = c.outputs;
  if (!o.baselinePath.empty()) o.baseline = readBaseline(o.baselinePath);
  BenchPlan plan;
  plan.runs = c.runs;
  plan.warmup = c.warmup;
  plan.flip = c.flip;
  plan.orbit = c.orbit;
  plan.backends = c.backends;
  plan.presets = selectPresets(c.presetNames, presets, presetsPath);
  if (c.scenes.empty()) c.scenes = thesisScenePaths();
  plan.shard = c.shard;
  plan.allScenes = c.scenes;
  for (size_t i = 0; i < c.scenes.size(); ++i)
    if (c.shard.takes(i)) plan.scenes.push_back(loadBenchScene(c.scenes[i], c.sets));
  if (!plan.scenes.empty()) return runBenchPlan(plan, o, progress, out);
  std::fprintf(out, "bench: shard %s takes none of the %zu scenes\n", c.shard.text().c_str(),
               c.scenes.size());
  if (!o.json.empty()) writeJson(plan, {}, o.json);
  return 0;
}

// The child side of --scale: one point, one line.
void runScaleChild(const BenchCommand& c, std::FILE* out) {
  const ScalePoint p = measureScalePoint(c.scalePoint, c.scale.lights, c.scale.seed, c.backends.at(0), c.sets,
                                         c.runs, c.warmup, c.scale.layout);
  std::fprintf(out, "%s\n", scalePointLine(p).c_str());
}

void runScaleCommand(BenchCommand& c, std::FILE* out) {
  ScaleRequest q = c.scale;
  q.backends = c.backends, q.sets = c.sets, q.report = c.outputs.report;
  q.runs = c.runsGiven ? c.runs : 3, q.warmup = c.warmupGiven ? c.warmup : 1;
  runScale(q, out);
}

int runBudget(BenchCommand& c) {
  BudgetRequest& q = c.budget;
  q.scenes = c.scenes, q.backends = c.backends, q.sets = c.sets, q.presetsFile = c.presetsFile;
  q.json = c.outputs.json, q.report = c.outputs.report, q.flip = c.flip;
  q.runs = c.runsGiven ? c.runs : -1, q.warmup = c.warmupGiven ? c.warmup : -1;
  q.shard = c.shard;
  return runBudgetCommand(q);
}

}  // namespace

int runBenchCommand(BenchCommand& c, const util::Progress* progress, std::FILE* out) {
  if (!c.budget.budgets.empty()) return runBudget(c);
  if (c.backends.empty())
    c.backends = c.thesis ? std::vector<std::string>{defaultBackend().name} : floatBackendNames();
  if (c.scalePoint >= 0) return runScaleChild(c, out), 0;
  if (!c.scale.sizes.empty()) return runScaleCommand(c, out), 0;
  const std::string presetsPath = util::findDataFile(c.presetsFile);
  const std::vector<Preset> presets = loadPresets(presetsPath);
  if (c.listPresets) return printPresets(presets, out), 0;
  if (!c.thesis) return runPlan(c, presets, presetsPath, progress, out);
  ThesisOptions t;
  t.tables = c.tables, t.backends = c.backends, t.commonSets = c.sets;
  t.runs = c.runs, t.warmup = c.warmup;
  runThesisCommand(t, c.tablesFile, presets, progress, out);
  return 0;
}

}  // namespace tt::bench
