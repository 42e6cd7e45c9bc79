// A progress line for long runs (bench, regress, stress, render --repeat): what ran, how far, how
// long it took and about how long is left.
#pragma once

#include <functional>
#include <string>

namespace tt::util {

struct Progress {
  // Called after every step: what ran, steps done, steps total, seconds elapsed.
  std::function<void(const std::string& what, int done, int total, double elapsed)> report;
};

// A progress line on stderr: "\r" updates on a terminal, a line every few seconds otherwise.
Progress stderrProgress(const std::string& prefix, const std::string& unit = "frame");

}  // namespace tt::util
