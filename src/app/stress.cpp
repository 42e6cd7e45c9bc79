// twintrace stress: the numerical stress study (float ray/sphere formulas vs a long-double
// reference, and shadow acne per origin-offset method) as two tables.
#include <cstdio>
#include <sstream>
#include <string>

#include "app/cli.h"
#include "app/verbs.h"
#include "compare/bench.h"
#include "compare/stress.h"
#include "scene/config.h"

namespace tt {

static void printStressHelp() {
  std::printf(
      "usage: twintrace stress [options]\n\n"
      "Intersects generated rays with spheres across scales in float with each ray/sphere\n"
      "formula (naive: the thesis's; robust: Ray Tracing Gems ch. 7; embree: Embree's own\n"
      "sphere) against a long-double reference, and measures shadow acne for every origin\n"
      "offset (none, epsilon, ulp: Ray Tracing Gems ch. 6, pbrt: error bound). Prints the\n"
      "tables and the winners; exits 1 when the winners are not the config defaults.\n\n"
      "options:\n"
      "  --rays N           primary rays per regime (default 300000; 15 regimes)\n"
      "  --seed S           random seed (default 1)\n"
      "  --regime NAME      only this regime (repeatable); names:\n");
  for (const auto& [name, what] : stressRegimes()) std::printf("                       %-12s %s\n", name.c_str(), what.c_str());
  std::printf(
      "  --no-embree        leave Embree's formula out\n"
      "  --no-scenes        skip the stress scenes' pixels wrong vs the reference (160x120)\n"
      "  --threads N        worker threads, 0 = all cores\n");
}

int runStress(int argc, char** argv) {
  Args args(argc, argv, 1);
  StressOptions opt;
  opt.raysPerRegime = 300000;
  bool scenes = true;
  while (!args.done()) {
    const std::string a = args.next();
    if (a == "--help" || a == "-h") return printStressHelp(), 0;
    if (a == "--rays") {
      const int n = args.intValue(a);
      if (n < 1 || n > 100000000) throw UsageError("--rays must be in [1, 100000000]");
      opt.raysPerRegime = uint64_t(n);
    } else if (a == "--seed") {
      opt.seed = uint64_t(args.intValue(a));
    } else if (a == "--regime") {
      opt.regimes.push_back(args.value(a));
    } else if (a == "--no-scenes") {
      scenes = false;
    } else if (a == "--no-embree") {
      opt.embree = false;
    } else if (a == "--threads") {
      opt.threads = args.intValue(a);
      if (opt.threads < 0 || opt.threads > 65536) throw UsageError("--threads must be in [0, 65536]");
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
  for (const std::string& r : opt.regimes) {
    bool known = false;
    for (const auto& [name, what] : stressRegimes()) known |= name == r;
    if (!known) throw UsageError("unknown regime '" + r + "'");
  }
  const StressReport report = runStressStudy(opt);
  std::fputs(formatStressReport(report).c_str(), stdout);
  if (scenes) {  // issue 12: the stress scenes against the reference and the thesis image
    std::vector<std::string> paths;
    for (const char* s : {"stress_far", "stress_floor", "stress_inside", "stress_grazing", "stress_touching"})
      paths.push_back(bench::findDataFile(std::string("scenes/") + s + ".xml"));
    std::fputs(formatSceneErrors(stressSceneErrors(paths, 160, 120)).c_str(), stdout);
  }
  const Config defaults;
  const std::string wf = winningFormula(report), wo = winningOffset(report);
  const std::string df = defaults.str("intersect.method"), dofs = defaults.str("offset.method");
  const bool same = wf == df && (wo == dofs || (wo == "pbrt" && dofs == "pbrt"));
  std::printf("defaults: intersect.method=%s, offset.method=%s -> %s\n", df.c_str(), dofs.c_str(),
              same ? "the defaults win" : "the defaults do NOT win");
  return same ? 0 : 1;
}

}  // namespace tt
