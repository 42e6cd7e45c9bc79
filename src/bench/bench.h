// `twintrace bench`: every scene x backend x preset timed in interleaved rounds (bench/harness.h),
// the error of every image against the scene's lossless reference, and the table, JSON, CSV and
// HTML writers. The verb itself (src/app/bench.cpp) only parses arguments and calls these.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "metrics/image_metrics.h"
#include "scene/presets.h"
#include "util/shard.h"

namespace tt::bench {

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
  util::Shard shard;   // --shard K/N: `scenes` are the share of `allScenes` it takes
  std::vector<std::string> allScenes;  // every scene's path before --shard ("": those of `scenes`)
};

// The switches of `preset`, set away from their defaults, that the settings registry says mean
// nothing for the backend and structure `config` names: the bench table notes them beside the row.
std::vector<std::string> notApplicableKeys(const Preset& preset, const Config& config);

// Runs the plan scene by scene; results in scene, backend, preset order.
std::vector<Result> runBench(const BenchPlan& plan, const util::Progress* progress);

void printTable(const BenchPlan& plan, const std::vector<Result>& results, std::FILE* out);
void writeJson(const BenchPlan& plan, const std::vector<Result>& results, const std::string& path);
void writeCsv(const std::vector<Result>& results, const std::string& path);
// DIR/index.html: per scene a time-vs-error SVG plot (error against the reference backend) with
// the Pareto front, the images beside.
// Writes the images as DIR/<scene>_<backend>_<preset>.png.
void writeReport(const BenchPlan& plan, std::vector<Result>& results, const std::string& dir);

// The thesis's scenes 1-3 (their config files), found with util::findDataFile: what bench and
// bench --budget run when no scene is named.
std::vector<std::string> thesisScenePaths();

}  // namespace tt::bench
