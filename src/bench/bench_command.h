// What `twintrace bench` does once its arguments are parsed and checked (src/app/bench.cpp):
// the plain run with its table, files and baseline gate, the presets list and the thesis tables.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "bench/bench_thesis.h"
#include "bench/budget.h"
#include "bench/scale.h"
#include "scene/presets.h"
#include "util/progress.h"

namespace tt::bench {

// One scene of a plan: loaded from a scene or config file, the common --set switches applied
// (already checked).
BenchScene loadBenchScene(const std::string& path, const std::vector<std::string>& sets);

// An earlier --json run. Throws InputError when it cannot be read or is not JSON.
nlohmann::json readBaseline(const std::string& path);

struct BenchOutputs {
  std::string json, csv, report;  // "" for none
  std::string baselinePath;       // an earlier --json run to gate against, "" for none
  std::string junit;              // the gate as JUnit XML (needs a baseline), "" for none
  nlohmann::json baseline;        // its contents (readBaseline)
  double maxSlowdown = 0.10;      // the gate's threshold, a fraction
};

// Runs the plan, prints its table (and the gate's) to `out` and writes the files asked for.
// Returns the number of cases slower than the baseline (0 without one).
int runBenchPlan(const BenchPlan& plan, const BenchOutputs& outputs, const util::Progress* progress,
                 std::FILE* out);

// Everything `twintrace bench` was asked, parsed and checked by src/app/bench.cpp.
struct BenchCommand {
  std::vector<std::string> scenes;    // "": the thesis scenes 1-3
  std::vector<std::string> backends;  // "": every float backend (the default one with --thesis)
  std::vector<std::string> presetNames, sets, tables;
  std::string presetsFile = "tools/presets.txt", tablesFile = "tools/thesis_tables.txt";
  BenchOutputs outputs;
  int runs = 15, warmup = 2;
  bool runsGiven = false, warmupGiven = false;  // --scale and --budget have defaults of their own
  bool flip = true, orbit = false, thesis = false, listPresets = false;
  ScaleRequest scale;     // --scale (scale.sizes empty: not asked)
  int scalePoint = -1;    // >= 0: the child side of --scale
  BudgetRequest budget;   // --budget (budget.budgets empty: not asked)
  util::Shard shard;      // --shard K/N: the scenes whose index is K-1 mod N (plain and --budget)
};

// Runs the mode `command` asks for, printing to `out` (progress lines to `progress`, may be
// null). Returns the number of cases slower than --baseline (0 without one).
int runBenchCommand(BenchCommand& command, const util::Progress* progress, std::FILE* out);

// bench --list-presets: one line per preset, its switches, and why it cannot run if it cannot.
void printPresets(const std::vector<Preset>& presets, std::FILE* out);

// bench --thesis: the tables of `tablesFile` (as given; found with util::findDataFile), printed
// beside the 2004 figures.
void runThesisCommand(const ThesisOptions& options, const std::string& tablesFile,
                      const std::vector<Preset>& presets, const util::Progress* progress,
                      std::FILE* out);

}  // namespace tt::bench
