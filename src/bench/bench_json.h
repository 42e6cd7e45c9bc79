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
  size_t baseRuns = 0, newRuns = 0;
  bool tested = false;  // enough runs for the U test (>= kMinRunsForTest each)
  bool slower = false;  // change > max slowdown and (p < kAlpha, or too few runs to test)
};
struct GateResult {
  std::vector<CaseChange> cases;
  std::vector<std::string> missing;  // cases of the new run the baseline does not have
  int slower = 0;
};
// The small-sample rule: with fewer than kMinRunsForTest runs on either side the U test is not
// used (at 2 and 2 runs it cannot reach p < kAlpha at all; at 3 or 4 a side one or two runs out
// of order hide a slowdown, at 5 a side four do not), and a case is judged on its median change
// alone: slower when the change passes the gate. The verdict says so ("too few runs for the U
// test"). tests/test_bench.cpp (BenchGateSmallSamples) holds the rule at 1-4 runs either side.
constexpr size_t kMinRunsForTest = 5;
constexpr double kAlpha = 0.05;

// One-sided p-value that the values of `b` tend to be larger than those of `a` (normal
// approximation with tie correction and continuity correction).
double mannWhitneyGreater(const std::vector<double>& a, const std::vector<double>& b);

// Compares two bench JSON documents case by case. Throws InputError (naming `where`) when the
// baseline is not a twintrace bench JSON.
GateResult compareRuns(const nlohmann::json& base, const nlohmann::json& now, double maxSlowdown,
                       const std::string& where);
// The table of cases (p is "-" for a case with too few runs to test), each case's verdict, a
// note naming the rule when any case had too few runs, and the gate's PASS or FAIL.
void printGate(const GateResult& g, double maxSlowdown, std::FILE* out);
// One case's verdict: "SLOWER", "noise (not significant)" or "ok", followed for a case with too
// few runs by "(too few runs for the U test: B and N, need 5 each; median only)".
std::string verdictOf(const CaseChange& c, double maxSlowdown);

// The gate as JUnit XML (bench --baseline B --junit F): a testcase per case (classname
// bench.BACKEND, name "SCENE PRESET", time its new median), a slower one failing with the medians,
// the change and p; a case the baseline lacks is skipped. `context` (runContext()) names the host.
std::string gateJunit(const GateResult& g, double maxSlowdown, const nlohmann::json& context);

}  // namespace tt::bench
