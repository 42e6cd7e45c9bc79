// twintrace diff: compare two images, idiff-style, with the pixel-difference pass bench and regress
// use (diffPixels: OpenImageIO's ImageBufAlgo::compare, in the image module core/image_io.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "app/cli.h"
#include "app/verbs.h"
#include "core/image.h"
#include "core/image_read.h"
#include "metrics/image_metrics.h"

namespace tt {

namespace {

struct DiffOptions {
  std::string a, b, output;
  float warn = 1e-6f, fail = 1e-6f;
  double warnPercent = 0.0, failPercent = 0.0;
  float scale = 0.0f;  // 0: scale so the largest difference is white
  std::string map = "abs";
  bool flip = false;
};

void addDiffOptions(CLI::App& app, DiffOptions& o) {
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

// RGB of any channel count: channel c, or the last one when there are fewer.
Image rgbOf(const imageio::Pixels& p) {
  Image img(p.width, p.height);
  const int nc = p.channels;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      for (int c = 0; c < 3; ++c)
        img.at(x, y)[c] = p.data[(size_t(y) * p.width + x) * nc + std::min(c, nc - 1)];
  return img;
}

void writeDiffImage(const imageio::Pixels& a, const imageio::Pixels& b, const DiffOptions& o,
                    float maxError) {
  if (o.map == "flip") return writeImage(flipMapImage(rgbOf(a), rgbOf(b)), o.output);
  const float gain = o.scale > 0.0f ? o.scale : (maxError > 0.0f ? 1.0f / maxError : 1.0f);
  writeImage(rgbOf(imageio::absdiffScaled(a, b, gain)), o.output);
}

}  // namespace

int runDiff(int argc, char** argv) {
  CLI::App app(
      "Compares two images of the same size: prints mean, max and RMS error, PSNR and the count\n"
      "of pixels over the thresholds (like OpenImageIO's idiff).",
      "twintrace diff");
  describeExits(
      app, "0 same (within --warn), 1 over --warn, 2 over --fail, 3 sizes differ, 4 unreadable");
  DiffOptions o;
  addDiffOptions(app, o);
  if (auto rc = parseArgs(app, argc, argv)) return *rc;
  imageio::Pixels a, b;
  try {  // PNG and EXR without OpenImageIO (core/image_read.h): diff starts like render
    a = imageio::readPixels(o.a);
    b = imageio::readPixels(o.b);
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "twintrace diff: cannot read: %s\n", e.what());
    return kExitBadInput;
  }
  if (a.width != b.width || a.height != b.height) {
    std::fprintf(stderr, "twintrace diff: sizes differ: %dx%d vs %dx%d\n", a.width, a.height,
                 b.width, b.height);
    return kExitBadImage;
  }
  const PixelDiff r = diffPixels(a, b, o.fail, o.warn);
  const double pixels = double(a.width) * a.height;
  std::printf("%s vs %s: %dx%d\n", o.a.c_str(), o.b.c_str(), a.width, a.height);
  std::printf("  mean error %.6g, max error %.6g at (%d, %d), RMS %.6g, PSNR %.2f dB\n",
              r.meanError, r.maxError, r.maxX, r.maxY, r.rmsError, r.psnr);
  std::printf("  pixels over warn %g: %llu (%.4f%%), over fail %g: %llu (%.4f%%)\n", o.warn,
              (unsigned long long)r.overWarn, 100.0 * double(r.overWarn) / pixels, o.fail,
              (unsigned long long)r.overFail, 100.0 * double(r.overFail) / pixels);
  if (o.flip) std::printf("  mean FLIP %.6f\n", meanFlip(rgbOf(a), rgbOf(b)));
  if (!o.output.empty()) writeDiffImage(a, b, o, float(r.maxError));
  const bool failed = 100.0 * double(r.overFail) / pixels > o.failPercent;
  const bool warned = 100.0 * double(r.overWarn) / pixels > o.warnPercent;
  std::printf("  result: %s\n", failed ? "FAIL" : warned ? "WARN" : "PASS");
  return failed ? 2 : warned ? 1 : 0;
}

}  // namespace tt
