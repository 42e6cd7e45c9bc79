// twintrace diff: compare two images, idiff-style, with the pixel-difference pass bench and regress
// use (diffPixels: OpenImageIO's ImageBufAlgo::compare).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "app/cli.h"
#include "app/verbs.h"
#include "compare/bench_metrics.h"
#include "core/image.h"

namespace tt {

namespace {

struct DiffOptions {
  std::string a, b, output;
  float warn = 1e-6f, fail = 1e-6f;
  double warnPercent = 0.0, failPercent = 0.0;
  float scale = 0.0f;  // 0: scale so the largest difference is white
};

void printDiffHelp() {
  std::printf(
      "usage: twintrace diff A B [-o DIFF.png] [options]\n\n"
      "Compares two images of the same size: prints mean, max and RMS error, PSNR and the count\n"
      "of pixels over the thresholds. Exit 0: same (within --warn), 1: over --warn, 2: over\n"
      "--fail, 3: different sizes, 4: cannot read.\n\n"
      "options:\n"
      "  -o F               write |A-B| scaled so small differences show\n"
      "  --scale S          diff image gain (default: largest difference becomes white)\n"
      "  --warn T           per-channel warn threshold (default 1e-6)\n"
      "  --warnpercent P    allow P%% of pixels over --warn (default 0)\n"
      "  --fail T           per-channel fail threshold (default 1e-6)\n"
      "  --failpercent P    allow P%% of pixels over --fail (default 0)\n");
}

void writeDiffImage(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, const DiffOptions& o,
                    float maxError) {
  OIIO::ImageBuf d = OIIO::ImageBufAlgo::absdiff(a, b);
  const float gain = o.scale > 0.0f ? o.scale : (maxError > 0.0f ? 1.0f / maxError : 1.0f);
  d = OIIO::ImageBufAlgo::mul(d, gain);
  Image img(d.spec().width, d.spec().height);
  const int nc = d.spec().nchannels;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      for (int c = 0; c < 3; ++c)
        img.at(x, y)[c] = d.getchannel(d.spec().x + x, d.spec().y + y, 0, std::min(c, nc - 1));
  writeImage(img, o.output);
}

}  // namespace

int runDiff(int argc, char** argv) {
  Args args(argc, argv, 1);
  DiffOptions o;
  while (!args.done()) {
    const std::string f = args.next();
    if (f == "--help" || f == "-h") return printDiffHelp(), 0;
    if (f == "-o" || f == "--output") o.output = args.value(f);
    else if (f == "--scale") o.scale = float(args.numberValue(f));
    else if (f == "--warn") o.warn = float(args.numberValue(f));
    else if (f == "--fail") o.fail = float(args.numberValue(f));
    else if (f == "--warnpercent") o.warnPercent = args.numberValue(f);
    else if (f == "--failpercent") o.failPercent = args.numberValue(f);
    else if (!f.empty() && f[0] == '-') throw UsageError("unknown option '" + f + "'");
    else if (o.a.empty()) o.a = f;
    else if (o.b.empty()) o.b = f;
    else throw UsageError("diff takes two images");
  }
  if (o.b.empty()) throw UsageError("diff needs two images");
  OIIO::ImageBuf a(o.a), b(o.b);
  if (!a.read(0, 0, true, OIIO::TypeDesc::FLOAT) || !b.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
    std::fprintf(stderr, "twintrace diff: cannot read: %s%s\n", a.geterror().c_str(), b.geterror().c_str());
    return 4;
  }
  if (a.spec().width != b.spec().width || a.spec().height != b.spec().height) {
    std::fprintf(stderr, "twintrace diff: sizes differ: %dx%d vs %dx%d\n", a.spec().width,
                 a.spec().height, b.spec().width, b.spec().height);
    return 3;
  }
  const PixelDiff r = diffPixels(a, b, o.fail, o.warn);
  const double pixels = double(a.spec().width) * a.spec().height;
  std::printf("%s vs %s: %dx%d\n", o.a.c_str(), o.b.c_str(), a.spec().width, a.spec().height);
  std::printf("  mean error %.6g, max error %.6g at (%d, %d), RMS %.6g, PSNR %.2f dB\n",
              r.meanError, r.maxError, r.maxX, r.maxY, r.rmsError, r.psnr);
  std::printf("  pixels over warn %g: %llu (%.4f%%), over fail %g: %llu (%.4f%%)\n", o.warn,
              (unsigned long long)r.overWarn, 100.0 * double(r.overWarn) / pixels, o.fail,
              (unsigned long long)r.overFail, 100.0 * double(r.overFail) / pixels);
  if (!o.output.empty()) writeDiffImage(a, b, o, float(r.maxError));
  const bool failed = 100.0 * double(r.overFail) / pixels > o.failPercent;
  const bool warned = 100.0 * double(r.overWarn) / pixels > o.warnPercent;
  std::printf("  result: %s\n", failed ? "FAIL" : warned ? "WARN" : "PASS");
  return failed ? 2 : warned ? 1 : 0;
}

}  // namespace tt
