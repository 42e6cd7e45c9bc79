// twintrace bench: hand-written versus Embree, frame time against error, the thesis's tables and
// scaling. Argument parsing only; the work lives in src/bench.
#include "bench/bench.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "backends/table.h"
#include "bench/bench_json.h"
#include "bench/bench_thesis.h"
#include "bench/budget.h"
#include "bench/plot.h"
#include "bench/scale.h"
#include "core/error.h"
#include "util/files.h"
#include "util/progress.h"
#include "util/strings.h"

namespace tt {

namespace {

std::vector<std::string> splitComma(const std::string& s) { return util::splitList(s); }

std::string shellQuote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

// "N^1.23", or "n/a" when the exponent could not be fitted (fewer than two measured points).
std::string powerOfN(double k) {
  if (!std::isfinite(k)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "N^%.2f", k);
  return b;
}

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

int runScale(const Opts& o, char** argv0) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  (void)argv0;
  const int runs = o.runsGiven ? o.runs : 3, warmup = o.warmupGiven ? o.warmup : 1;
  std::printf("scaling: random spheres + 1 plane, %d lights, seed %llu, %d runs after %d warm-up, one "
              "child process per point (peak RSS = its VmHWM)\n",
              o.lights, (unsigned long long)o.seed, runs, warmup);
  std::printf("%-13s %10s %10s %10s %10s %10s %11s %11s\n", "backend", "spheres", "median ms", "min", "max",
              "build ms", "peak RSS MB", "+scene MB");
  std::vector<bench::ScalePoint> points;  // for --report
  for (const std::string& b : o.backends) {
    std::vector<double> ns, ts, ms, bs;
    for (int n : o.scale) {
      if (ns.size() >= 1) {
        const double k = ns.size() >= 2 ? std::max(1.0, bench::growthExponent(ns, ts)) : 1.0;
        const double predicted = ts.back() * std::pow(n / ns.back(), k) * (runs + warmup) / 1e3;
        if (predicted > o.budget) {
          char why[128];
          std::snprintf(why, sizeof why, "skipped: predicted %.0f s > --scale-budget %.0f s",
                        predicted, o.budget);
          std::printf("%-13s %10d  %s\n", b.c_str(), n, why);
          std::fflush(stdout);
          bench::ScalePoint skip;
          skip.n = n, skip.backend = b, skip.skipped = why;
          points.push_back(skip);
          continue;
        }
      }
      std::string cmd = shellQuote(self) + " bench --scale-point " + std::to_string(n) + " --backends " +
                        shellQuote(b) + " --lights " + std::to_string(o.lights) + " --seed " +
                        std::to_string(o.seed) + " --runs " + std::to_string(runs) + " --warmup " +
                        std::to_string(warmup);
      for (const std::string& s : o.sets) cmd += " --set " + shellQuote(s);
      std::fprintf(stderr, "[bench --scale] %s: %d spheres ...\n", b.c_str(), n);
      FILE* p = ::popen(cmd.c_str(), "r");
      if (!p) throw std::runtime_error("cannot start " + self);
      char line[512];
      bench::ScalePoint pt;
      bool got = false;
      while (std::fgets(line, sizeof line, p)) {
        char name[64];
        if (std::sscanf(line, "SCALEPOINT %d %63s %lf %lf %lf %lf %lf %lf", &pt.n, name, &pt.medianMs, &pt.minMs,
                        &pt.maxMs, &pt.buildMs, &pt.peakRssMb, &pt.startRssMb) == 8)
          got = true;
      }
      const int rc = ::pclose(p);
      if (!got || rc != 0) {
        std::printf("%-13s %10d  failed (child exit %d)\n", b.c_str(), n, rc);
        bench::ScalePoint failed;
        failed.n = n, failed.backend = b,
        failed.skipped = "failed (child exit " + std::to_string(rc) + ")";
        points.push_back(failed);
        continue;
      }
      std::printf("%-13s %10d %10.2f %10.2f %10.2f %10.1f %11.1f %11.1f\n", b.c_str(), n, pt.medianMs, pt.minMs,
                  pt.maxMs, pt.buildMs, pt.peakRssMb, pt.peakRssMb - pt.startRssMb);
      std::fflush(stdout);
      ns.push_back(n);
      ts.push_back(pt.medianMs);
      ms.push_back(pt.peakRssMb - pt.startRssMb);
      bs.push_back(pt.buildMs);
      pt.backend = b;
      points.push_back(pt);
    }
    auto fit = [&ns](const std::vector<double>& y) {
      const plot::PowerFit f = plot::fitPowerLaw(ns, y);
      char r2[32] = "";
      if (std::isfinite(f.r2)) std::snprintf(r2, sizeof r2, " (R^2 %.3f)", f.r2);
      return powerOfN(f.exponent) + r2;
    };
    std::printf(
        "%-13s fitted growth (least squares on log-log): frame time ~ %s, build ~ %s, memory above "
        "start ~ %s\n",
        b.c_str(), fit(ts).c_str(), fit(bs).c_str(), fit(ms).c_str());
  }
  if (!o.report.empty()) {
    char about[256];
    std::snprintf(
        about, sizeof about,
        "random spheres + 1 plane, %d lights, seed %llu, %d runs after %d warm-up, one child "
        "process per point (peak RSS = its VmHWM)",
        o.lights, (unsigned long long)o.seed, runs, warmup);
    bench::writeScaleReport(points, about, o.report);
    std::printf("\nreport: %s/index.html\n", o.report.c_str());
  }
  return 0;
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

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the baseline");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
}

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
  for (const std::string& b : o.backends)
    if (std::find(backendNames().begin(), backendNames().end(), b) == backendNames().end())
      throw UsageError("--backends: unknown backend '" + b + "' (" + backendList() + ")");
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
    std::printf("SCALEPOINT %d %s %.6f %.6f %.6f %.6f %.3f %.3f\n", p.n, p.backend.c_str(), p.medianMs, p.minMs,
                p.maxMs, p.buildMs, p.peakRssMb, p.startRssMb);
    return 0;
  }
  if (!o.scale.empty()) return runScale(o, argv);

  const std::string presetsPath = util::findDataFile(o.presetsFile);
  const std::vector<Preset> presets = loadPresets(presetsPath);
  if (o.listPresets) {
    for (const Preset& p : presets) {
      std::string sets;
      for (const auto& [k, v] : p.sets) sets += " " + k + "=" + v;
      std::printf("%-18s %-8s%s%s\n", p.name.c_str(), p.lossy ? "lossy" : "lossless", sets.c_str(),
                  p.error.empty() ? "" : ("   [unavailable: " + p.error + "]").c_str());
    }
    return 0;
  }
  const util::Progress progressLine = util::stderrProgress("bench");
  const util::Progress* progress = quiet() ? nullptr : &progressLine;

  if (o.thesis) {
    bench::ThesisOptions t;
    t.tables = o.tables;
    t.backends = o.backends;
    t.commonSets = o.sets;
    t.runs = o.runs;
    t.warmup = o.warmup;
    const auto tables = bench::loadThesisTables(util::findDataFile(o.tablesFile));
    std::printf("thesis tables (%s): 2004 = Pentium III 863 MHz, seconds/frame; ours = ms/frame, median of %d "
                "runs after %d warm-up\n", o.tablesFile.c_str(), o.runs, o.warmup);
    bench::runThesisTables(tables, presets, t, stdout, progress);
    return 0;
  }

  return runPlan(o, presets, presetsPath);
}

namespace {

int runPlan(Opts& o, const std::vector<Preset>& presets, const std::string& presetsPath) {
  const util::Progress progressLine = util::stderrProgress("bench");
  const util::Progress* progress = quiet() ? nullptr : &progressLine;
  const double maxSlowdown = slowdownFraction(o.maxSlowdown);
  nlohmann::json baseline;
  if (!o.baseline.empty()) baseline = readJson(o.baseline);
  bench::BenchPlan plan;
  plan.runs = o.runs;
  plan.warmup = o.warmup;
  plan.flip = o.flip;
  plan.orbit = o.camera == "orbit";
  plan.backends = o.backends;
  const Preset* none = findPreset(presets, "none");
  if (!none) throw InputError(presetsPath + ": no preset 'none' (the lossless reference)");
  plan.presets.push_back(none);
  if (o.presetNames.empty() || (o.presetNames.size() == 1 && o.presetNames[0] == "all")) {
    for (const Preset& p : presets) {
      if (&p == none) continue;
      if (!p.error.empty()) {
        std::fprintf(stderr, "bench: skipping preset '%s': %s\n", p.name.c_str(), p.error.c_str());
        continue;
      }
      plan.presets.push_back(&p);
    }
  } else {
    for (const std::string& n : o.presetNames) {
      const Preset* p = findPreset(presets, n);
      if (!p) throw UsageError("unknown preset '" + n + "' (see --list-presets)");
      if (!p->error.empty()) throw InputError(p->error);
      if (p != none) plan.presets.push_back(p);
    }
  }
  if (o.scenes.empty())
    for (const char* s : {"scenes/scene1_config.xml", "scenes/scene2_config.xml", "scenes/scene3_config.xml"})
      o.scenes.push_back(util::findDataFile(s));
  for (const std::string& path : o.scenes) {
    Job job = loadJob(path);
    bench::BenchScene bs;
    bs.path = path;
    bs.label = std::filesystem::path(path).stem().string();
    bs.scene = std::move(job.scene);
    bs.config = job.config;
    for (const std::string& s : o.sets) applySet(bs.config, s);
    plan.scenes.push_back(std::move(bs));
  }
  std::vector<bench::Result> results = bench::runBench(plan, progress);
  bench::printTable(plan, results, stdout);
  if (!o.json.empty()) bench::writeJson(plan, results, o.json);
  if (!o.csv.empty()) bench::writeCsv(results, o.csv);
  if (!o.report.empty()) {
    bench::writeReport(plan, results, o.report);
    std::printf("\nreport: %s/index.html\n", o.report.c_str());
  }
  if (o.baseline.empty()) return kExitOk;
  const bench::GateResult gate =
      bench::compareRuns(baseline, bench::benchJson(plan, results), maxSlowdown, o.baseline);
  bench::printGate(gate, maxSlowdown, stdout);
  return gate.slower > 0 ? kExitSlower : kExitOk;
}

}  // namespace

}  // namespace tt
