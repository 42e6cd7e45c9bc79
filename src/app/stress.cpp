// twintrace stress: the numerical stress study (float ray/sphere formulas vs a long-double
// reference, and shadow acne per origin-offset method) as two tables.
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/verbs.h"
#include "studies/stress.h"
#include "util/progress.h"

namespace tt {

namespace {

std::vector<std::string> regimeNames() {
  std::vector<std::string> names;
  for (const auto& [name, what] : stressRegimes()) names.push_back(name);
  return names;
}

std::string regimeHelp() {
  std::string h = "only this regime (repeatable):";
  for (const auto& [name, what] : stressRegimes()) h += "\n  " + name + ": " + what;
  return h;
}

void addStressOptions(CLI::App& app, StressOptions& opt, std::string& json, bool& scenes) {
  app.add_option("--rays", opt.raysPerRegime, "primary rays per regime (default 300000; 15 regimes)")
      ->check(CLI::Range(1, 100000000));
  app.add_option("--seed", opt.seed, "random seed (default 1)");
  app.add_option("--regime", opt.regimes, regimeHelp())->allow_extra_args(false)->check(CLI::IsMember(regimeNames()));
  app.add_flag("--embree,!--no-embree", opt.embree, "include Embree's formula (default on)");
  app.add_flag("!--no-scenes", scenes, "skip the stress scenes' pixels wrong vs the reference (160x120)");
  app.add_option("--threads", opt.threads, "worker threads, 0 = all cores")->check(CLI::Range(0, 65536));
  app.add_option("--json", json, "write the tables and the winners as JSON to F");
  app.add_flag("-q,--quiet", [](int64_t) { setQuiet(true); }, "no progress lines on stderr");
}

}  // namespace

int runStress(int argc, char** argv) {
  CLI::App app("Intersects generated rays with spheres across scales in float with each ray/sphere\n"
               "formula (naive: the thesis's; robust: Ray Tracing Gems ch. 7; embree: Embree's own\n"
               "sphere) against a long-double reference, and measures shadow acne for every origin\n"
               "offset (none, epsilon, ulp: Ray Tracing Gems ch. 6, pbrt: error bound). Prints the\n"
               "tables and the winners.",
               "twintrace stress");
  describeExits(app, "0 the config defaults win, 1 they do not");
  StressOptions opt;
  opt.raysPerRegime = 300000;
  std::string json;
  bool scenes = true;
  addStressOptions(app, opt, json, scenes);
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  if (!quiet()) opt.progress = util::stderrProgress("stress", "regime").report;
  for (const std::string& r : opt.regimes) {
    bool known = false;
    for (const auto& [name, what] : stressRegimes()) known |= name == r;
    if (!known) throw UsageError("unknown regime '" + r + "'");
  }
  const bool same = runStressCommand(opt, scenes, json, stdout);
  return same ? kExitOk : kExitCheckFailed;
}

}  // namespace tt
