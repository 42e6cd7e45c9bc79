// `twintrace bench`: presets (named sets of config switches, tools/presets.txt), the interleaved
// run plan (A B A B ... so machine drift hits every variant alike), frame-time statistics, the
// error of every image against the scene's lossless reference, and the JSON/CSV/HTML writers.
// The verb itself (src/app/bench.cpp) only parses arguments and calls these.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "backends/table.h"
#include "core/image.h"
#include "compare/bench_metrics.h"
#include "render/pipeline.h"
#include "render/renderer.h"
#include "scene/config.h"
#include "scene/scene.h"

namespace tt::bench {

// ---- presets ---------------------------------------------------------------------------------
// One line each: `name: key=value key=value ...  # lossless|lossy [free comment]`.
struct Preset {
  std::string name;
  std::vector<std::pair<std::string, std::string>> sets;
  bool lossy = false;
  std::string comment;  // text after lossless|lossy
  std::string where;    // file:line
  std::string error;    // set when a key is not in the config table (yet): raised on selection
};

// Throws InputError naming file:line on a malformed line, a duplicate name or a missing
// lossless|lossy tag. Unknown keys are not an error here: they are kept in Preset::error.
std::vector<Preset> parsePresets(const std::string& text, const std::string& file);
std::vector<Preset> loadPresets(const std::string& path);
const Preset* findPreset(const std::vector<Preset>& presets, const std::string& name);
// Applies a preset's switches. Throws InputError("file:line: unknown setting ...") when it has one.
void applyPreset(Config& config, const Preset& preset);

// ---- one measured variant --------------------------------------------------------------------
// A scene rendered with one config (backend + switches). Built once, rendered many times.
struct Cell {
  std::string label;      // for the progress line
  const Scene* scene = nullptr;
  Config config;
  // filled by runInterleaved
  std::string setupError;  // InputError from building its Pipeline: the cell is skipped
  std::vector<double> ms;  // timed frames, in run order
  RenderStats stats;       // counters of the last frame (times excluded)
  Image image;             // the first frame
  double buildMs = 0.0;    // backend construction
};

struct Progress {
  // Called after every frame: what ran, frames done, frames total, seconds elapsed.
  std::function<void(const std::string& what, int done, int total, double elapsed)> report;
};

// Renders every cell `warmup` times, then `runs` rounds of one frame per cell in order
// (A B C A B C ...). A cell whose setup throws InputError keeps the message and is skipped.
// With `orbit`, timed run i sees the scene's camera turned by 2 pi i / runs about its target
// (orbitCamera): the moving-camera case, every per-frame optimization recomputed each frame. The
// warm-up frames and the kept image use the scene's camera.
void runInterleaved(std::vector<Cell>& cells, int runs, int warmup, const Progress* progress,
                    bool orbit = false);

// A progress line on stderr: "\r" updates on a terminal, a line every few seconds otherwise.
Progress stderrProgress(const std::string& prefix, const std::string& unit = "frame");

// ---- statistics ------------------------------------------------------------------------------
double median(std::vector<double> v);
// Thesis form 1 - opt/base, from the median of the per-round ratios opt[i]/base[i].
double pairedSpeedup(const std::vector<double>& opt, const std::vector<double>& base);
// Least-squares slope of log(y) against log(x): the growth exponent (y ~ x^k). NaN if < 2 points.
double growthExponent(const std::vector<double>& x, const std::vector<double>& y);
// Indices of the points not dominated by another (lower-or-equal x and y, one strictly lower),
// sorted by x: the Pareto front of time against error.
std::vector<size_t> paretoFront(const std::vector<std::pair<double, double>>& points);

// ---- the bench run ---------------------------------------------------------------------------
struct Result {
  std::string scene, sceneLabel, backend, preset;
  bool lossy = false;
  std::string presetComment;
  std::vector<double> ms;
  double medianMs = 0, minMs = 0, maxMs = 0;
  RenderStats stats;
  double speedupVsNone = 0;    // same backend, preset none, same run (NaN if none absent)
  double speedupVsThesis = 0;  // backend thesis, same preset, same run (NaN if absent)
  ErrorMetrics error;          // against the thesis backend's `none` image of the scene
  ErrorMetrics truth;          // against the reference backend's image (double precision)
  bool noEffect = false;       // same counters and image as this backend's `none`
  std::vector<std::string> notApplicable;  // the preset's switches the registry says do not apply here
  std::string imageFile;       // file name inside the report folder, "" if none written
  Image image;
  Image flipMap;  // lossy presets with FLIP on: the FLIP map (magma) against the reference's image
};

struct BenchScene {
  std::string path;   // as given
  std::string label;  // file stem, e.g. scene1_config
  Scene scene;
  Config config;      // the scene's config with the common --set switches applied
};

struct BenchPlan {
  std::vector<BenchScene> scenes;
  std::vector<std::string> backends;
  std::vector<const Preset*> presets;  // "none" first
  int runs = 15, warmup = 2;
  bool flip = true;
  bool orbit = false;  // the moving camera (see runInterleaved)
};

// The switches of `preset`, set away from their defaults, that the settings registry says mean
// nothing for the backend and structure `config` names: the bench table notes them beside the row.
std::vector<std::string> notApplicableKeys(const Preset& preset, const Config& config);

// Runs the plan scene by scene; results in scene, backend, preset order.
std::vector<Result> runBench(const BenchPlan& plan, const Progress* progress);

void printTable(const BenchPlan& plan, const std::vector<Result>& results, std::FILE* out);
void writeJson(const BenchPlan& plan, const std::vector<Result>& results, const std::string& path);
void writeCsv(const std::vector<Result>& results, const std::string& path);
// DIR/index.html: per scene a time-vs-error SVG plot (error against the reference backend) with
// the Pareto front, the images beside.
// Writes the images as DIR/<scene>_<backend>_<preset>.png.
void writeReport(const BenchPlan& plan, std::vector<Result>& results, const std::string& dir);

// ---- scaling ---------------------------------------------------------------------------------
// N random spheres (radius 2-5) over a plane, L lights, the camera seeing the whole field; the
// same layout as tools/make_random_scene.py for the same seed (splitmix64 in both).
Scene makeRandomScene(int spheres, int lights, uint64_t seed);

struct ScalePoint {
  int n = 0;
  std::string backend;
  double medianMs = 0, minMs = 0, maxMs = 0, buildMs = 0;
  double peakRssMb = 0, startRssMb = 0;  // VmHWM at the end, VmRSS before building the scene
  std::string skipped;                   // why the point was not measured
};
// Measures one point in this process (the child side of `bench --scale`).
ScalePoint measureScalePoint(int n, int lights, uint64_t seed, const std::string& backend,
                             const Config& config, int runs, int warmup);
double vmKb(const char* field);
// DIR/index.html for `bench --scale --report DIR`: frame time, build time and peak memory above
// the start against N on log-log axes, one series per backend with its fitted exponent and R^2
// (plot::svgLogLog), each plot also as DIR/scale_{frame,build,memory}.svg; the points in a table.
// Skipped points (ScalePoint::skipped) are listed, not drawn. `about`: one line on the run.
void writeScaleReport(
    const std::vector<ScalePoint>& points, const std::string& about,
    const std::string& dir);  // "VmHWM" / "VmRSS" from /proc/self/status, 0 if unknown

// ---- files -----------------------------------------------------------------------------------
// Finds a project data file (tools/presets.txt, scenes/...): as given, else under $TWINTRACE_DATA,
// else under the parents of the executable's folder, each also as PARENT/share/twintrace/... (an
// installed tree). Returns `relative` unchanged when not found.
std::string findDataFile(const std::string& relative);

}  // namespace tt::bench
