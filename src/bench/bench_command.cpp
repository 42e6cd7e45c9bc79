#include "bench/bench_command.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "bench/bench_json.h"
#include "core/error.h"
#include "scene/loader.h"
#include "util/files.h"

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
  if (!o.json.empty()) writeJson(plan, results, o.json);
  if (!o.csv.empty()) writeCsv(results, o.csv);
  if (!o.report.empty()) {
    writeReport(plan, results, o.report);
    std::fprintf(out, "\nreport: %s/index.html\n", o.report.c_str());
  }
  if (o.baselinePath.empty()) return 0;
  const GateResult gate =
      compareRuns(o.baseline, benchJson(plan, results), o.maxSlowdown, o.baselinePath);
  printGate(gate, o.maxSlowdown, out);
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

}  // namespace tt::bench
