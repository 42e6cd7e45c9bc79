// `twintrace bench --budget MS` (issue 15): the thesis's question -- what has to be given up in
// image quality and scene complexity to ray trace in real time on one computer -- answered for
// this machine. For every scene (N generated spheres, the thesis scenes 1-3), resolution and
// backend: the fastest lossless preset if it fits the frame budget, else the first rung of a
// lossy ladder ordered by measured error that fits, else "does not fit".
//
// The search (searchCell) is a pure function over a measure callback, so tests drive it with
// injected timings; runBudget is the driver that renders, and the writers turn its BudgetRun
// into tables, JSON and an HTML page.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "backends/table.h"
#include "bench/bench.h"
#include "bench/eta.h"
#include "metrics/image_metrics.h"
#include "scene/ladder.h"

namespace tt::bench {

using ::tt::Rung;

constexpr double kUnmeasured = std::numeric_limits<double>::quiet_NaN();

// ---- the search (pure) -----------------------------------------------------------------------
struct Timing {
  std::vector<double> ms;  // timed frames (a pruned configuration: its one probe frame)
  double medianMs = kUnmeasured, minMs = kUnmeasured, maxMs = kUnmeasured, buildMs = 0.0;
  double predictedMs = kUnmeasured;  // set when skipped on a prediction
  std::string
      skipped;  // non-empty: not timed in full, and why (predicted or probed far over budget)
};
Timing timingOf(std::vector<double> ms, double buildMs);  // median/min/max of the frames

enum class Fit { Lossless, Lossy, NoFit, Skipped, NotMeasured };
const char* fitName(Fit fit);

struct Answer {
  double budgetMs = 0.0;
  Fit fit = Fit::NotMeasured;
  Rung rung;               // the configuration that fits (NoFit: the lossiest one measured)
  Timing timing;           // its timing
  bool straddles = false;  // its min..max spread contains the budget
  std::string note;
};

// Times a batch of configurations, interleaved; one Timing per rung, in order.
using MeasureFn = std::function<std::vector<Timing>(const std::vector<Rung>&)>;
// The lossy ladder for a lossless base, ordered by error (called only when no lossless one fits).
using LadderFn = std::function<std::vector<Rung>(const Rung& base)>;

// Every lossless candidate measured in one interleaved batch; the one with the lowest median is
// the lossless choice and fits when its median <= budget. Otherwise the ladder's cheapest rung
// (probeFirst, else the last) is timed first: when even it does not fit, the cell does not fit
// and nothing else is timed. Else the rungs are measured one by one, stopping at the first whose
// median fits. Rungs whose timing is `skipped` never fit. Nothing else lossier than the answer
// is measured.
Answer searchCell(const std::vector<Rung>& lossless, const LadderFn& ladder, double budgetMs,
                  const MeasureFn& measure);

// The ladder itself (Rung, onTop, orderLadder, lossyRungs, losslessRungs): scene/ladder.h, shared
// with view --budget.

// y at x extrapolated from measured (xs, ys) (x ascending, ys > 0): a power law through the last
// two points (exponent clamped to [0, 2]), linear in x from one point; NaN without points.
double predictMs(const std::vector<double>& xs, const std::vector<double>& ys, double x);
// "12.3 ms", for the notes of a skipped measurement.
std::string msText(double ms);

// ---- the run ---------------------------------------------------------------------------------
struct Resolution {
  int width = 0, height = 0;
  std::string label() const { return std::to_string(width) + "x" + std::to_string(height); }
};

struct BudgetOptions {
  std::vector<double> budgetsMs{16.7};
  std::vector<Resolution> resolutions{{320, 240}, {640, 480}, {1280, 720}, {1920, 1080}};
  std::vector<int> spheres{10, 100, 1000, 10000, 100000, 1000000};
  std::vector<std::string> thesisScenes;  // config files of the thesis scenes (may be empty)
  std::vector<std::string> backends = defaultPair();
  std::vector<std::string> sets;  // --set/--threads ... applied to every cell
  int runs = 5, warmup = 1, lights = 3;
  uint64_t seed = 1;
  double maxMinutes = 0.0;  // 0: no limit
  double farFactor =
      3.0;  // "far over budget": predicted or probed above farFactor x the largest budget
  double maxBuildMs = 60000.0;  // skip a cell whose backend build is predicted longer
  bool flip = true;
  std::string command;  // the command line, for the report
  util::Shard shard;    // --shard K/N: the scenes (thesis scenes, then spheres) K-1 mod N
};

// The lossy rungs' error, measured once per (scene, resolution) on the reference backend.
struct ErrorSet {
  std::string scene, resolution;
  std::string truth;  // what the errors are measured against (truthDescription)
  std::vector<std::pair<std::string, ErrorMetrics>> errors;  // lossy rung name -> error
};

struct Measured {
  Rung rung;
  Timing timing;
};

struct CellResult {
  std::string scene;  // "N=1000", "scene1"
  int spheres = 0;
  Resolution resolution;
  std::string backend;
  std::vector<Measured> measured;  // every configuration timed (or pruned) in the cell
  std::vector<Answer> answers;     // one per budget
  int64_t losslessPixelsOver =
      -1;                // the lossless choice's first frame against the reference, -1: not checked
  double seconds = 0.0;  // the cell's wall time, its error measurement included (the ETA's data)
};

CellSpent spentOf(const CellResult& cell);  // its seconds and the pipeline builds its timings made

// The thesis's Tab C.1 rows rerun today at 320x240.
struct ThesisRow {
  std::string scene, backend;
  std::vector<double> published;  // s: none, lossless, lossy, both
  std::vector<double> todayMs;    // median ms, same order
};

struct Machine {
  std::string cpu;
  int cores = 0, threads = 0;
  std::string loadBefore, loadAfter;  // /proc/loadavg as read
  std::string date, commit, march;    // when, what was built, for what (-march)
};

// Above this 1-minute load average per core, before the run or after it less its own render
// threads, its timings are marked as taken on a loaded machine (other work shared the cores).
constexpr double kLoadedPerCore = 0.5;
// This machine now (the load before the run; the caller reads the load after).
Machine budgetMachine(const BudgetOptions& o);
bool loadedMachine(const Machine& m);
// "idle (load 0.12 before, 0.30 after, 2 cores)" or "LOADED (...): timings pessimistic".
std::string loadText(const Machine& m);

// One shard of a merged run (twintrace merge): where its scenes were measured.
struct BudgetShard {
  std::string shard;  // "K/N"
  Machine machine;
  std::vector<std::string> scenes;
  double seconds = 0.0;
};

struct BudgetRun {
  BudgetOptions options;
  std::vector<std::string> allScenes;  // every scene's label before --shard, in measuring order
  std::vector<BudgetShard> shards;     // a merged run: each shard's machine (else empty)
  Machine machine;
  std::string reference;     // how the reference image was made
  std::vector<Rung> ladder;  // the lossy rungs, unordered
  std::vector<ErrorSet> errors;
  std::vector<CellResult> cells;
  std::vector<ThesisRow> thesis;
  bool complete = true;
  std::string stopReason;
  double seconds = 0.0;
};

// The truth every error of one (scene, resolution) is measured against (issue 22): the
// reference backend (double precision, brute force) while spheres x pixels <= kTruthWork (about
// 25 s a frame on a 2-core machine), else the thesis backend with preset `none` through its BVH
// (the flat loop's image bit for bit), since the brute force would take minutes a frame there.
constexpr double kTruthWork = 3e8;
Image referenceImage(const Scene& scene, const Config& cellConfig, const Preset& none);
// Which of the two referenceImage used, for the JSON's errors[].truth and the report.
std::string truthDescription(const Scene& scene, const Config& cellConfig);
std::string referenceDescription();

// Measures everything `options` asks; stops at --max-minutes with what it has (complete=false).
BudgetRun runBudget(const BudgetOptions& options, const std::vector<Preset>& presets,
                    const util::Progress* progress);

// ---- output ----------------------------------------------------------------------------------
void printBudgetTables(const BudgetRun& run, std::FILE* out);
std::string budgetJson(const BudgetRun& run);
// The run a budgetJson document holds (budget_read.cpp). Throws InputError naming `where`.
BudgetRun budgetFromJson(const std::string& text, const std::string& where);
// The scene labels of `o` in measuring order (thesis scenes "scene1", then "N=10", ...).
std::vector<std::string> budgetSceneLabels(const BudgetOptions& o);
void writeBudgetJson(const BudgetRun& run, const std::string& path);   // atomically
void writeBudgetReport(const BudgetRun& run, const std::string& dir);  // DIR/index.html, atomically

// ---- the verb --------------------------------------------------------------------------------
// The text of bench's budget flags; `twintrace bench` fills it and calls runBudgetCommand.
struct BudgetRequest {
  std::string budgets, resolutions, spheres, maxMinutes;
  std::vector<std::string> scenes, backends, sets;
  std::string presetsFile, json, report, command;
  int runs = -1, warmup = -1;  // -1: the budget defaults (5 runs, 1 warm-up)
  bool flip = true;
  util::Shard shard;
};
std::vector<double> parseBudgets(const std::string& text);
std::vector<Resolution> parseResolutions(const std::string& text);
std::vector<int> parseSpheres(const std::string& text);
int runBudgetCommand(const BudgetRequest& request);
const char* budgetHelp();

}  // namespace tt::bench
