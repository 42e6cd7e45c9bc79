// A progress line for long runs (bench, regress, stress, render --repeat): what ran, how far, how
// long it took and about how long is left.
#pragma once

#include <functional>
#include <string>

namespace tt::util {

struct Progress {
  // Called after every step: what ran, steps done, steps total, seconds elapsed.
  std::function<void(const std::string& what, int done, int total, double elapsed)> report;
  // The same with the seconds left estimated by the caller (bench --budget: from each step's cost)
  // rather than from the count of steps.
  std::function<void(const std::string& what, int done, int total, double elapsed, double left)>
      reportLeft;
};

// A progress line on stderr: "\r" updates on a terminal, a line every few seconds otherwise.
// Under setQuiet(true) (every verb's -q) it reports nothing.
Progress stderrProgress(const std::string& prefix, const std::string& unit = "frame");

// -q: no progress lines or notes from any verb.
void setQuiet(bool quiet);
bool quiet();
// One line of progress on stderr ("[bench --scale] ...") unless quiet.
void progressNote(const std::string& line);

}  // namespace tt::util
