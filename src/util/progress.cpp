#include "util/progress.h"

#include <unistd.h>

#include <cstdio>
#include <memory>

namespace tt::util {

namespace {
bool gQuiet = false;
}  // namespace

void setQuiet(bool quiet) {
  gQuiet = quiet;
}
bool quiet() {
  return gQuiet;
}

void progressNote(const std::string& line) {
  if (!gQuiet) std::fprintf(stderr, "%s\n", line.c_str());
}

Progress stderrProgress(const std::string& prefix, const std::string& unit) {
  if (gQuiet) return Progress{};
  const bool tty = ::isatty(2);
  auto last = std::make_shared<double>(-1e9);
  Progress p;
  p.reportLeft = [tty, last, prefix, unit](const std::string& what, int done, int total,
                                           double elapsed, double left) {
    const bool end = done == total;
    if (!end && elapsed - *last < (tty ? 0.1 : 5.0)) return;
    *last = elapsed;
    std::fprintf(stderr, "%s[%s] %-40.40s %s %d/%d, %.0f s elapsed, ~%.0f s left%s",
                 tty ? "\r" : "", prefix.c_str(), what.c_str(), unit.c_str(), done, total, elapsed,
                 left, tty ? (end ? "\n" : "\033[K") : "\n");
    std::fflush(stderr);
  };
  p.report = [left = p.reportLeft](const std::string& what, int done, int total, double elapsed) {
    left(what, done, total, elapsed, done > 0 ? elapsed / done * (total - done) : 0.0);
  };
  return p;
}

}  // namespace tt::util
