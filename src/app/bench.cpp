// twintrace bench: hand-written versus Embree, frame time against error, the thesis's tables and
// scaling. Argument parsing only; the work lives in src/bench (bench::runBenchCommand).
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "backends/table.h"
#include "bench/bench_command.h"
#include "core/error.h"
#include "scene/presets.h"
#include "scene/random_scene.h"
#include "util/files.h"
#include "util/progress.h"
#include "util/strings.h"

namespace tt {

namespace {

// The flags' texts, before they are checked into a bench::BenchCommand.
struct Texts {
  std::vector<std::string> backends;
  std::string maxSlowdown = "10%", seed, scale, camera = "static", layout = "field", shard;
};

void addPlanOptions(CLI::App& app, bench::BenchCommand& c, Texts& t) {
  app.add_option("scenes", c.scenes, "scenes or configs (default: thesis scenes 1-3)")
      ->type_name("SCENES...");
  app.add_option("--backends", t.backends,
                 "backends, comma-separated (default all: " + backendList() + ")")
      ->allow_extra_args(false);
  app.add_option("--backend", t.backends, "one backend (same as --backends B)")
      ->allow_extra_args(false);
  app.add_option("--presets", c.presetNames,
                 "presets from the presets file, A,B or all (default: all whose "
                 "switches exist)")
      ->allow_extra_args(false);
  app.add_option("--presets-file", c.presetsFile, "default tools/presets.txt");
  app.add_flag("--list-presets", c.listPresets, "print the presets and exit");
  app.add_option("--runs", c.runs, "timed frames per variant (default 15, as the thesis)")
      ->check(CLI::Range(1, 10000));
  app.add_option("--warmup", c.warmup, "warm-up frames per variant (default 2)")
      ->check(CLI::Range(0, 1000));
  app.add_flag("!--no-flip", c.flip, "skip the FLIP metric (faster)");
  app.add_option(
      "--shard", t.shard,
      "K/N: only the scenes whose index (SCENES, or with --budget the scenes then the "
      "--spheres) is K-1 mod N (a CI matrix; join the --json files with twintrace merge)");
  app.add_option("--camera", t.camera,
                 "static (default) | orbit: the timed frames turn once about the target")
      ->check(CLI::IsMember({"static", "orbit"}));
}

// bench --budget MS (issue 15): the best image quality that fits a frame budget.
void addBudgetOptions(CLI::App& app, bench::BudgetRequest& b) {
  app.add_option("--budget", b.budgets,
                 "frame budgets in ms, e.g. 16.7,33.3: what fits (see below)");
  app.add_option("--resolutions", b.resolutions,
                 "with --budget: WxH,... (default 320x240,640x480,1280x720,1920x1080)");
  app.add_option("--spheres", b.spheres,
                 "with --budget: generated scenes of N1,N2,... spheres (default "
                 "10,100,1000,10000,100000,1000000)");
  app.add_option("--max-minutes", b.maxMinutes,
                 "with --budget: stop after M minutes, writing what was measured");
}

void addOutputOptions(CLI::App& app, bench::BenchOutputs& o, Texts& t) {
  app.add_option("--json", o.json,
                 "every raw run and the run's context (CPU, cores, date, commit, build) as JSON");
  app.add_option("--csv", o.csv, "every raw run as CSV");
  app.add_option(
      "--report", o.report,
      "DIR/index.html: the time/error plot, or with --scale the log-log plots (not with --thesis)");
  app.add_option("--baseline", o.baselinePath,
                 "compare with an earlier --json run case by case; exit 5 when a "
                 "case is slower by more than --max-slowdown (Mann-Whitney U, p < 0.05)");
  app.add_option("--max-slowdown", t.maxSlowdown, "the gate's threshold, in percent (default 10%)");
  app.add_option(
      "--junit", o.junit,
      "with --baseline: the gate as JUnit XML, a testcase per case, a slower one failing");
  app.add_flag(
      "-q,--quiet", [](int64_t) { setQuiet(true); }, "no progress lines on stderr");
}

void addModeOptions(CLI::App& app, bench::BenchCommand& c, Texts& t) {
  app.add_flag("--thesis", c.thesis,
               "rerun the thesis's tables (tools/thesis_tables.txt), 2004 figures beside");
  app.add_option("--tables", c.tables, "with --thesis: only these tables, e.g. 3.4.1,C.1")
      ->allow_extra_args(false);
  app.add_option("--tables-file", c.tablesFile, "default tools/thesis_tables.txt");
  app.add_option("--scale", t.scale,
                 "random scenes of N1,N2,... spheres (one child process per point: peak RSS)");
  app.add_option("--lights", c.scale.lights, "lights of the --scale scenes (default 3)")
      ->check(CLI::Range(0, 64));
  app.add_option("--seed", t.seed,
                 "random seed of the --scale scenes (unsigned 64-bit, default 1)");
  app.add_option("--layout", t.layout,
                 std::string("how the --scale scenes' spheres lie: ") + layoutNames() +
                     " (default field; tools/make_random_scene.py writes the same)");
  app.add_option("--scale-budget", c.scale.budgetSeconds,
                 "skip --scale points predicted slower than SEC (default 60)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--scale-point", c.scalePoint, "")->group("");  // the child side of --scale
}

// --max-slowdown "10%" or "10": percent, as a fraction.
double slowdownFraction(const std::string& text) {
  std::string t = text;
  if (!t.empty() && t.back() == '%') t.pop_back();
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || *end || !std::isfinite(v) || v < 0)
    throw UsageError("--max-slowdown needs a non-negative percentage, got '" + text + "'");
  return v / 100.0;
}

void parseTexts(const Texts& t, bench::BenchCommand& c) {
  if (!t.seed.empty()) {
    const auto seed = util::parseUnsigned(t.seed);
    if (!seed) throw UsageError("--seed needs an unsigned 64-bit integer, got '" + t.seed + "'");
    c.scale.seed = *seed;
  }
  for (const std::string& s : util::splitList(t.scale)) {
    char* end = nullptr;
    const long n = std::strtol(s.c_str(), &end, 10);
    if (*end || n < 0 || n > 100000000)
      throw UsageError("--scale needs sphere counts, got '" + s + "'");
    c.scale.sizes.push_back(int(n));
  }
  const std::optional<Layout> layout = parseLayout(t.layout);
  if (!layout)
    throw UsageError(std::string("--layout must be one of ") + layoutNames() + ", got '" +
                     t.layout + "'");
  c.scale.layout = *layout;
  c.outputs.maxSlowdown = slowdownFraction(t.maxSlowdown);
  c.orbit = t.camera == "orbit";
  c.shard = shardOption("--shard", t.shard);
  c.backends = flatten(t.backends);
  for (const std::string& b : c.backends) requireBackend("--backends", b);
}

// The combinations no mode takes, refused before anything runs.
void checkCombinations(const bench::BenchCommand& c) {
  const bench::BenchOutputs& o = c.outputs;
  if (c.thesis || !c.scale.sizes.empty()) {  // only the plain bench writes files
    const char* mode = c.thesis ? "--thesis" : "--scale";
    for (const auto& [flag, value] :
         {std::pair{"--json", &o.json}, {"--csv", &o.csv}, {"--report", &o.report}})
      if (!value->empty() && !(value == &o.report && !c.thesis))  // --scale plots go to --report
        throw UsageError(std::string(flag) + " is not supported with " + mode);
    if (!o.baselinePath.empty())
      throw UsageError(std::string("--baseline is not supported with ") + mode);
    if (!c.shard.whole()) throw UsageError(std::string("--shard is not supported with ") + mode);
  }
  if (!o.junit.empty() && o.baselinePath.empty())
    throw UsageError("--junit needs --baseline (the gate)");
  if (!c.budget.budgets.empty() && !o.baselinePath.empty())
    throw UsageError("--baseline is not supported with --budget");
  if (!c.presetNames.empty() && c.presetNames != std::vector<std::string>{"all"}) {
    const std::vector<Preset> presets = loadPresets(util::findDataFile(c.presetsFile));
    for (const std::string& n : c.presetNames)
      if (!findPreset(presets, n))
        throw UsageError("unknown preset '" + n + "' (see --list-presets)");
  }
  Config probe;  // every --set must be a known switch
  for (const std::string& s : c.sets) applySet(probe, s);
  const bench::BudgetRequest& b = c.budget;
  if (b.budgets.empty() && !(b.resolutions + b.spheres + b.maxMinutes).empty())
    throw UsageError("--resolutions, --spheres and --max-minutes need --budget");
}

}  // namespace

int runBench(int argc, char** argv) {
  CLI::App app(
      "For every scene x backend x preset: warm-up frames, then N timed frames interleaved\n"
      "(A B A B ...); median/min/max frame time, Mrays/s, speed-up 1 - t/t_base paired run by\n"
      "run, and the error against the scene's lossless reference (preset none, backend thesis):\n"
      "mean abs, RMSE, PSNR, max, pixels over 1/255, mean FLIP.\n"
      "  twintrace bench [SCENES...] [options]\n"
      "  twintrace bench --thesis [--tables 3.4.1,C.1] [options]\n"
      "  twintrace bench --scale 100,1000,10000 [--lights L] [--seed S] [options]",
      "twintrace bench");
  describeExits(app, "0 ok, 4 unreadable scene, presets or baseline, 5 slower than --baseline");
  bench::BenchCommand c;
  Texts t;
  SwitchOptions switches;
  addPlanOptions(app, c, t);
  addOutputOptions(app, c.outputs, t);
  addModeOptions(app, c, t);
  addBudgetOptions(app, c.budget);
  switches.add(app, "--width", "resolution.width");
  switches.add(app, "--height", "resolution.height");
  switches.add(app, "--threads", "threads.value");
  switches.addSet(app);
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  c.presetNames = flatten(c.presetNames);
  c.tables = flatten(c.tables);
  c.sets = switches.sets(app);
  c.runsGiven = app.count("--runs") > 0;
  c.warmupGiven = app.count("--warmup") > 0;
  parseTexts(t, c);
  checkCombinations(c);
  c.budget.command = "twintrace";
  for (int i = 0; i < argc; ++i) c.budget.command += " " + std::string(argv[i]);
  const util::Progress progressLine = util::stderrProgress("bench");
  const int slower = bench::runBenchCommand(c, quiet() ? nullptr : &progressLine, stdout);
  return slower > 0 ? kExitSlower : kExitOk;
}

}  // namespace tt
