#include "metrics/image_diff.h"

#include <algorithm>
#include <stdexcept>

#include "core/image.h"
#include "core/image_read.h"
#include "metrics/image_metrics.h"

namespace tt {

namespace {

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

void writeDiffImage(const imageio::Pixels& a, const imageio::Pixels& b, const DiffRequest& o,
                    float maxError) {
  if (o.map == "flip") return writeImage(flipMapImage(rgbOf(a), rgbOf(b)), o.output);
  const float gain = o.scale > 0.0f ? o.scale : (maxError > 0.0f ? 1.0f / maxError : 1.0f);
  writeImage(rgbOf(imageio::absdiffScaled(a, b, gain)), o.output);
}

}  // namespace

DiffVerdict diffImages(const DiffRequest& o, std::FILE* out, std::FILE* err) {
  imageio::Pixels a, b;
  try {  // PNG and EXR without OpenImageIO (core/image_read.h): diff starts like render
    a = imageio::readPixels(o.a);
    b = imageio::readPixels(o.b);
  } catch (const std::runtime_error& e) {
    std::fprintf(err, "twintrace diff: cannot read: %s\n", e.what());
    return DiffVerdict::Unreadable;
  }
  if (a.width != b.width || a.height != b.height) {
    std::fprintf(err, "twintrace diff: sizes differ: %dx%d vs %dx%d\n", a.width, a.height, b.width,
                 b.height);
    return DiffVerdict::SizesDiffer;
  }
  const PixelDiff r = diffPixels(a, b, o.fail, o.warn);
  const double pixels = double(a.width) * a.height;
  std::fprintf(out, "%s vs %s: %dx%d\n", o.a.c_str(), o.b.c_str(), a.width, a.height);
  std::fprintf(out, "  mean error %.6g, max error %.6g at (%d, %d), RMS %.6g, PSNR %.2f dB\n",
               r.meanError, r.maxError, r.maxX, r.maxY, r.rmsError, r.psnr);
  std::fprintf(out, "  pixels over warn %g: %llu (%.4f%%), over fail %g: %llu (%.4f%%)\n", o.warn,
               (unsigned long long)r.overWarn, 100.0 * double(r.overWarn) / pixels, o.fail,
               (unsigned long long)r.overFail, 100.0 * double(r.overFail) / pixels);
  if (o.flip) std::fprintf(out, "  mean FLIP %.6f\n", meanFlip(rgbOf(a), rgbOf(b)));
  if (!o.output.empty()) writeDiffImage(a, b, o, float(r.maxError));
  const bool failed = 100.0 * double(r.overFail) / pixels > o.failPercent;
  const bool warned = 100.0 * double(r.overWarn) / pixels > o.warnPercent;
  std::fprintf(out, "  result: %s\n", failed ? "FAIL" : warned ? "WARN" : "PASS");
  return failed ? DiffVerdict::Fail : warned ? DiffVerdict::Warn : DiffVerdict::Pass;
}

}  // namespace tt
