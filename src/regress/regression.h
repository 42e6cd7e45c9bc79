// Image regression: a manifest of (scene, config) cases, each with a reference PNG, rendered by
// every backend the case names and compared with ImageBufAlgo::compare; an HTML report of
// new / reference / diff. The `regress` verb (app/regress.cpp) is a thin layer over this.
//
// Manifest format (reference/manifest.txt is the project's own), one entry a line, `#` comments:
//   defaults KEY=VALUE ...            keys for every case after this line
//   NAME INPUT [KEY=VALUE ...]        one case; INPUT is a scene or config file
// Paths are relative to the manifest's folder; the reference image is NAME.png beside it.
// Keys: backends=a,b (rendered and compared), reference=B (the backend that writes the
// reference on --update), width=, height=, fail=T (per-channel difference that counts a
// pixel as over), failpercent=P (percent of pixels allowed over fail), hardfail=T (no pixel
// may differ by more), and any config switch element.attribute=value (see render
// --list-settings). Errors name manifest:line.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "backends/table.h"
#include "core/image.h"
#include "metrics/image_metrics.h"
#include "util/shard.h"

namespace tt::regress {

// Defaults: any 8-bit change counts as "over" (fail is half a step); at most 0.01% of pixels
// may change, none by more than one 8-bit step (1/255 = 0.00392). That is the DESIGN's bound
// for lossless optimizations; a moved sphere, another material or a 5% dimmer light fails.
struct Thresholds {
  double fail = 0.002;
  double failPercent = 0.01;
  double hardFail = 0.004;
};

struct Case {
  std::string name;
  std::string input;      // scene or config file, resolved against the manifest's folder
  std::string reference;  // the reference PNG, resolved
  bool sharedReference = false;  // image=OTHER: another case's reference; --update never writes it
  std::string referenceBackend = defaultBackend().name;
  std::vector<std::string> backends = defaultPair();
  std::vector<std::string> sets;  // "element.attribute=value", applied in order
  int width = 320, height = 240;
  Thresholds thresholds;
  std::string where;  // "manifest:line", for messages
};

struct Manifest {
  std::string path;
  std::vector<Case> cases;
};

// Throws InputError naming "path:line" for a malformed line, an unknown key, a setting that is
// not a known config switch, an unknown backend, a duplicate name or a missing input file.
Manifest parseManifest(const std::string& path);
Manifest parseManifestText(const std::string& text, const std::string& path);

// True when `name` matches one of the comma-separated shell globs in `filter` ("" matches all).
bool matchesFilter(const std::string& name, const std::string& filter);

struct Comparison {
  bool sizeMismatch = false;
  double maxError = 0.0, meanError = 0.0, psnr = 0.0;
  int maxX = 0, maxY = 0;
  uint64_t over = 0;  // pixels with a channel over thresholds.fail
  double overPercent = 0.0;
  bool pass = false;
};

// Reads a reference image, quantized exactly as quantize8 would (so an unchanged render is 0).
Image readReference(const std::string& path);

// The shared pixel-difference pass (diffPixels) of two images (both already quantized for PNG
// references), judged against the thresholds.
Comparison compareToReference(const Image& reference, const Image& result, const Thresholds& t);

// |a - b| scaled by `gain` (clamped to 1), for the report's amplified diff.
Image diffImage(const Image& a, const Image& b, float gain);

// Renders one case with one backend; `extraSets` come after the case's own (command line),
// threads < 0 keeps the config's value. The image is quantized to 8 bits.
Image renderCase(const Case& c, const std::string& backend, const std::vector<std::string>& extraSets,
                 int threads, double* milliseconds = nullptr);

enum class Status { Pass, Fail, New, Error };
const char* statusName(Status s);

// The files writeReport wrote for one outcome ("" where it wrote none).
struct ReportImages {
  std::string result, reference, diff, flip;
};

struct Outcome {
  Case c;
  int index = 0;  // the case's place in the manifest's cases that match --filter (before --shard)
  std::string backend;
  Status status = Status::Error;
  Comparison cmp;
  double ms = 0.0;
  std::string message;  // why it failed, or what --update did
  Image result, reference;
  ReportImages images;
};

struct Options {
  std::string manifest = "reference/manifest.txt";
  std::string filter;                 // comma-separated globs over case names
  std::vector<std::string> backends;  // replaces every case's backends when not empty
  std::vector<std::string> sets;      // --set, applied to every case
  int threads = -1;                   // -1: the config's value
  util::Shard shard;                  // --shard K/N: the cases whose index is K-1 mod N
  bool update = false;
  std::string updateCommand;          // e.g. "build/release/src/twintrace regress --manifest M"
  // Called after every case: its name, cases done, cases total, seconds elapsed.
  std::function<void(const std::string& name, int done, int total, double elapsed)> progress;
};

struct Summary {
  std::vector<Outcome> outcomes;
  std::vector<std::string> updated;  // reference files --update wrote
  int passed = 0, failed = 0, cases = 0;
  int total = 0;  // cases matching --filter, all shards together
  double seconds = 0.0;
  std::string report;  // index.html written, if any
  std::string manifest, filter, updateCommand;  // as in Options
  util::Shard shard;
  nlohmann::json context;  // where it ran (bench::runContext()), null when not known
  nlohmann::json shards;   // a merged summary: each shard's {shard, context, seconds, cases}
  std::string stoppedBy;   // the signal that stopped the run ("" for a whole run)
};

// Runs the regression, printing one line per (case, backend) to `out`. Throws InputError on a
// bad manifest; a case that cannot render is an Error outcome (counted as failed).
Summary run(const Options& o, std::FILE* out);

// Writes DIR/index.html and its images (DIR/img/...), failing cases first, and records in each
// outcome the files it wrote (Outcome::images). Returns the html path.
std::string writeReport(const std::string& dir, Summary& s, const Options& o);

// Where a failing run writes its report under CI=true (or CI=1) when --report is not given.
constexpr const char* kCiReportDir = "out/regress-report";

struct Outputs {
  std::string reportDir;  // --report DIR, "" for none
  std::string json;       // --json FILE, "" for none
  std::string junit;      // --junit FILE, "" for none
  nlohmann::json context;  // the machine, for the JSON (the app passes bench::runContext())
};

// `twintrace regress` once its arguments are parsed: run(), then the report, the JSON and the
// JUnit XML asked for (and the CI report), and the --update hint when a case failed or is new.
Summary runCommand(const Options& o, const Outputs& out, std::FILE* stream);

}  // namespace tt::regress
