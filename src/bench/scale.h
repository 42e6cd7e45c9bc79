// `twintrace bench --scale`: frame time, build time and peak memory against the sphere count N
// of generated scenes (scene/random_scene.h), one child process per point.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "scene/config.h"
#include "scene/random_scene.h"

namespace tt::bench {

struct ScalePoint {
  int n = 0;
  std::string backend;
  double medianMs = 0, minMs = 0, maxMs = 0, buildMs = 0;
  double peakRssMb = 0, startRssMb = 0;  // VmHWM at the end, VmRSS before building the scene
  std::string skipped;                   // why the point was not measured
};
// Measures one point in this process (the child side of `bench --scale`): the generated scene
// with the switches a scene file gets (applySceneFileDefaults: the fastest lossless ones), then
// the --set switches `sets`.
ScalePoint measureScalePoint(int n, int lights, uint64_t seed, const std::string& backend,
                             const std::vector<std::string>& sets, int runs, int warmup,
                             Layout layout = Layout::Field);
// Field "VmHWM" / "VmRSS" of /proc/self/status in kB, 0 if unknown.
double vmKb(const char* field);
// DIR/index.html for `bench --scale --report DIR`: frame time, build time and peak memory above
// the start against N on log-log axes, one series per backend with its fitted exponent and R^2
// (plot::svgLogLog), each plot also as DIR/scale_{frame,build,memory}.svg; the points in a table.
// Skipped points (ScalePoint::skipped) are listed, not drawn. `about`: one line on the run.
void writeScaleReport(const std::vector<ScalePoint>& points, const std::string& about,
                      const std::string& dir);

// The child's one line on stdout ("SCALEPOINT n backend median min max build peak start") and
// its reading (nullopt for any other line).
std::string scalePointLine(const ScalePoint& point);
std::optional<ScalePoint> parseScalePointLine(const std::string& line);

struct ScaleRequest {
  std::vector<int> sizes;  // sphere counts N, smallest first
  std::vector<std::string> backends;
  std::vector<std::string> sets;  // --set switches, passed on to every child
  int lights = 3, runs = 3, warmup = 1;
  uint64_t seed = 1;
  Layout layout = Layout::Field;  // --layout: how the spheres lie (scene/random_scene.h)
  double budgetSeconds = 60.0;  // skip a point predicted to take longer (all its frames)
  std::string report;           // DIR for writeScaleReport, "" for none
};
// `bench --scale`: every point measured in a child process of its own (this executable's
// `bench --scale-point N`, started without a shell), because a point's peak memory is the
// child's VmHWM, which a process never lowers and a freed scene would leave behind in this one.
// Prints one line per point and each backend's fitted growth to `out`.
std::vector<ScalePoint> runScale(const ScaleRequest& request, std::FILE* out);

// Least-squares slope of log(y) against log(x): the growth exponent (y ~ x^k). NaN if < 2 points.
double growthExponent(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace tt::bench
