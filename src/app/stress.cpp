// twintrace stress: the numerical stress study (float ray/sphere formulas vs a long-double
// reference, and shadow acne per origin-offset method) as two tables.
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "app/verbs.h"
#include "studies/stress.h"
#include "scene/config.h"
#include "util/files.h"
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

nlohmann::json formulaJson(const FormulaResult& f) {
  return {{"formula", f.formula},          {"rays", f.rays},
          {"false_hits", f.falseHits},     {"false_misses", f.falseMisses},
          {"wrong_object", f.wrongObject}, {"ambiguous", f.ambiguous},
          {"hits", f.hits},                {"t_rel_error_median", f.tErrMedian},
          {"t_rel_error_p99", f.tErrP99},  {"t_rel_error_max", f.tErrMax}};
}

nlohmann::json offsetJson(const OffsetResult& o) {
  return {{"method", o.method}, {"rays", o.rays}, {"self_hits", o.selfHits}, {"lost", o.lost},
          {"median_offset", o.medianOffset}};
}

nlohmann::json stressJson(const StressReport& report) {
  nlohmann::json regimes = nlohmann::json::array();
  for (const RegimeResult& r : report.regimes) {
    nlohmann::json j = {{"name", r.name}, {"description", r.description}};
    j["formulas"] = nlohmann::json::array();
    for (const FormulaResult& f : r.formulas) j["formulas"].push_back(formulaJson(f));
    j["offsets"] = nlohmann::json::array();
    for (const OffsetResult& o : r.offsets) j["offsets"].push_back(offsetJson(o));
    regimes.push_back(j);
  }
  return {{"regimes", regimes},
          {"primary_rays", report.primaryRays},
          {"secondary_rays", report.secondaryRays},
          {"seconds", report.seconds},
          {"embree_note", report.embreeNote}};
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
  const StressReport report = runStressStudy(opt);
  std::fputs(formatStressReport(report).c_str(), stdout);
  if (scenes) {  // issue 12: the stress scenes against the reference and the thesis image
    std::vector<std::string> paths;
    for (const char* s : {"stress_far", "stress_floor", "stress_inside", "stress_grazing", "stress_touching"})
      paths.push_back(util::findDataFile(std::string("scenes/") + s + ".xml"));
    std::fputs(formatSceneErrors(stressSceneErrors(paths, 160, 120)).c_str(), stdout);
  }
  const Config defaults;
  const std::string wf = winningFormula(report), wo = winningOffset(report);
  const std::string df = sphereMethodName(defaults.options().render.sphereMethod),
                    dofs = offsetMethodName(defaults.options().render.offset);
  const bool same = wf == df && (wo == dofs || (wo == "pbrt" && dofs == "pbrt"));
  std::printf("defaults: intersect.method=%s, offset.method=%s -> %s\n", df.c_str(), dofs.c_str(),
              same ? "the defaults win" : "the defaults do NOT win");
  if (!json.empty()) {
    nlohmann::json j = stressJson(report);
    j["winners"] = {{"formula", wf}, {"offset", wo}};
    j["defaults"] = {{"intersect.method", df}, {"offset.method", dofs}, {"win", same}};
    util::writeTextAtomically(json, j.dump(2) + "\n");
  }
  return same ? kExitOk : kExitCheckFailed;
}

}  // namespace tt
