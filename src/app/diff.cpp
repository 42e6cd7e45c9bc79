// twintrace diff: compare two images, idiff-style, with the pixel-difference pass bench and regress
// use. Argument parsing only; the work is metrics/image_diff.h's diffImages.
#include <cstdio>
#include <string>

#include "app/cli.h"
#include "app/verbs.h"
#include "metrics/image_diff.h"

namespace tt {

namespace {

void addDiffOptions(CLI::App& app, DiffRequest& o) {
  app.add_option("A", o.a, "first image")->required();
  app.add_option("B", o.b, "second image")->required();
  app.add_option("-o,--output", o.output, "write the difference image (see --map)");
  app.add_option("--map", o.map,
                 "what -o shows: abs (|A-B| scaled so small differences show) or flip (the "
                 "FLIP error map in NVIDIA's magma colours, A the reference)")
      ->check(CLI::IsMember({"abs", "flip"}));
  app.add_flag("--flip", o.flip,
               "also print the mean FLIP error (A the reference; 67 pixels per degree)");
  app.add_option("--scale", o.scale, "diff image gain (default: largest difference becomes white)")
      ->check(CLI::PositiveNumber);
  app.add_option("--warn", o.warn, "per-channel warn threshold (default 1e-6)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--warnpercent", o.warnPercent, "allow P% of pixels over --warn (default 0)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--fail", o.fail, "per-channel fail threshold (default 1e-6)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--failpercent", o.failPercent, "allow P% of pixels over --fail (default 0)")
      ->check(CLI::Range(0.0, 100.0));
}

}  // namespace

int runDiff(int argc, char** argv) {
  CLI::App app(
      "Compares two images of the same size: prints mean, max and RMS error, PSNR and the count\n"
      "of pixels over the thresholds (like OpenImageIO's idiff).",
      "twintrace diff");
  describeExits(
      app, "0 same (within --warn), 1 over --warn, 2 over --fail, 3 sizes differ, 4 unreadable");
  DiffRequest o;
  addDiffOptions(app, o);
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  switch (diffImages(o, stdout, stderr)) {
    case DiffVerdict::Pass: return kExitOk;
    case DiffVerdict::Warn: return 1;
    case DiffVerdict::Fail: return 2;
    case DiffVerdict::SizesDiffer: return kExitBadImage;
    case DiffVerdict::Unreadable: return kExitBadInput;
  }
  return kExitInternal;
}

}  // namespace tt
