#include "bench/bench_json.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include "build_info.h"
#include "core/error.h"
#include "metrics/statistics.h"
#include "util/interrupt.h"
#include "util/junit.h"

namespace tt::bench {

namespace {

using nlohmann::json;

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
      return line.substr(line.find(':') + 2);
  return "unknown";
}

std::string isoDate() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char b[40];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%S%z", &tm);
  return b;
}

std::string hostName() {
  char b[256] = {};
  return ::gethostname(b, sizeof b - 1) == 0 ? b : "unknown";
}

json number(double v) { return std::isfinite(v) ? json(v) : json(); }

json resultJson(const Result& r) {
  const double us = r.medianMs * 1e3;
  return {{"scene", r.scene},
          {"backend", r.backend},
          {"preset", r.preset},
          {"lossy", r.lossy},
          {"runs_ms", r.ms},
          {"median_ms", number(r.medianMs)},
          {"min_ms", number(r.minMs)},
          {"max_ms", number(r.maxMs)},
          {"rays", {{"primary", r.stats.primaryRays}, {"shadow", r.stats.shadowRays},
                    {"reflection", r.stats.reflectionRays}}},
          {"object_tests", r.stats.objectTests},
          {"bound_tests", r.stats.boundTests},
          {"mrays_per_s", {{"primary", number(double(r.stats.primaryRays) / us)},
                           {"shadow", number(double(r.stats.shadowRays) / us)},
                           {"reflection", number(double(r.stats.reflectionRays) / us)},
                           {"all", number(double(r.stats.primaryRays + r.stats.shadowRays +
                                                 r.stats.reflectionRays) / us)}}},
          {"speedup_vs_none", number(r.speedupVsNone)},
          {"speedup_vs_thesis", number(r.speedupVsThesis)},
          {"no_effect_seen", r.noEffect},
          {"error", {{"mae", number(r.error.meanAbs)}, {"rmse", number(r.error.rmse)},
                     {"psnr", number(r.error.psnr)}, {"max", number(r.error.maxError)},
                     {"pixels_over_1_255", r.error.pixelsOver}, {"flip", number(r.error.flip)}}},
          {"truth", {{"mae", number(r.truth.meanAbs)}, {"pixels_over_1_255", r.truth.pixelsOver},
                     {"flip", number(r.truth.flip)}}},
          {"not_applicable", r.notApplicable}};
}

std::string caseKey(const json& r) {
  return r.at("scene").get<std::string>() + " | " + r.at("backend").get<std::string>() + " | " +
         r.at("preset").get<std::string>();
}

std::vector<double> runsOf(const json& r) { return r.at("runs_ms").get<std::vector<double>>(); }

const json& resultsOf(const json& doc, const std::string& where) {
  if (!doc.is_object() || !doc.contains("results") || !doc["results"].is_array())
    throw InputError(where + ": not a twintrace bench JSON (no \"results\" array)");
  return doc["results"];
}

CaseChange compareCase(const json& base, const json& now, double maxSlowdown) {
  CaseChange c;
  c.scene = now.at("scene").get<std::string>();
  c.backend = now.at("backend").get<std::string>();
  c.preset = now.at("preset").get<std::string>();
  const std::vector<double> a = runsOf(base), b = runsOf(now);
  c.baseMedianMs = median(a);
  c.newMedianMs = median(b);
  c.change = c.newMedianMs / c.baseMedianMs - 1.0;
  c.baseRuns = a.size(), c.newRuns = b.size();
  c.tested = a.size() >= kMinRunsForTest && b.size() >= kMinRunsForTest;
  c.pValue = mannWhitneyGreater(a, b);
  c.slower = c.change > maxSlowdown && (!c.tested || c.pValue < kAlpha);
  return c;
}

}  // namespace

json runContext() {
  return {{"date", isoDate()},
          {"host_name", hostName()},
          {"cpu_model", cpuModel()},
          {"num_cpus", std::thread::hardware_concurrency()},
          {"version", TT_VERSION},
          {"git_commit", TT_GIT_COMMIT},
          {"build_type", TT_BUILD_TYPE},
          {"compiler", TT_COMPILER},
          {"flags", TT_CXX_FLAGS},
          {"isa", TT_ISA_KIND},
          {"march", TT_MARCH}};
}

// null for a whole run; "interrupted by SIGINT: the scenes measured to the end" for one a signal
// stopped (runBench keeps the scenes it finished).
json partialReason() {
  if (!util::interrupted()) return nullptr;
  return util::signalName(util::interruptSignal()) + " stopped the run: only the scenes measured to the end";
}

json benchJson(const BenchPlan& plan, const std::vector<Result>& results) {
  const Config c = plan.scenes.empty() ? Config() : plan.scenes.front().config;
  json rs = json::array();
  for (const Result& r : results) rs.push_back(resultJson(r));
  std::vector<std::string> all = plan.allScenes;
  if (all.empty())
    for (const BenchScene& s : plan.scenes) all.push_back(s.path);
  return {{"tool", "twintrace bench"},
          {"context", runContext()},
          {"shard", plan.shard.text()},
          {"all_scenes", all},
          {"runs", plan.runs},
          {"warmup", plan.warmup},
          {"camera", plan.orbit ? "orbit" : "static"},
          {"width", c.options().render.width},
          {"height", c.options().render.height},
          {"threads", c.options().render.threads},
          {"error_reference", "backend " + defaultBackend().name + ", preset none"},
          {"truth_reference", "backend " + referenceBackend().name + " (double precision)"},
          {"partial", partialReason()},  // null, or why the run stopped before its end
          {"results", rs}};
}

double mannWhitneyGreater(const std::vector<double>& a, const std::vector<double>& b) {
  const double n1 = double(a.size()), n2 = double(b.size());
  if (a.empty() || b.empty()) return 1.0;
  std::vector<std::pair<double, int>> all;
  for (double v : a) all.emplace_back(v, 0);
  for (double v : b) all.emplace_back(v, 1);
  std::sort(all.begin(), all.end());
  double rankSumB = 0.0, tieTerm = 0.0;
  for (size_t i = 0; i < all.size();) {
    size_t j = i;
    while (j < all.size() && all[j].first == all[i].first) ++j;
    const double rank = 0.5 * double(i + j + 1), t = double(j - i);  // mean of ranks i+1..j
    for (size_t k = i; k < j; ++k) rankSumB += all[k].second ? rank : 0.0;
    tieTerm += t * t * t - t;
    i = j;
  }
  const double u = rankSumB - n2 * (n2 + 1) / 2;  // pairs (a, b) with b > a
  const double n = n1 + n2;
  const double var = n1 * n2 / 12.0 * ((n + 1) - tieTerm / (n * (n - 1)));
  if (var <= 0.0) return 1.0;
  const double z = (u - n1 * n2 / 2 - 0.5) / std::sqrt(var);
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

GateResult compareRuns(const json& base, const json& now, double maxSlowdown, const std::string& where) {
  GateResult g;
  try {
    const json& baseResults = resultsOf(base, where);
    for (const json& r : resultsOf(now, "this run")) {
      const auto it = std::find_if(baseResults.begin(), baseResults.end(),
                                   [&](const json& b) { return caseKey(b) == caseKey(r); });
      if (it == baseResults.end()) {
        g.missing.push_back(caseKey(r));
        continue;
      }
      g.cases.push_back(compareCase(*it, r, maxSlowdown));
      g.slower += g.cases.back().slower;
    }
  } catch (const json::exception& e) {
    throw InputError(where + ": " + e.what());
  }
  return g;
}

std::string verdictOf(const CaseChange& c, double maxSlowdown) {
  std::string v = c.slower ? "SLOWER" : (c.change > maxSlowdown ? "noise (not significant)" : "ok");
  if (!c.tested)
    v += " (too few runs for the U test: " + std::to_string(c.baseRuns) + " and " + std::to_string(c.newRuns) +
         ", need " + std::to_string(kMinRunsForTest) + " each; median only)";
  return v;
}

namespace {

// One row of the gate's table: p is "-" for a case with too few runs for the U test.
void printCase(const CaseChange& c, double maxSlowdown, std::FILE* out) {
  char p[16] = "-";
  if (c.tested) std::snprintf(p, sizeof p, "%.4f", c.pValue);
  std::fprintf(out, "%-28s %-13s %-16s %10.3f %10.3f %+7.1f%% %7s  %s\n",
               std::filesystem::path(c.scene).filename().c_str(), c.backend.c_str(), c.preset.c_str(),
               c.baseMedianMs, c.newMedianMs, c.change * 100, p, verdictOf(c, maxSlowdown).c_str());
}

}  // namespace

void printGate(const GateResult& g, double maxSlowdown, std::FILE* out) {
  std::fprintf(out, "\nbaseline comparison (median change; one-sided Mann-Whitney U p, alpha %.2f; gate +%.1f%%):\n",
               kAlpha, maxSlowdown * 100);
  std::fprintf(out, "%-28s %-13s %-16s %10s %10s %8s %7s  %s\n", "scene", "backend", "preset", "base ms", "new ms",
               "change", "p", "verdict");
  size_t untested = 0;
  for (const CaseChange& c : g.cases) {
    printCase(c, maxSlowdown, out);
    untested += !c.tested;
  }
  for (const std::string& m : g.missing) std::fprintf(out, "%s: not in the baseline\n", m.c_str());
  if (untested)
    std::fprintf(out, "note: %zu of %zu cases have too few runs for the U test (fewer than %zu on a side): judged "
                 "on the median change alone; --runs %zu or more on both sides tests them\n",
                 untested, g.cases.size(), kMinRunsForTest, kMinRunsForTest);
  std::fprintf(out, "gate: %d of %zu cases slower than +%.1f%%: %s\n", g.slower, g.cases.size(), maxSlowdown * 100,
               g.slower ? "FAIL" : "PASS");
}

namespace {

std::string gateNumbers(const CaseChange& c, double maxSlowdown) {
  char b[256];
  std::snprintf(b, sizeof b, "median %.4g ms -> %.4g ms (%+.1f%%, gate +%.1f%%), p %.4f%s",
                c.baseMedianMs, c.newMedianMs, c.change * 100, maxSlowdown * 100, c.pValue,
                c.tested ? "" : " (too few runs for the U test)");
  return b;
}

util::JUnitCase gateCase(const CaseChange& c, double maxSlowdown) {
  util::JUnitCase jc;
  jc.name = std::filesystem::path(c.scene).filename().string() + " " + c.preset;
  jc.classname = "bench." + c.backend;
  jc.seconds = c.newMedianMs / 1000.0;
  if (!c.slower) return jc;
  jc.kind = util::JUnitCase::Kind::Failure;
  jc.message = "slower: " + gateNumbers(c, maxSlowdown);
  jc.text = "scene: " + c.scene + "\nbackend: " + c.backend + "\npreset: " + c.preset + "\n" +
            jc.message + "\n";
  return jc;
}

}  // namespace

std::string gateJunit(const GateResult& g, double maxSlowdown, const json& context) {
  util::JUnitSuite suite{
      "bench gate", context.is_object() ? context.value("host_name", "") : "", {}};
  for (const CaseChange& c : g.cases) suite.cases.push_back(gateCase(c, maxSlowdown));
  for (const std::string& m : g.missing) {
    util::JUnitCase jc;
    jc.name = m;
    jc.classname = "bench";
    jc.kind = util::JUnitCase::Kind::Skipped;
    jc.message = "not in the baseline";
    suite.cases.push_back(jc);
  }
  return util::junitXml("twintrace bench --baseline", {suite});
}

}  // namespace tt::bench
