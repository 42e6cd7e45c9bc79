// twintrace bench: hand-written versus Embree, frame time against error, the thesis's tables and
// scaling. Argument parsing only; the work lives in src/render/bench*.{h,cpp}.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "core/error.h"
#include "compare/bench.h"
#include "compare/budget.h"
#include "compare/bench_thesis.h"
#include "util/strings.h"

namespace tt {

namespace {

void printBenchHelp() {
  std::printf(
      "usage: twintrace bench [SCENES...] [options]\n"
      "       twintrace bench --thesis [--tables 3.4.1,C.1] [options]\n"
      "       twintrace bench --scale 100,1000,10000 [--lights L] [--seed S] [options]\n\n"
      "For every scene x backend x preset: warm-up frames, then N timed frames interleaved\n"
      "(A B A B ...); median/min/max frame time, Mrays/s, speed-up 1 - t/t_base paired run by run,\n"
      "and the error against the scene's lossless reference (preset none, backend thesis):\n"
      "mean abs, RMSE, PSNR, max, pixels over 1/255, mean FLIP. Default scenes: thesis scenes 1-3.\n\n"
      "options:\n"
      "  --backends A,B     backends (default: all: thesis,embree,...)\n"
      "  --presets A,B|all  presets from the presets file (default: all whose switches exist)\n"
      "  --presets-file F   default tools/presets.txt\n"
      "  --list-presets     print the presets and exit\n"
      "  --runs N           timed frames per variant (default 15, as the thesis)\n"
      "  --warmup K         warm-up frames per variant (default 2)\n"
      "  --camera C         static (default) | orbit: the timed frames turn once about the target\n"
      "  --json F, --csv F  every raw run; --report DIR: index.html with the time/error plot\n"
      "                     (not with --thesis or --scale)\n"
      "  --no-flip          skip the FLIP metric (faster)\n"
      "  --thesis           rerun the thesis's tables (tools/thesis_tables.txt), 2004 figures beside\n"
      "  --tables IDS       with --thesis: only these tables\n"
      "  --scale N1,N2,...  random scenes of N spheres (one child process per point: peak RSS)\n"
      "  --lights L, --seed S, --scale-budget SEC (skip points predicted slower, default 60)\n"
      "%s%s",
      bench::budgetHelp(), commonFlagsHelp());
}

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

uint64_t seedValue(Args& args, const std::string& flag) {
  const std::string v = args.value(flag);
  const auto seed = util::parseUnsigned(v);
  if (!seed) throw UsageError(flag + " needs an unsigned 64-bit integer, got '" + v + "'");
  return *seed;
}

struct Opts {
  std::vector<std::string> scenes, backends, presetNames, sets, tables;
  std::string presetsFile = "tools/presets.txt", tablesFile = "tools/thesis_tables.txt";
  std::string json, csv, report;
  int runs = 15, warmup = 2, lights = 3, scalePoint = -1;
  bool runsGiven = false, warmupGiven = false;
  uint64_t seed = 1;
  bool thesis = false, flip = true, listPresets = false, orbit = false;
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
  for (const std::string& b : o.backends) {
    std::vector<double> ns, ts, ms;
    for (int n : o.scale) {
      if (ns.size() >= 1) {
        const double k = ns.size() >= 2 ? std::max(1.0, bench::growthExponent(ns, ts)) : 1.0;
        const double predicted = ts.back() * std::pow(n / ns.back(), k) * (runs + warmup) / 1e3;
        if (predicted > o.budget) {
          std::printf("%-13s %10d  skipped: predicted %.0f s > --scale-budget %.0f s\n", b.c_str(), n,
                      predicted, o.budget);
          std::fflush(stdout);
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
        continue;
      }
      std::printf("%-13s %10d %10.2f %10.2f %10.2f %10.1f %11.1f %11.1f\n", b.c_str(), n, pt.medianMs, pt.minMs,
                  pt.maxMs, pt.buildMs, pt.peakRssMb, pt.peakRssMb - pt.startRssMb);
      std::fflush(stdout);
      ns.push_back(n);
      ts.push_back(pt.medianMs);
      ms.push_back(pt.peakRssMb - pt.startRssMb);
    }
    std::printf("%-13s fitted growth: frame time ~ %s, memory above start ~ %s (least squares on log-log)\n",
                b.c_str(), powerOfN(bench::growthExponent(ns, ts)).c_str(),
                powerOfN(bench::growthExponent(ns, ms)).c_str());
  }
  return 0;
}

}  // namespace

static bool cameraIsOrbit(const std::string& c) {
  if (c != "static" && c != "orbit") throw UsageError("--camera takes static | orbit, got '" + c + "'");
  return c == "orbit";
}

int runBench(int argc, char** argv) {
  Args args(argc, argv, 1);
  Opts o;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--help" || a == "-h") return printBenchHelp(), 0;
    if (a == "--backends") o.backends = splitComma(args.value(a));
    else if (a == "--presets") o.presetNames = splitComma(args.value(a));
    else if (a == "--presets-file") o.presetsFile = args.value(a);
    else if (a == "--list-presets") o.listPresets = true;
    else if (a == "--runs") o.runs = args.intValue(a), o.runsGiven = true;
    else if (a == "--warmup") o.warmup = args.intValue(a), o.warmupGiven = true;
    else if (a == "--json") o.json = args.value(a);
    else if (a == "--csv") o.csv = args.value(a);
    else if (a == "--report") o.report = args.value(a);
    else if (a == "--no-flip") o.flip = false;
    else if (a == "--camera") o.orbit = cameraIsOrbit(args.value(a));
    else if (a == "--thesis") o.thesis = true;
    else if (a == "--tables") o.tables = splitComma(args.value(a));
    else if (a == "--tables-file") o.tablesFile = args.value(a);
    else if (a == "--lights") o.lights = args.intValue(a);
    else if (a == "--seed") o.seed = seedValue(args, a);
    else if (a == "--scale-budget") o.budget = args.numberValue(a);
    else if (a == "--scale-point") o.scalePoint = args.intValue(a);
    else if (a == "--budget") o.frameBudget.budgets = args.value(a);
    else if (a == "--resolutions") o.frameBudget.resolutions = args.value(a);
    else if (a == "--spheres") o.frameBudget.spheres = args.value(a);
    else if (a == "--max-minutes") o.frameBudget.maxMinutes = args.value(a);
    else if (a == "--scale") {
      for (const std::string& s : splitComma(args.value(a))) {
        char* end = nullptr;
        const long n = std::strtol(s.c_str(), &end, 10);
        if (*end || n < 0 || n > 100000000) throw UsageError("--scale needs sphere counts, got '" + s + "'");
        o.scale.push_back(int(n));
      }
    } else if (a == "--backend") {
      o.backends = {args.value(a)};
    } else if (takeCommonFlag(a, args, o.sets)) {
      continue;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else {
      o.scenes.push_back(a);
    }
  }
  if (o.runs < 1 || o.runs > 10000) throw UsageError("--runs must be in [1, 10000]");
  if (o.warmup < 0 || o.warmup > 1000) throw UsageError("--warmup must be in [0, 1000]");
  if (o.lights < 0 || o.lights > 64) throw UsageError("--lights must be in [0, 64]");
  if (o.thesis || !o.scale.empty()) {  // only the plain bench writes files
    const char* mode = o.thesis ? "--thesis" : "--scale";
    for (const auto& [flag, value] : {std::pair{"--json", &o.json}, {"--csv", &o.csv}, {"--report", &o.report}})
      if (!value->empty()) throw UsageError(std::string(flag) + " is not supported with " + mode);
  }
  {  // every --set must be a known switch before anything runs
    Config probe;
    for (const std::string& s : o.sets) applySet(probe, s);
  }
  const bench::BudgetRequest& fb = o.frameBudget;
  if (fb.budgets.empty() && !(fb.resolutions + fb.spheres + fb.maxMinutes).empty())
    throw UsageError("--resolutions, --spheres and --max-minutes need --budget");
  if (!o.frameBudget.budgets.empty()) {
    bench::BudgetRequest& q = o.frameBudget;
    q.scenes = o.scenes, q.backends = o.backends, q.sets = o.sets, q.presetsFile = o.presetsFile;
    q.json = o.json, q.report = o.report, q.flip = o.flip;
    q.runs = o.runsGiven ? o.runs : -1, q.warmup = o.warmupGiven ? o.warmup : -1;
    q.command = "twintrace";
    for (int i = 0; i < argc; ++i) q.command += " " + std::string(argv[i]);
    return bench::runBudgetCommand(q);
  }
  if (o.backends.empty()) o.backends = o.thesis ? std::vector<std::string>{"thesis"} : floatBackendNames();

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

  const std::string presetsPath = bench::findDataFile(o.presetsFile);
  const std::vector<bench::Preset> presets = bench::loadPresets(presetsPath);
  if (o.listPresets) {
    for (const bench::Preset& p : presets) {
      std::string sets;
      for (const auto& [k, v] : p.sets) sets += " " + k + "=" + v;
      std::printf("%-18s %-8s%s%s\n", p.name.c_str(), p.lossy ? "lossy" : "lossless", sets.c_str(),
                  p.error.empty() ? "" : ("   [unavailable: " + p.error + "]").c_str());
    }
    return 0;
  }
  const auto progress = bench::stderrProgress("bench");

  if (o.thesis) {
    bench::ThesisOptions t;
    t.tables = o.tables;
    t.backends = o.backends;
    t.commonSets = o.sets;
    t.runs = o.runs;
    t.warmup = o.warmup;
    const auto tables = bench::loadThesisTables(bench::findDataFile(o.tablesFile));
    std::printf("thesis tables (%s): 2004 = Pentium III 863 MHz, seconds/frame; ours = ms/frame, median of %d "
                "runs after %d warm-up\n", o.tablesFile.c_str(), o.runs, o.warmup);
    bench::runThesisTables(tables, presets, t, stdout, &progress);
    return 0;
  }

  bench::BenchPlan plan;
  plan.runs = o.runs;
  plan.warmup = o.warmup;
  plan.flip = o.flip;
  plan.orbit = o.orbit;
  plan.backends = o.backends;
  const bench::Preset* none = bench::findPreset(presets, "none");
  if (!none) throw InputError(presetsPath + ": no preset 'none' (the lossless reference)");
  plan.presets.push_back(none);
  if (o.presetNames.empty() || (o.presetNames.size() == 1 && o.presetNames[0] == "all")) {
    for (const bench::Preset& p : presets) {
      if (&p == none) continue;
      if (!p.error.empty()) {
        std::fprintf(stderr, "bench: skipping preset '%s': %s\n", p.name.c_str(), p.error.c_str());
        continue;
      }
      plan.presets.push_back(&p);
    }
  } else {
    for (const std::string& n : o.presetNames) {
      const bench::Preset* p = bench::findPreset(presets, n);
      if (!p) throw UsageError("unknown preset '" + n + "' (see --list-presets)");
      if (!p->error.empty()) throw InputError(p->error);
      if (p != none) plan.presets.push_back(p);
    }
  }
  if (o.scenes.empty())
    for (const char* s : {"scenes/scene1_config.xml", "scenes/scene2_config.xml", "scenes/scene3_config.xml"})
      o.scenes.push_back(bench::findDataFile(s));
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
  std::vector<bench::Result> results = bench::runBench(plan, &progress);
  bench::printTable(plan, results, stdout);
  if (!o.json.empty()) bench::writeJson(plan, results, o.json);
  if (!o.csv.empty()) bench::writeCsv(results, o.csv);
  if (!o.report.empty()) {
    bench::writeReport(plan, results, o.report);
    std::printf("\nreport: %s/index.html\n", o.report.c_str());
  }
  return 0;
}

}  // namespace tt
