// The backend conformance suite as a library: `twintrace check-backend` and tests/test_check.cpp
// hold a backend (a built-in or a plugin) to the reference backend on the cases of check/cases.h.
// Closest and any hit on random, clustered, grazing, inside and far rays; batches equal to single
// rays; per-frame primary tiles (kCapFrameData) equal to single rays; 8 threads at once equal to
// one; for every structure the entry declares, on a random and a clustered scene.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "backends/table.h"

namespace tt::check {

using Sets = std::vector<std::pair<std::string, std::string>>;

// The per-frame options (thesis §3.1, §5.3, §6.1) that change how a primary tile is answered.
const std::vector<std::pair<std::string, Sets>>& perFrameOptions();

// One case: how many answers were compared and how many differed (beyond the tolerance).
struct CaseResult {
  std::string name;   // "closest random"
  std::string where;  // "random1000, thesis (bvh)"
  int answers = 0;
  int differ = 0;
  std::string first;    // the first differing ray and both answers ("" when none differ)
  std::string skipped;  // why the case did not run ("" when it ran)
  bool pass() const { return differ == 0; }
};

struct CheckOptions {
  int threads = 8;                                // the threads case runs this many at once
  std::function<void(const CaseResult&)> onCase;  // called as each case finishes
};

// Runs every case on `entry`. Throws InputError when the backend cannot be built.
std::vector<CaseResult> checkBackend(const BackendEntry& entry, const CheckOptions& options = {});

// "PASS closest random      [random1000, thesis (bvh)]   3000 answers", then on a failure the
// count and the first differing ray on a second line; "SKIP ... (why)" for a case not run.
std::string formatCase(const CaseResult& c);

}  // namespace tt::check
