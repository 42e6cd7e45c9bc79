// twintrace bench: hand-written versus Embree, frame time against error, the thesis's tables and
// scaling. Argument parsing only; the work lives in src/bench.
#include "bench/bench_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "backends/table.h"
#include "bench/bench_thesis.h"
#include "bench/budget.h"
#include "bench/scale.h"
#include "core/error.h"
#include "util/files.h"
#include "util/progress.h"
#include "util/strings.h"

namespace tt {

namespace {

std::vector<std::string> splitComma(const std::string& s) { return util::splitList(s); }

struct Opts {
  std::vector<std::string> scenes, backends, presetNames, sets, tables;
  std::string presetsFile = "tools/presets.txt", tablesFile = "tools/thesis_tables.txt";
  std::string json, csv, report, baseline, maxSlowdown = "10%", seedText, scaleText;
  int runs = 15, warmup = 2, lights = 3, scalePoint = -1;
  bool runsGiven = false, warmupGiven = false;
  uint64_t seed = 1;
  bool thesis = false, flip = true, listPresets = false;
  std::string camera = "static";
  std::vector<int> scale;
  double budget = 60.0;
  bench::BudgetRequest frameBudget;  // --budget and its flags
};

bench::ScaleRequest scaleRequest(const Opts& o) {
  bench::ScaleRequest q;
  q.sizes = o.scale, q.backends = o.backends, q.sets = o.sets;
  q.lights = o.lights, q.seed = o.seed, q.budgetSeconds = o.budget, q.report = o.report;
  q.runs = o.runsGiven ? o.runs : 3, q.warmup = o.warmupGiven ? o.warmup : 1;
  return q;
}

void addPlanOptions(CLI::App& app, Opts& o, std::vector<std::string>& backends) {
  app.add_option("scenes", o.scenes, "scenes or configs (default: thesis scenes 1-3)")->type_name("SCENES...");
  app.add_option("--backends", backends, "backends, comma-separated (default all: " + backendList() + ")")
      ->allow_extra_args(false);
  app.add_option("--backend", backends, "one backend (same as --backends B)")->allow_extra_args(false);
  app.add_option("--presets", o.presetNames, "presets from the presets file, A,B or all (default: all whose "
                                             "switches exist)")
      ->allow_extra_args(false);
  app.add_option("--presets-file", o.presetsFile, "default tools/presets.txt");
  app.add_flag("--list-presets", o.listPresets, "print the presets and exit");
  app.add_option("--runs", o.runs, "timed frames per variant (default 15, as the thesis)")->check(CLI::Range(1, 10000));
  app.add_option("--warmup", o.warmup, "warm-up frames per variant (default 2)")->check(CLI::Range(0, 1000));
  app.add_flag("!--no-flip", o.flip, "skip the FLIP metric (faster)");
  app.add_option("--camera", o.camera, "static (default) | orbit: the timed frames turn once about the target")
      ->check(CLI::IsMember({"static", "orbit"}));
}

// bench --budget MS (issue 15): the best image quality that fits a frame budget.
void addBudgetOptions(CLI::App& app, bench::BudgetRequest& b) {
  app.add_option("--budget", b.budgets, "frame budgets in ms, e.g. 16.7,33.3: what fits (see below)");
  app.add_option("--resolutions", b.resolutions, "with --budget: WxH,... (default 320x240,640x480,1280x720,1920x1080)");
  app.add_option("--spheres", b.spheres, "with --budget: generated scenes of N1,N2,... spheres");
  app.add_option("--max-minutes", b.maxMinutes, "with --budget: stop after M minutes, writing what was measured");
}

int runFrameBudget(Opts& o, int argc, char** argv) {
  bench::BudgetRequest& q = o.frameBudget;
  q.scenes = o.scenes, q.backends = o.backends, q.sets = o.sets, q.presetsFile = o.presetsFile;
  q.json = o.json, q.report = o.report, q.flip = o.flip;
  q.runs = o.runsGiven ? o.runs : -1, q.warmup = o.warmupGiven ? o.warmup : -1;
  q.command = "twintrace";
  for (int i = 0; i < argc; ++i) q.command += " " + std::string(argv[i]);
  return bench::runBudgetCommand(q);
}

void addOutputOptions(CLI::App& app, Opts& o) {
  app.add_option("--json", o.json, "every raw run and the run's context (CPU, cores, date, commit, build) as JSON");
  app.add_option("--csv", o.csv, "every raw run as CSV");
  app.add_option(
      "--report", o.report,
      "DIR/index.html: the time/error plot, or with --scale the log-log plots (not with --thesis)");
  app.add_option("--baseline", o.baseline, "compare with an earlier --json run case by case; exit 5 when a case "
                                           "is slower by more than --max-slowdown (Mann-Whitney U, p < 0.05)");
  app.add_option("--max-slowdown", o.maxSlowdown, "the gate's threshold, in percent (default 10%)");
  app.add_flag("-q,--quiet", [](int64_t) { setQuiet(true); }, "no progress lines on stderr");
}

void addModeOptions(CLI::App& app, Opts& o) {
  app.add_flag("--thesis", o.thesis, "rerun the thesis's tables (tools/thesis_tables.txt), 2004 figures beside");
  app.add_option("--tables", o.tables, "with --thesis: only these tables, e.g. 3.4.1,C.1")->allow_extra_args(false);
  app.add_option("--tables-file", o.tablesFile, "default tools/thesis_tables.txt");
  app.add_option("--scale", o.scaleText, "random scenes of N1,N2,... spheres (one child process per point: peak RSS)");
  app.add_option("--lights", o.lights, "lights of the --scale scenes (default 3)")->check(CLI::Range(0, 64));
  app.add_option("--seed", o.seedText, "random seed of the --scale scenes (unsigned 64-bit, default 1)");
  app.add_option("--scale-budget", o.budget, "skip --scale points predicted slower than SEC (default 60)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--scale-point", o.scalePoint, "")->group("");  // the child side of --scale
}

void parseModeValues(Opts& o) {
  if (!o.seedText.empty()) {
    const auto seed = util::parseUnsigned(o.seedText);
    if (!seed) throw UsageError("--seed needs an unsigned 64-bit integer, got '" + o.seedText + "'");
    o.seed = *seed;
  }
  for (const std::string& s : splitComma(o.scaleText)) {
    char* end = nullptr;
    const long n = std::strtol(s.c_str(), &end, 10);
    if (*end || n < 0 || n > 100000000) throw UsageError("--scale needs sphere counts, got '" + s + "'");
    o.scale.push_back(int(n));
  }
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

int runPlan(Opts& o, const std::vector<Preset>& presets, const std::string& presetsPath);

}  // namespace

int runBench(int argc, char** argv) {
  CLI::App app("For every scene x backend x preset: warm-up frames, then N timed frames interleaved\n"
               "(A B A B ...); median/min/max frame time, Mrays/s, speed-up 1 - t/t_base paired run by\n"
               "run, and the error against the scene's lossless reference (preset none, backend thesis):\n"
               "mean abs, RMSE, PSNR, max, pixels over 1/255, mean FLIP.\n"
               "  twintrace bench [SCENES...] [options]\n"
               "  twintrace bench --thesis [--tables 3.4.1,C.1] [options]\n"
               "  twintrace bench --scale 100,1000,10000 [--lights L] [--seed S] [options]",
               "twintrace bench");
  describeExits(app, "0 ok, 4 unreadable scene, presets or baseline, 5 slower than --baseline");
  Opts o;
  std::vector<std::string> backends;
  SwitchOptions switches;
  addPlanOptions(app, o, backends);
  addOutputOptions(app, o);
  addModeOptions(app, o);
  addBudgetOptions(app, o.frameBudget);
  switches.add(app, "--width", "resolution.width");
  switches.add(app, "--height", "resolution.height");
  switches.add(app, "--threads", "threads.value");
  switches.addSet(app);
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  o.backends = flatten(backends);
  o.presetNames = flatten(o.presetNames);
  o.tables = flatten(o.tables);
  o.sets = switches.sets(app);
  o.runsGiven = app.count("--runs") > 0;
  o.warmupGiven = app.count("--warmup") > 0;
  parseModeValues(o);
  for (const std::string& b : o.backends) requireBackend("--backends", b);
  if (o.thesis || !o.scale.empty()) {  // only the plain bench writes files
    const char* mode = o.thesis ? "--thesis" : "--scale";
    for (const auto& [flag, value] : {std::pair{"--json", &o.json}, {"--csv", &o.csv}, {"--report", &o.report}})
      if (!value->empty() && !(value == &o.report && !o.thesis))  // --scale plots go to --report
        throw UsageError(std::string(flag) + " is not supported with " + mode);
    if (!o.baseline.empty()) throw UsageError(std::string("--baseline is not supported with ") + mode);
  }
  {  // every --set must be a known switch before anything runs
    Config probe;
    for (const std::string& s : o.sets) applySet(probe, s);
  }
  const bench::BudgetRequest& fb = o.frameBudget;
  if (fb.budgets.empty() && !(fb.resolutions + fb.spheres + fb.maxMinutes).empty())
    throw UsageError("--resolutions, --spheres and --max-minutes need --budget");
  if (!fb.budgets.empty()) return runFrameBudget(o, argc, argv);
  if (o.backends.empty()) o.backends = o.thesis ? std::vector<std::string>{defaultBackend().name} : floatBackendNames();

  if (o.scalePoint >= 0) {  // child side of --scale
    Config c;
    for (const std::string& s : o.sets) applySet(c, s);
    const bench::ScalePoint p =
        bench::measureScalePoint(o.scalePoint, o.lights, o.seed, o.backends.at(0), c, o.runs, o.warmup);
    std::printf("%s\n", bench::scalePointLine(p).c_str());
    return 0;
  }
  if (!o.scale.empty()) return bench::runScale(scaleRequest(o), stdout), 0;

  const std::string presetsPath = util::findDataFile(o.presetsFile);
  const std::vector<Preset> presets = loadPresets(presetsPath);
  if (o.listPresets) return bench::printPresets(presets, stdout), 0;
  const util::Progress progressLine = util::stderrProgress("bench");
  const util::Progress* progress = quiet() ? nullptr : &progressLine;

  if (o.thesis) {
    bench::ThesisOptions t;
    t.tables = o.tables;
    t.backends = o.backends;
    t.commonSets = o.sets;
    t.runs = o.runs;
    t.warmup = o.warmup;
    bench::runThesisCommand(t, o.tablesFile, presets, progress, stdout);
    return 0;
  }

  return runPlan(o, presets, presetsPath);
}

namespace {

// "none" first, then the presets --presets names (all whose switches exist by default).
std::vector<const Preset*> selectPresets(const Opts& o, const std::vector<Preset>& presets,
                                         const std::string& presetsPath) {
  const Preset* none = findPreset(presets, "none");
  if (!none) throw InputError(presetsPath + ": no preset 'none' (the lossless reference)");
  std::vector<const Preset*> out = {none};
  if (o.presetNames.empty() || (o.presetNames.size() == 1 && o.presetNames[0] == "all")) {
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
  for (const std::string& n : o.presetNames) {
    const Preset* p = findPreset(presets, n);
    if (!p) throw UsageError("unknown preset '" + n + "' (see --list-presets)");
    if (!p->error.empty()) throw InputError(p->error);
    if (p != none) out.push_back(p);
  }
  return out;
}

int runPlan(Opts& o, const std::vector<Preset>& presets, const std::string& presetsPath) {
  const util::Progress progressLine = util::stderrProgress("bench");
  const util::Progress* progress = quiet() ? nullptr : &progressLine;
  bench::BenchOutputs out;
  out.maxSlowdown = slowdownFraction(o.maxSlowdown);
  out.json = o.json, out.csv = o.csv, out.report = o.report, out.baselinePath = o.baseline;
  if (!o.baseline.empty()) out.baseline = bench::readBaseline(o.baseline);
  bench::BenchPlan plan;
  plan.runs = o.runs;
  plan.warmup = o.warmup;
  plan.flip = o.flip;
  plan.orbit = o.camera == "orbit";
  plan.backends = o.backends;
  plan.presets = selectPresets(o, presets, presetsPath);
  if (o.scenes.empty())
    for (const char* s : {"scenes/scene1_config.xml", "scenes/scene2_config.xml", "scenes/scene3_config.xml"})
      o.scenes.push_back(util::findDataFile(s));
  for (const std::string& path : o.scenes) plan.scenes.push_back(bench::loadBenchScene(path, o.sets));
  return bench::runBenchPlan(plan, out, progress, stdout) > 0 ? kExitSlower : kExitOk;
}

}  // namespace

}  // namespace tt
