#include "bench/scale.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/harness.h"
#include "bench/plot.h"
#include "core/error.h"
#include "metrics/statistics.h"
#include "scene/random_scene.h"
#include "util/process.h"
#include "util/progress.h"

namespace tt::bench {

double growthExponent(const std::vector<double>& x, const std::vector<double>& y) {
  return plot::fitPowerLaw(x, y).exponent;
}

double vmKb(const char* field) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) return std::strtod(line.c_str() + key.size(), nullptr);
  return 0.0;
}

ScalePoint measureScalePoint(int n, int lights, uint64_t seed, const std::string& backend,
                             const Config& config, int runs, int warmup) {
  ScalePoint p;
  p.n = n;
  p.backend = backend;
  p.startRssMb = vmKb("VmRSS") / 1024.0;
  requireMemoryFor(findBackend(backend), uint64_t(n));  // the estimate includes the scene
  const Scene scene = makeRandomScene(n, lights, seed);
  std::vector<Cell> cells(1);
  cells[0].label = std::to_string(n) + " spheres " + backend;
  cells[0].scene = &scene;
  cells[0].config = config;
  cells[0].config.setBackend(backend, "--backends");
  runInterleaved(cells, runs, warmup, nullptr);
  if (!cells[0].setupError.empty()) throw InputError(cells[0].setupError);
  p.medianMs = median(cells[0].ms);
  p.minMs = *std::min_element(cells[0].ms.begin(), cells[0].ms.end());
  p.maxMs = *std::max_element(cells[0].ms.begin(), cells[0].ms.end());
  p.buildMs = cells[0].buildMs;
  p.peakRssMb = vmKb("VmHWM") / 1024.0;
  return p;
}

std::string scalePointLine(const ScalePoint& p) {
  char line[512];
  std::snprintf(line, sizeof line, "SCALEPOINT %d %s %.6f %.6f %.6f %.6f %.3f %.3f", p.n,
                p.backend.c_str(), p.medianMs, p.minMs, p.maxMs, p.buildMs, p.peakRssMb,
                p.startRssMb);
  return line;
}

std::optional<ScalePoint> parseScalePointLine(const std::string& line) {
  std::istringstream in(line);
  std::string tag;
  ScalePoint p;
  in >> tag >> p.n >> p.backend >> p.medianMs >> p.minMs >> p.maxMs >> p.buildMs >> p.peakRssMb >>
      p.startRssMb;
  if (!in || tag != "SCALEPOINT") return std::nullopt;
  return p;
}

namespace {

// "N^1.23", or "n/a" when the exponent could not be fitted (fewer than two measured points).
std::string powerOfN(double k) {
  if (!std::isfinite(k)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "N^%.2f", k);
  return b;
}

std::string fitText(const std::vector<double>& x, const std::vector<double>& y) {
  const plot::PowerFit f = plot::fitPowerLaw(x, y);
  char r2[32] = "";
  if (std::isfinite(f.r2)) std::snprintf(r2, sizeof r2, " (R^2 %.3f)", f.r2);
  return powerOfN(f.exponent) + r2;
}

// This executable's `bench --scale-point N` for one point: the child measures, we read its line.
std::vector<std::string> childArgv(const ScaleRequest& q, int n, const std::string& backend) {
  std::vector<std::string> argv = {std::filesystem::read_symlink("/proc/self/exe").string(),
                                   "bench", "--scale-point", std::to_string(n),
                                   "--backends", backend,
                                   "--lights", std::to_string(q.lights),
                                   "--seed", std::to_string(q.seed),
                                   "--runs", std::to_string(q.runs),
                                   "--warmup", std::to_string(q.warmup)};
  for (const std::string& s : q.sets) argv.insert(argv.end(), {"--set", s});
  return argv;
}

ScalePoint measureInChild(const ScaleRequest& q, int n, const std::string& backend) {
  util::progressNote("[bench --scale] " + backend + ": " + std::to_string(n) + " spheres ...");
  const util::ChildOutput child = util::runChild(childArgv(q, n, backend));
  std::optional<ScalePoint> got;
  std::istringstream lines(child.out);
  for (std::string line; std::getline(lines, line);)
    if (auto p = parseScalePointLine(line)) got = p;
  if (got && child.exitCode == 0) return got->backend = backend, *got;
  ScalePoint failed;
  failed.n = n, failed.backend = backend;
  failed.skipped = "failed (child exit " + std::to_string(child.exitCode) + ")";
  return failed;
}

// The time point n is predicted to take from the measured ones (ns, ts), all rounds included.
double predictedSeconds(const std::vector<double>& ns, const std::vector<double>& ts, int n,
                        int rounds) {
  const double k = ns.size() >= 2 ? std::max(1.0, growthExponent(ns, ts)) : 1.0;
  return ts.back() * std::pow(n / ns.back(), k) * rounds / 1e3;
}

// Every point of one backend, smallest first, skipping those predicted over the budget.
void scaleBackend(const ScaleRequest& q, const std::string& b, std::vector<ScalePoint>& points,
                  std::FILE* out) {
  std::vector<double> ns, ts, ms, bs;
  for (int n : q.sizes) {
    if (!ns.empty()) {
      const double predicted = predictedSeconds(ns, ts, n, q.runs + q.warmup);
      if (predicted > q.budgetSeconds) {
        char why[128];
        std::snprintf(why, sizeof why, "skipped: predicted %.0f s > --scale-budget %.0f s",
                      predicted, q.budgetSeconds);
        std::fprintf(out, "%-13s %10d  %s\n", b.c_str(), n, why);
        std::fflush(out);
        ScalePoint skip;
        skip.n = n, skip.backend = b, skip.skipped = why;
        points.push_back(skip);
        continue;
      }
    }
    const ScalePoint pt = measureInChild(q, n, b);
    points.push_back(pt);
    if (!pt.skipped.empty()) {
      std::fprintf(out, "%-13s %10d  %s\n", b.c_str(), n, pt.skipped.c_str());
      continue;
    }
    std::fprintf(out, "%-13s %10d %10.2f %10.2f %10.2f %10.1f %11.1f %11.1f\n", b.c_str(), n,
                 pt.medianMs, pt.minMs, pt.maxMs, pt.buildMs, pt.peakRssMb,
                 pt.peakRssMb - pt.startRssMb);
    std::fflush(out);
    ns.push_back(n), ts.push_back(pt.medianMs);
    ms.push_back(pt.peakRssMb - pt.startRssMb), bs.push_back(pt.buildMs);
  }
  std::fprintf(out,
               "%-13s fitted growth (least squares on log-log): frame time ~ %s, build ~ %s, memory "
               "above start ~ %s\n",
               b.c_str(), fitText(ns, ts).c_str(), fitText(ns, bs).c_str(), fitText(ns, ms).c_str());
}

}  // namespace

std::vector<ScalePoint> runScale(const ScaleRequest& q, std::FILE* out) {
  std::fprintf(out,
               "scaling: random spheres + 1 plane, %d lights, seed %llu, %d runs after %d warm-up, "
               "one child process per point (peak RSS = its VmHWM)\n",
               q.lights, (unsigned long long)q.seed, q.runs, q.warmup);
  std::fprintf(out, "%-13s %10s %10s %10s %10s %10s %11s %11s\n", "backend", "spheres",
               "median ms", "min", "max", "build ms", "peak RSS MB", "+scene MB");
  std::vector<ScalePoint> points;
  for (const std::string& b : q.backends) scaleBackend(q, b, points, out);
  if (!q.report.empty()) {
    char about[256];
    std::snprintf(about, sizeof about,
                  "random spheres + 1 plane, %d lights, seed %llu, %d runs after %d warm-up, one "
                  "child process per point (peak RSS = its VmHWM)",
                  q.lights, (unsigned long long)q.seed, q.runs, q.warmup);
    writeScaleReport(points, about, q.report);
    std::fprintf(out, "\nreport: %s/index.html\n", q.report.c_str());
  }
  return points;
}

}  // namespace tt::bench
