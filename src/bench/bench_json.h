// The bench's JSON (nlohmann-json): every raw run with a context block like Google Benchmark's
// (CPU, cores, date, commit, build type and flags), and the performance gate that compares a
// run with an earlier one case by case (the model is Google Benchmark's tools/compare.py).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench.h"

namespace tt::bench {

// Where and how a run was made: date, host, CPU model, cores, version, commit, build type,
// compiler, flags, ISA.
nlohmann::json runContext();

// The whole run: {"context": ..., "runs", "warmup", ..., "results": [...]}.
nlohmann::json benchJson(const BenchPlan& plan, const std::vector<Result>& results);

// ---- the gate --------------------------------------------------------------------------------
// One case (scene, backend, preset) present in both runs.
struct CaseChange {
  std::string scene, backend, preset;
  double baseMedianMs = 0.0, newMedianMs = 0.0;
  double change = 0.0;  // median of new / median of base - 1 (+0.10: 10% slower)
  double pValue = 1.0;  // one-sided Mann-Whitney U: new runs slower than the base runs
  bool tested = false;  // enough runs for the U test (>= kMinRunsForTest each)
  bool slower = false;  // change > max slowdown and (p < kAlpha, or too few runs to test)
};
struct GateResult {
  std::vector<CaseChange> cases;
  std::vector<std::string> missing;  // cases of the new run the baseline does not have
  int slower = 0;
};
constexpr size_t kMinRunsForTest = 5;
constexpr double kAlpha = 0.05;

// One-sided p-value that the values of `b` tend to be larger than those of `a` (normal
// approximation with tie correction and continuity correction).
double mannWhitneyGreater(const std::vector<double>& a, const std::vector<double>& b);

// Compares two bench JSON documents case by case. Throws InputError (naming `where`) when the
// baseline is not a twintrace bench JSON.
GateResult compareRuns(const nlohmann::json& base, const nlohmann::json& now, double maxSlowdown,
                       const std::string& where);
void printGate(const GateResult& g, double maxSlowdown, std::FILE* out);

// The gate as JUnit XML (bench --baseline B --junit F): a testcase per case (classname
// bench.BACKEND, name "SCENE PRESET", time its new median), a slower one failing with the medians,
// the change and p; a case the baseline lacks is skipped. `context` (runContext()) names the host.
std::string gateJunit(const GateResult& g, double maxSlowdown, const nlohmann::json& context);

}  // namespace tt::bench
