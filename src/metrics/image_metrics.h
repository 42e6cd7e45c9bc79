// Image comparison: one pixel-difference pass (OpenImageIO's compare) that bench, regress and
// diff all use, and the error metrics of `twintrace bench`: that pass's mean, RMS, PSNR, max,
// pixels over a threshold, and mean LDR-FLIP (Andersson et al. 2020, "FLIP: A Difference Evaluator
// for Alternating Images"), implemented here from the paper because OpenImageIO 2.4 has none.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"

namespace tt {

// What one pass over every pixel and channel of two same-size images finds.
struct PixelDiff {
  double meanError = 0.0;  // mean absolute channel difference
  double rmsError = 0.0;
  double psnr = 0.0;      // dB, +inf when the images are equal
  double maxError = 0.0;  // largest channel difference, at (maxX, maxY)
  int maxX = 0, maxY = 0;
  uint64_t overFail = 0;  // pixels with a channel difference over `fail`
  uint64_t overWarn = 0;  // pixels with a channel difference over `warn`
};

// ImageBufAlgo::compare(a, b, fail, warn) (in the image module): the single pass every comparison
// here is built on. Throws std::runtime_error when the module fails.
PixelDiff diffPixels(const imageio::Pixels& a, const imageio::Pixels& b, float fail, float warn);
// The same over two images of the same size (RGB floats), clamped to [0, 1] first when `clamp`.
PixelDiff diffPixels(const Image& a, const Image& b, float fail, float warn, bool clamp);

struct ErrorMetrics {
  double meanAbs = 0.0;  // mean absolute error over pixels and channels
  double rmse = 0.0;
  double psnr = 0.0;        // dB; +inf when the images are equal
  double maxError = 0.0;    // largest channel difference
  uint64_t pixelsOver = 0;  // pixels with a channel difference over 1/255
  double flip = 0.0;        // mean LDR-FLIP in [0, 1]; NaN when not measured (withFlip false)
};

// Compares `test` with `reference` (same size), both clamped to [0, 1] first (what a PNG shows).
// Throws std::invalid_argument when the sizes differ.
ErrorMetrics errorMetrics(const Image& reference, const Image& test, bool withFlip = true);

// Default observer of the FLIP paper: a 0.7 m wide 4K monitor seen from 0.7 m (67 px/degree).
double flipDefaultPixelsPerDegree();

// Per-pixel LDR-FLIP error map (row-major, width*height values in [0, 1]). The inputs are read
// as sRGB-encoded colours clamped to [0, 1].
std::vector<float> flipErrorMap(const Image& reference, const Image& test,
                                double pixelsPerDegree = flipDefaultPixelsPerDegree());
double meanFlip(const Image& reference, const Image& test,
                double pixelsPerDegree = flipDefaultPixelsPerDegree());

// The colour NVIDIA's FLIP shows an error v in [0, 1] with: matplotlib's magma colour map
// (CC0), sampled at 17 points and interpolated linearly between them.
Color magma(float v);
// The FLIP error map of two images as a magma-coloured image (what NVIDIA's flip writes).
Image flipMapImage(const Image& reference, const Image& test,
                   double pixelsPerDegree = flipDefaultPixelsPerDegree());

// The image as a PNG would store it: each channel clamp(c,0,1)*255 rounded, back as floats.
Image quantize8(const Image& img);

}  // namespace tt
